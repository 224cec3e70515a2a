// The operator's study dashboard without a page: the status the server sends (GET
// /api/study/status, docs/study.md), turned into the participants' rows, the live rooms, the
// conditions' counts and the alerts; and the addresses of the watch, abort and export requests.
// dashboard.ts draws what this decides.
//
// Unlike the participant's pages, this one names the conditions: it is the operator's, and the
// status it reads is only given with the operator token.

import { STAGES, type Stage, participantPath } from "./study_flow";

// A game's status as the status reports it: the room is made and waits for the participant
// (`waiting`), is played (`running`, `paused` by an inspector), waits for a participant whose
// connection dropped (`hider_away`), or is over (`ended`, which the server drops soon after).
export type GameStatus = "waiting" | "running" | "paused" | "hider_away" | "ended";

export interface StudyGame {
  room: string;
  status: GameStatus;
  step: number;
  step_limit: number;
  hider_connected: boolean;
  overruns: number; // timed steps whose decision came after the period
  max_planning_ms: number; // the slowest decision so far
}

export interface StudyParticipantStatus {
  participant: string;
  number: number; // 0, 1, ... in the order they first opened their link
  stage: Stage;
  trial: number; // the current trial's index, the practice trials first (as in the export)
  trials_done: number; // trials (not practice) finished
  trials: number; // trials (not practice) in all
  condition: string; // the current trial's condition ("practice" for a practice trial)
  condition_order: string[];
  room: string | null;
  updated_at: string; // ISO 8601: when the participant last changed stage or trial
  game: StudyGame | null; // null when no game of theirs is on
}

export interface ConditionCount {
  first: number; // participants whose order starts with the condition
  trials_done: number;
}

export interface StudyStatus {
  study: string;
  conditions: Record<string, ConditionCount>;
  participants: StudyParticipantStatus[];
}

export function isStudyStatus(body: unknown): body is StudyStatus {
  if (typeof body !== "object" || body === null) return false;
  const s = body as { study?: unknown; conditions?: unknown; participants?: unknown };
  return (
    typeof s.study === "string" &&
    typeof s.conditions === "object" &&
    s.conditions !== null &&
    Array.isArray(s.participants)
  );
}

// How often the page asks for the status: often enough that a dropped connection is seen while
// the game still waits for the participant (60 s by default, cdp-server --resume-seconds).
export const POLL_MS = 2000;

// A decision slower than this is an alert. In a lock-step trial the participant waits for the
// seeker after every move, and a wait of over a second is felt as the game hanging, which
// changes how people play; in a timed trial of 1 s or less a step the decision has missed its
// period by then anyway.
export const SLOW_PLANNING_MS = 1000;

// A participant in the practice or the trials whose stage and trial have not changed for this
// long has most likely left, or is stuck: the study's games last a few minutes at most.
export const STALE_MS = 10 * 60 * 1000;

// The stages in which a participant plays games.
const PLAYING_STAGES: readonly Stage[] = ["practice", "trial"];

// A game the operator may end: any that has not ended (the server refuses the others).
export const gameIsOn = (g: StudyGame | null): g is StudyGame => g !== null && g.status !== "ended";

export type AlertKind = "hider_away" | "overruns" | "slow_planning" | "stale";

export interface Alert {
  participant: string;
  kind: AlertKind;
  text: string;
}

const plural = (n: number, one: string, many: string) => `${n} ${n === 1 ? one : many}`;

// Where a participant is in their trials, as the Ready gate would say it.
export function trialText(p: StudyParticipantStatus): string {
  if (p.stage === "practice") return "practice";
  if (p.stage === "trial") return `trial ${Math.min(p.trials_done + 1, p.trials)} of ${p.trials}`;
  return "";
}

export function minutesSince(iso: string, nowMs: number): number | null {
  const at = Date.parse(iso);
  if (Number.isNaN(at)) return null;
  // The server's clock and the operator's browser may differ a little: never "in the future".
  return Math.max(0, Math.floor((nowMs - at) / 60000));
}

export function alertsFor(p: StudyParticipantStatus, nowMs: number): Alert[] {
  const alerts: Alert[] = [];
  const add = (kind: AlertKind, text: string) => alerts.push({ participant: p.participant, kind, text });
  const g = p.game;
  if (g && g.status === "hider_away")
    add("hider_away", `${p.participant}'s connection dropped at step ${g.step}; the game waits for them`);
  if (g && g.overruns > 0)
    add("overruns", `${p.participant}'s game: ${plural(g.overruns, "step", "steps")} came after their period`);
  if (g && g.max_planning_ms > SLOW_PLANNING_MS)
    add(
      "slow_planning",
      `${p.participant}'s seeker took ${Math.round(g.max_planning_ms)} ms for a decision ` +
        `(over ${SLOW_PLANNING_MS} ms)`,
    );
  const updated = Date.parse(p.updated_at);
  if (PLAYING_STAGES.includes(p.stage) && !Number.isNaN(updated) && nowMs - updated > STALE_MS) {
    const minutes = Math.floor((nowMs - updated) / 60000);
    const where = p.stage === "practice" ? "the practice" : trialText(p);
    add("stale", `${p.participant} has been at ${where} for ${minutes} min`);
  }
  return alerts;
}

export function allAlerts(status: StudyStatus, nowMs: number): Alert[] {
  return status.participants.flatMap((p) => alertsFor(p, nowMs));
}

// A game in a few words: its status, the step, and whether the participant is there.
export function gameText(g: StudyGame | null): string {
  if (!g) return "no game";
  const step = `step ${g.step} / ${g.step_limit}`;
  switch (g.status) {
    case "waiting":
      return "waiting for the participant to join";
    case "hider_away":
      return `${step} · connection dropped`;
    case "ended":
      return `ended at ${step}`;
    default:
      return `${g.status} · ${step} · ${g.hider_connected ? "participant connected" : "participant not connected"}`;
  }
}

export function updatedText(iso: string, nowMs: number): string {
  const minutes = minutesSince(iso, nowMs);
  if (minutes === null) return iso || "?";
  if (minutes === 0) return "just now";
  if (minutes < 60) return `${minutes} min ago`;
  const hours = Math.floor(minutes / 60);
  return `${hours} h ${minutes % 60} min ago`;
}

// The inspector of a room. The token is not in it: the inspector finds it in the tab's session
// storage, which a tab opened from this one gets a copy of (operator_token.ts).
export const watchUrl = (room: string) => `/inspect/?room=${encodeURIComponent(room)}`;

export const abortPath = (pid: string) => participantPath(pid, "abort");

export type ExportTable = "trials" | "steps" | "events" | "answers";
export type ExportFormat = "csv" | "jsonl";
export const EXPORT_TABLES: readonly ExportTable[] = ["trials", "steps", "events", "answers"];
export const EXPORT_FORMATS: readonly ExportFormat[] = ["csv", "jsonl"];

export const exportPath = (table: ExportTable, format: ExportFormat) =>
  `/api/study/export?table=${table}&format=${format}`;

// The file name of a download: the server's Content-Disposition (`attachment;
// filename="pilot-trials.csv"`), else the name the server would give it. Only a plain name is
// taken: no folders.
export function downloadName(
  disposition: string | null,
  study: string,
  table: ExportTable,
  format: ExportFormat,
): string {
  const m = disposition?.match(/filename\s*=\s*(?:"([^"]*)"|([^;\s]+))/i);
  const name = (m?.[1] ?? m?.[2] ?? "").trim();
  if (name && !/[/\\]/.test(name)) return name;
  return `${study || "study"}-${table}.${format}`;
}

export interface ParticipantRow {
  id: string;
  number: number;
  stage: Stage;
  trial: string; // "trial 2 of 6", "practice", or "" outside the games
  done: string; // "1 / 6"
  condition: string; // the current trial's, only while in the practice or the trials
  order: string;
  game: string;
  gameStatus: GameStatus | "none";
  room: string | null;
  watch: string | null; // the inspector's address, while a game is on
  canAbort: boolean;
  updated: string;
  updatedAt: string;
  alerts: Alert[];
}

export function participantRow(p: StudyParticipantStatus, nowMs: number): ParticipantRow {
  const on = gameIsOn(p.game);
  // Outside the practice and the trials the status's condition is that of the trial the
  // participant will reach (or none when done): not what they play, so not shown.
  const playing = PLAYING_STAGES.includes(p.stage);
  return {
    id: p.participant,
    number: p.number,
    stage: p.stage,
    trial: trialText(p),
    done: `${p.trials_done} / ${p.trials}`,
    condition: playing ? p.condition : "",
    order: (p.condition_order ?? []).join(" → "),
    game: gameText(p.game),
    gameStatus: p.game?.status ?? "none",
    room: on ? p.game!.room : null,
    watch: on ? watchUrl(p.game!.room) : null,
    canAbort: on,
    updated: updatedText(p.updated_at, nowMs),
    updatedAt: p.updated_at,
    alerts: alertsFor(p, nowMs),
  };
}

// The rows in the participants' order of arrival.
export function participantRows(status: StudyStatus, nowMs: number): ParticipantRow[] {
  return status.participants
    .slice()
    .sort((a, b) => a.number - b.number)
    .map((p) => participantRow(p, nowMs));
}

export interface LiveRoom {
  participant: string;
  room: string;
  status: GameStatus;
  step: number;
  stepLimit: number;
  progress: number; // step / step_limit, 0 to 1
  condition: string;
  trial: string;
  text: string;
  planning: string;
  watch: string;
  alerts: Alert[];
}

// A decision time: tenths below 10 ms (a random or distance seeker decides in well under one).
const msText = (ms: number) => (ms < 10 ? ms.toFixed(1) : String(Math.round(ms)));

// One card per game that is on.
export function liveRooms(status: StudyStatus, nowMs: number): LiveRoom[] {
  return status.participants
    .slice()
    .sort((a, b) => a.number - b.number)
    .filter((p) => gameIsOn(p.game))
    .map((p) => {
      const g = p.game!;
      return {
        participant: p.participant,
        room: g.room,
        status: g.status,
        step: g.step,
        stepLimit: g.step_limit,
        progress: g.step_limit > 0 ? Math.min(1, Math.max(0, g.step / g.step_limit)) : 0,
        condition: p.condition,
        trial: trialText(p),
        text: gameText(g),
        planning: `slowest decision ${msText(g.max_planning_ms)} ms · ${plural(g.overruns, "overrun", "overruns")}`,
        watch: watchUrl(g.room),
        alerts: alertsFor(p, nowMs),
      };
    });
}

export interface ConditionRow {
  name: string;
  first: number;
  trialsDone: number;
}

export function conditionRows(status: StudyStatus): ConditionRow[] {
  return Object.entries(status.conditions).map(([name, c]) => ({
    name,
    first: c.first ?? 0,
    trialsDone: c.trials_done ?? 0,
  }));
}

// What the participants' table says before anyone opened their link.
export const NO_PARTICIPANTS = "No participant yet: they appear when they first open their link.";

// "3 participants (consent 1, trial 2); 1 game on.", the stages in the flow's order.
export function summaryText(status: StudyStatus): string {
  const n = status.participants.length;
  if (n === 0) return "0 participants; 0 games on.";
  const byStage = new Map<string, number>();
  for (const p of status.participants) byStage.set(p.stage, (byStage.get(p.stage) ?? 0) + 1);
  const stages = [...byStage.entries()]
    .sort(([a], [b]) => STAGES.indexOf(a as Stage) - STAGES.indexOf(b as Stage))
    .map(([stage, count]) => `${stage} ${count}`);
  const games = status.participants.filter((p) => gameIsOn(p.game)).length;
  return `${plural(n, "participant", "participants")} (${stages.join(", ")}); ${plural(games, "game", "games")} on.`;
}
