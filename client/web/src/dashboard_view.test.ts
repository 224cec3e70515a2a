import { describe, expect, it } from "vitest";
import {
  SLOW_PLANNING_MS,
  STALE_MS,
  type StudyGame,
  type StudyParticipantStatus,
  type StudyStatus,
  abortPath,
  alertsFor,
  allAlerts,
  conditionRows,
  downloadName,
  exportPath,
  gameText,
  isStudyStatus,
  liveRooms,
  participantRow,
  participantRows,
  summaryText,
  trialText,
  updatedText,
  watchUrl,
} from "./dashboard_view";

const NOW = Date.parse("2026-12-17T10:00:00.000Z");
const ago = (ms: number) => new Date(NOW - ms).toISOString();

const game = (extra: Partial<StudyGame> = {}): StudyGame => ({
  room: "KQZPM",
  status: "running",
  step: 14,
  step_limit: 100,
  hider_connected: true,
  overruns: 0,
  max_planning_ms: 12.5,
  ...extra,
});

const participant = (extra: Partial<StudyParticipantStatus> = {}): StudyParticipantStatus => ({
  participant: "P17",
  number: 0,
  stage: "trial",
  trial: 3,
  trials_done: 2,
  trials: 6,
  condition: "cdp",
  condition_order: ["cdp", "baseline-1", "baseline-2"],
  room: "KQZPM",
  updated_at: ago(30_000),
  game: game(),
  ...extra,
});

// The status of docs/study.md's example.
const status = (participants: StudyParticipantStatus[]): StudyStatus => ({
  study: "pilot",
  conditions: { "baseline-2": { first: 2, trials_done: 6 }, cdp: { first: 3, trials_done: 5 } },
  participants,
});

describe("isStudyStatus", () => {
  it("takes the server's status, with or without participants", () => {
    expect(isStudyStatus(status([participant()]))).toBe(true);
    expect(isStudyStatus({ study: "pilot", conditions: {}, participants: [] })).toBe(true);
  });
  it("refuses anything else, such as the server's error", () => {
    expect(isStudyStatus(null)).toBe(false);
    expect(isStudyStatus({ type: "error", code: "unauthorized", message: "..." })).toBe(false);
    expect(isStudyStatus({ study: "pilot", conditions: null, participants: [] })).toBe(false);
    expect(isStudyStatus({ study: "pilot", conditions: {}, participants: {} })).toBe(false);
  });
});

describe("alertsFor", () => {
  it("has none for a game that goes well", () => {
    expect(alertsFor(participant(), NOW)).toEqual([]);
  });
  it("tells of a dropped connection, with the step the game waits at", () => {
    const p = participant({ game: game({ status: "hider_away", hider_connected: false }) });
    expect(alertsFor(p, NOW)).toEqual([
      { participant: "P17", kind: "hider_away", text: "P17's connection dropped at step 14; the game waits for them" },
    ]);
  });
  it("tells of overruns, one or many", () => {
    expect(alertsFor(participant({ game: game({ overruns: 1 }) }), NOW)[0].text).toBe(
      "P17's game: 1 step came after their period",
    );
    expect(alertsFor(participant({ game: game({ overruns: 3 }) }), NOW)).toEqual([
      { participant: "P17", kind: "overruns", text: "P17's game: 3 steps came after their period" },
    ]);
  });
  it("tells of a decision slower than the threshold, not of one at it", () => {
    expect(alertsFor(participant({ game: game({ max_planning_ms: SLOW_PLANNING_MS }) }), NOW)).toEqual([]);
    expect(alertsFor(participant({ game: game({ max_planning_ms: 1734.4 }) }), NOW)).toEqual([
      { participant: "P17", kind: "slow_planning", text: "P17's seeker took 1734 ms for a decision (over 1000 ms)" },
    ]);
  });
  it("tells of a participant who has not moved on for 10 minutes in the practice or the trials", () => {
    const old = ago(STALE_MS + 2 * 60_000);
    expect(alertsFor(participant({ updated_at: ago(STALE_MS - 1000) }), NOW)).toEqual([]);
    expect(alertsFor(participant({ updated_at: old, game: null }), NOW)).toEqual([
      { participant: "P17", kind: "stale", text: "P17 has been at trial 3 of 6 for 12 min" },
    ]);
    expect(alertsFor(participant({ stage: "practice", updated_at: old, game: null }), NOW)[0].text).toBe(
      "P17 has been at the practice for 12 min",
    );
  });
  it("leaves alone a participant who is slow elsewhere, or whose time is not a date", () => {
    const old = ago(3 * STALE_MS);
    for (const stage of ["consent", "instructions", "check", "questionnaire", "debrief", "done", "declined"] as const)
      expect(alertsFor(participant({ stage, updated_at: old, game: null }), NOW)).toEqual([]);
    expect(alertsFor(participant({ updated_at: "" }), NOW)).toEqual([]);
  });
  it("gives every alert of a game at once, in a fixed order", () => {
    const p = participant({
      updated_at: ago(STALE_MS + 60_000),
      game: game({ status: "hider_away", overruns: 2, max_planning_ms: 2500 }),
    });
    expect(alertsFor(p, NOW).map((a) => a.kind)).toEqual(["hider_away", "overruns", "slow_planning", "stale"]);
  });
  it("has none for a participant without a game but the stale one", () => {
    expect(alertsFor(participant({ game: null }), NOW)).toEqual([]);
  });
});

describe("allAlerts", () => {
  it("gathers the participants' alerts, and none without participants", () => {
    expect(allAlerts(status([]), NOW)).toEqual([]);
    const away = participant({ participant: "P2", number: 1, game: game({ status: "hider_away" }) });
    expect(allAlerts(status([participant(), away]), NOW).map((a) => a.participant)).toEqual(["P2"]);
  });
});

describe("trialText and gameText", () => {
  it("says where the participant is, as their gate does", () => {
    expect(trialText(participant())).toBe("trial 3 of 6");
    expect(trialText(participant({ stage: "practice", trials_done: 0 }))).toBe("practice");
    expect(trialText(participant({ stage: "questionnaire", trials_done: 6 }))).toBe("");
    expect(trialText(participant({ stage: "consent", trials_done: 0 }))).toBe("");
  });
  it("says what the game does", () => {
    expect(gameText(null)).toBe("no game");
    expect(gameText(game())).toBe("running · step 14 / 100 · participant connected");
    expect(gameText(game({ status: "paused", hider_connected: false }))).toBe(
      "paused · step 14 / 100 · participant not connected",
    );
    expect(gameText(game({ status: "waiting", step: 0, hider_connected: false }))).toBe(
      "waiting for the participant to join",
    );
    expect(gameText(game({ status: "hider_away" }))).toBe("step 14 / 100 · connection dropped");
    expect(gameText(game({ status: "ended", step: 22 }))).toBe("ended at step 22 / 100");
  });
});

describe("updatedText", () => {
  it("says how long ago, never in the future", () => {
    expect(updatedText(ago(30_000), NOW)).toBe("just now");
    expect(updatedText(ago(-120_000), NOW)).toBe("just now");
    expect(updatedText(ago(7 * 60_000 + 5000), NOW)).toBe("7 min ago");
    expect(updatedText(ago(125 * 60_000), NOW)).toBe("2 h 5 min ago");
  });
  it("shows a time it cannot read as it is", () => {
    expect(updatedText("yesterday", NOW)).toBe("yesterday");
    expect(updatedText("", NOW)).toBe("?");
  });
});

describe("participantRow", () => {
  it("has the participant's trial, condition, order and game, and the actions of a game that is on", () => {
    expect(participantRow(participant(), NOW)).toEqual({
      id: "P17",
      number: 0,
      stage: "trial",
      trial: "trial 3 of 6",
      done: "2 / 6",
      condition: "cdp",
      order: "cdp → baseline-1 → baseline-2",
      game: "running · step 14 / 100 · participant connected",
      gameStatus: "running",
      room: "KQZPM",
      watch: "/inspect/?room=KQZPM",
      canAbort: true,
      updated: "just now",
      updatedAt: ago(30_000),
      alerts: [],
    });
  });
  it("has no watch or abort for a participant without a game", () => {
    const r = participantRow(participant({ game: null, room: null }), NOW);
    expect(r.gameStatus).toBe("none");
    expect(r.game).toBe("no game");
    expect(r.room).toBeNull();
    expect(r.watch).toBeNull();
    expect(r.canAbort).toBe(false);
  });
  it("may abort a game that waits for its participant, not one that has ended", () => {
    expect(participantRow(participant({ game: game({ status: "waiting" }) }), NOW).canAbort).toBe(true);
    expect(participantRow(participant({ game: game({ status: "hider_away" }) }), NOW).canAbort).toBe(true);
    const ended = participantRow(participant({ game: game({ status: "ended" }) }), NOW);
    expect(ended.canAbort).toBe(false);
    expect(ended.watch).toBeNull();
    expect(ended.gameStatus).toBe("ended");
  });
  it("shows the condition only in the practice and the trials", () => {
    // Before the practice, the status's condition is that of the trial to come.
    const before = participant({ stage: "consent", condition: "practice", game: null });
    expect(participantRow(before, NOW).condition).toBe("");
    expect(participantRow(participant({ stage: "done", condition: "", game: null }), NOW).condition).toBe("");
    expect(participantRow(participant({ stage: "practice", condition: "practice" }), NOW).condition).toBe("practice");
  });
});

describe("participantRows and liveRooms", () => {
  const late = participant({ participant: "P2", number: 1, game: null, room: null, stage: "consent" });
  const first = participant({ participant: "P1", number: 0 });
  it("are empty without participants", () => {
    expect(participantRows(status([]), NOW)).toEqual([]);
    expect(liveRooms(status([]), NOW)).toEqual([]);
  });
  it("keep the participants' order of arrival", () => {
    expect(participantRows(status([late, first]), NOW).map((r) => r.id)).toEqual(["P1", "P2"]);
  });
  it("have a card for each game that is on, with its progress", () => {
    const away = participant({
      participant: "P3",
      number: 2,
      condition: "baseline-1",
      game: game({ room: "ABCDE", status: "hider_away", step: 25, overruns: 1, max_planning_ms: 40.4 }),
    });
    const over = participant({ participant: "P4", number: 3, game: game({ status: "ended" }) });
    const rooms = liveRooms(status([late, away, first, over]), NOW);
    expect(rooms.map((r) => r.participant)).toEqual(["P1", "P3"]);
    expect(rooms[1]).toMatchObject({
      room: "ABCDE",
      status: "hider_away",
      progress: 0.25,
      condition: "baseline-1",
      trial: "trial 3 of 6",
      text: "step 25 / 100 · connection dropped",
      planning: "slowest decision 40 ms · 1 overrun",
      watch: "/inspect/?room=ABCDE",
    });
    expect(rooms[1].alerts.map((a) => a.kind)).toEqual(["hider_away", "overruns"]);
  });
  it("tell a fast seeker's decision time in tenths", () => {
    const p = participant({ game: game({ max_planning_ms: 0.42 }) });
    expect(liveRooms(status([p]), NOW)[0].planning).toBe("slowest decision 0.4 ms · 0 overruns");
  });
  it("keep the progress between 0 and 1", () => {
    const p = participant({ game: game({ step: 5, step_limit: 0 }) });
    expect(liveRooms(status([p]), NOW)[0].progress).toBe(0);
    const q = participant({ game: game({ step: 120, step_limit: 100 }) });
    expect(liveRooms(status([q]), NOW)[0].progress).toBe(1);
  });
});

describe("conditionRows and summaryText", () => {
  it("count per condition", () => {
    expect(conditionRows(status([]))).toEqual([
      { name: "baseline-2", first: 2, trialsDone: 6 },
      { name: "cdp", first: 3, trialsDone: 5 },
    ]);
    expect(conditionRows({ study: "s", conditions: {}, participants: [] })).toEqual([]);
  });
  it("count the participants by stage, in the flow's order, and the games on", () => {
    expect(summaryText(status([]))).toBe("0 participants; 0 games on.");
    const ps = [
      participant({ participant: "A", stage: "done", game: null }),
      participant({ participant: "B" }),
      participant({ participant: "C", stage: "consent", game: null }),
      participant({ participant: "D", game: game({ status: "ended" }) }),
    ];
    expect(summaryText(status(ps))).toBe("4 participants (consent 1, trial 2, done 1); 1 game on.");
    expect(summaryText(status([ps[2]]))).toBe("1 participant (consent 1); 0 games on.");
  });
});

describe("addresses", () => {
  it("never carry the token", () => {
    expect(watchUrl("KQZPM")).toBe("/inspect/?room=KQZPM");
    expect(exportPath("steps", "jsonl")).toBe("/api/study/export?table=steps&format=jsonl");
  });
  it("percent-encode a participant's ID", () => {
    expect(abortPath("P 17/a")).toBe("/api/study/participants/P%2017%2Fa/abort");
  });
});

describe("downloadName", () => {
  it("takes the server's file name", () => {
    expect(downloadName('attachment; filename="pilot-trials.csv"', "pilot", "trials", "csv")).toBe("pilot-trials.csv");
    expect(downloadName("attachment; filename=pilot-events.jsonl", "pilot", "events", "jsonl")).toBe(
      "pilot-events.jsonl",
    );
  });
  it("names the file itself without the header, or with a name that holds a folder", () => {
    expect(downloadName(null, "pilot", "steps", "csv")).toBe("pilot-steps.csv");
    expect(downloadName("attachment", "pilot", "steps", "jsonl")).toBe("pilot-steps.jsonl");
    expect(downloadName('attachment; filename="../x.csv"', "pilot", "trials", "csv")).toBe("pilot-trials.csv");
    expect(downloadName(null, "", "trials", "csv")).toBe("study-trials.csv");
  });
});
