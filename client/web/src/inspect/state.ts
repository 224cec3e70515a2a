// What the inspector knows of its room, from the server's messages. The page owns the one
// RoomState and records each message into it here; the panels are handed it to draw from and
// never change it, so that what a panel shows follows from the messages alone.

import { GridModel } from "../grid";
import type { CdpMapMessage, Inspect, Plan, Welcome } from "../protocol";

export interface BeliefSample {
  step: number;
  p: number[]; // in the belief's order
}

export interface Timing {
  step: number;
  ms: number;
  overrun: boolean;
}

// One mark of the decision timeline per step played: how the seeker decided it (`plan` is a
// decision the debugger can ask about; `queue`, `explore`, `random` and the `start` are not).
export interface StepMark {
  step: number;
  mode: string;
  ms: number;
  overrun: boolean;
}

export interface PlanAt {
  step: number;
  plan: Plan;
}

export interface RoomState {
  welcome: Welcome | null;
  grid: GridModel | null;
  cdp: CdpMapMessage | null;
  latest: Inspect | null;
  // The latest plan and the step it was made at: while the seeker plays its queue or explores,
  // the map and the tree keep showing the plan it follows.
  lastPlan: PlanAt | null;
  history: BeliefSample[];
  timings: Timing[];
  steps: StepMark[];
}

// What the panels draw from: the room once its welcome, and so its map, has arrived. Read-only:
// only the functions below change the room.
export interface Room {
  readonly welcome: Welcome;
  readonly grid: GridModel;
  readonly cdp: CdpMapMessage | null;
  readonly latest: Inspect | null;
  readonly lastPlan: PlanAt | null;
  readonly history: readonly BeliefSample[];
  readonly timings: readonly Timing[];
  readonly steps: readonly StepMark[];
}

export function emptyRoom(): RoomState {
  return { welcome: null, grid: null, cdp: null, latest: null, lastPlan: null, history: [], timings: [], steps: [] };
}

export function isReady(s: RoomState): s is RoomState & Room {
  return s.welcome !== null && s.grid !== null;
}

// A welcome with the game's history (an inspector who joins late, reloads or reconnects) starts
// the belief's history and the timings over from it: the server's record of every step so far is
// the whole of it, where this page may have missed steps while it was away. A welcome without one
// (the game has not started) leaves them as they are.
export function recordWelcome(s: RoomState, msg: Welcome): void {
  s.welcome = msg;
  s.grid = new GridModel(msg.map);
  if (!msg.history) return;
  restartHistory(s);
  for (const e of msg.history) recordStep(s, e.step, e.belief, e.mode, e.planning_ms, e.overrun);
}

export function recordInspect(s: RoomState, m: Inspect): void {
  s.latest = m;
  if (m.plan) s.lastPlan = { step: m.step, plan: m.plan };
  recordStep(s, m.step, m.belief.map((b) => b.p), m.mode, m.planning_ms, m.overrun);
}

// One belief sample, one timing and one timeline mark per step. A room's steps only go forward, so a step at or
// before the last one recorded is one the page has already: a pause or a resume reports the
// same step again, and the inspect that follows a welcome repeats its history's last step. The
// "start" report has no decision behind it, so no timing.
function recordStep(s: RoomState, step: number, p: number[], mode: string, ms: number, overrun: boolean): void {
  const h = s.history;
  if (h.length === 0 || step > h[h.length - 1].step) h.push({ step, p });
  const t = s.timings;
  if (mode !== "start" && (t.length === 0 || step > t[t.length - 1].step)) t.push({ step, ms, overrun });
  const m = s.steps;
  if (m.length === 0 || step > m[m.length - 1].step) m.push({ step, mode, ms, overrun });
}

// Another room from the login form: its histories start empty. The rest is replaced as the new
// room's messages arrive.
export function restartHistory(s: RoomState): void {
  s.history.length = 0;
  s.timings.length = 0;
  s.steps.length = 0;
}
