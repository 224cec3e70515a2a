// The planner debugger's state, without a page: which step of the timeline is selected (or the
// live one), the questions asked about its decision and not yet answered, and what the answers
// said (the decisions, their explored trees, the what-ifs, the room's breakpoints, the last break).
// docs/protocol.md, "The planner debugger", is the exchange; the panels draw what this holds, and
// main.ts sends the questions this makes.
//
// A question carries an id its answer repeats, and an answer is taken only for a question this
// page is waiting for: answers are matched by id, never by arrival order, as the server may plan
// two questions at once. An error answering a question carries its `id`; one without (a message
// the server could not read as a question at all) is put on the oldest one waiting.

import type {
  Action, BreakMessage, Breakpoint, CaseReply, DebuggerQuestion, DebuggerReply, DecisionReply, ErrorMessage, SeekerSettings,
  WhatIfMethod, WhatIfReply,
} from "../protocol";
import { exploredTree, graftSubtree, revealPath, searchStep, searchText, setBoundedTree } from "./explored_tree";
import type { ExploredTree } from "./explored_tree";
import type { PlanAt, StepMark } from "./state";
import { decisionStepFor } from "./timeline_panel";

// The levels an `open` sends below the node (the depth selector's), and at most this many nodes:
// the protocol's default, said out loud so that a truncated answer is no surprise.
export const OPEN_DEPTHS = [1, 2, 3] as const;
export const MAX_NODES = 500;

// A question as the page remembers it while waiting for its answer.
export type Question =
  | { type: "decision"; step: number }
  | { type: "open"; step: number; path: Action[]; depth: number }
  | { type: "what_if"; step: number; method?: WhatIfMethod; seeker?: SeekerSettings; label: string }
  | { type: "case"; step: number }
  | { type: "breakpoints"; set: Breakpoint[] };

export interface WhatIfResult {
  reply: WhatIfReply;
  label: string; // the what-if's seeker in words ("Baseline 2")
}

export interface Search {
  step: number;
  path: Action[];
}

export interface DebuggerState {
  nextId: number;
  pending: Map<number, Question>; // in the order asked
  selected: number | null; // the timeline's step; null: the live step, followed
  decisions: Map<number, DecisionReply>;
  trees: Map<number, ExploredTree>;
  whatIf: Map<number, WhatIfResult>;
  search: Search | null; // a node being found, one level at a time
  searchStatus: string;
  breakpoints: Breakpoint[] | null; // the room's set as the server last sent it; null before any
  lastBreak: BreakMessage | null;
  breakShown: boolean; // the break's banner is up until the room runs again
  error: string | null;
}

export function emptyDebugger(): DebuggerState {
  return {
    nextId: 1, pending: new Map(), selected: null, decisions: new Map(), trees: new Map(), whatIf: new Map(),
    search: null, searchStatus: "", breakpoints: null, lastBreak: null, breakShown: false, error: null,
  };
}

// A reconnect's welcome: the questions of the old connection will not be answered on the new one.
// What was answered stays: a decision is the same whoever asks, and when.
export function forgetPending(d: DebuggerState): void {
  d.pending.clear();
  d.search = null;
}

// Kept per decision so that going back on the timeline shows what was opened there, within
// bounds: a long game's inspector scrubs through hundreds of decisions.
const KEEP = { decisions: 200, trees: 50, whatIf: 50 };

function remember<K, V>(map: Map<K, V>, key: K, value: V, cap: number): void {
  map.delete(key);
  map.set(key, value);
  while (map.size > cap) map.delete(map.keys().next().value as K);
}

const MAX_ID = 2 ** 31 - 1;

// Records the question and gives the message that asks it.
export function ask(d: DebuggerState, q: Question): DebuggerQuestion {
  const id = d.nextId;
  d.nextId = id >= MAX_ID ? 0 : id + 1;
  d.pending.set(id, q);
  d.error = null;
  switch (q.type) {
    case "decision":
    case "case":
      return { type: q.type, id, step: q.step };
    case "open":
      return { type: "open", id, step: q.step, path: q.path, depth: q.depth, max_nodes: MAX_NODES };
    case "what_if": {
      const msg: DebuggerQuestion = { type: "what_if", id, step: q.step };
      if (q.method) msg.method = q.method;
      if (q.seeker && Object.keys(q.seeker).length > 0) msg.seeker = q.seeker;
      return msg;
    }
    case "breakpoints":
      return { type: "breakpoints", set: q.set }; // the one message without an id
  }
}

export function isAsked(d: DebuggerState, matches: (q: Question) => boolean): boolean {
  for (const q of d.pending.values()) if (matches(q)) return true;
  return false;
}

const sameSteps = (a: readonly Action[], b: readonly Action[]) => a.join(" ") === b.join(" ");

export const isOpenAsked = (d: DebuggerState, step: number, path: readonly Action[]) =>
  isAsked(d, (q) => q.type === "open" && q.step === step && sameSteps(q.path, path));

// ---------------------------------------------------------------------------------------------
// Which decision the debugger is about.

// The decision the page shows: the selected step's (the latest plan at or before it: a queue step
// plays the decision made before it), or live, the latest plan's.
export function decisionStep(d: DebuggerState, steps: readonly StepMark[], lastPlan: PlanAt | null): number | null {
  if (d.selected === null) return lastPlan?.step ?? null;
  return decisionStepFor(steps, d.selected);
}

// The explored tree of a decision, made when first needed; its bounded tree from the decision's
// answer, or from the live plan when that is the decision.
export function treeAt(d: DebuggerState, step: number, lastPlan: PlanAt | null): ExploredTree {
  let t = d.trees.get(step);
  if (!t) remember(d.trees, step, (t = exploredTree(step)), KEEP.trees);
  const plan = d.decisions.get(step)?.plan ?? (lastPlan?.step === step ? lastPlan.plan : null);
  if (plan) setBoundedTree(t, plan.tree);
  return t;
}

// The tree the panel shows: a selected decision's, kept; live, the latest plan's bounded tree as it
// comes, kept only once the inspector acts on it (pin), so that following a game does not push
// the opened trees out.
export function shownTree(d: DebuggerState, step: number, lastPlan: PlanAt | null): ExploredTree {
  if (d.selected !== null || d.trees.has(step)) return treeAt(d, step, lastPlan);
  const t = exploredTree(step);
  if (lastPlan?.step === step) setBoundedTree(t, lastPlan.plan.tree);
  return t;
}

// The live view stops following once the inspector acts on its decision: the tree being opened,
// or the what-if asked, must not be swapped for the next step's.
export function pin(d: DebuggerState, lastPlan: PlanAt | null): void {
  if (d.selected === null && lastPlan) d.selected = lastPlan.step;
}

// Whether the selected decision still has to be asked for (its tree and belief).
export function needsDecision(d: DebuggerState, step: number | null): step is number {
  if (d.selected === null || step === null || d.decisions.has(step)) return false;
  return !isAsked(d, (q) => q.type === "decision" && q.step === step);
}

// ---------------------------------------------------------------------------------------------
// Finding a node: the first open, then one after each answer, until the node is there.

export function startSearch(d: DebuggerState, tree: ExploredTree, path: Action[]): Question[] {
  d.search = { step: tree.step, path };
  tree.found = null;
  return continueSearch(d, tree);
}

function continueSearch(d: DebuggerState, tree: ExploredTree): Question[] {
  const s = d.search;
  if (!s || s.step !== tree.step) return [];
  const next = searchStep(tree, s.path);
  d.searchStatus = searchText(next, s.path);
  if (next.kind === "open") return isOpenAsked(d, s.step, next.path) ? [] : [{ type: "open", step: s.step, path: next.path, depth: 1 }];
  if (next.kind === "found") revealPath(tree, s.path);
  d.search = null;
  return [];
}

// ---------------------------------------------------------------------------------------------
// Answers and errors.

export interface Outcome {
  ask: Question[]; // follow-up questions (the search's next level)
  download?: CaseReply; // a case to hand to the browser as a file
}

const none: Outcome = { ask: [] };

// The question an answer with this id answers, taken off the waiting list; null for an answer
// to no question of this page's (a stale one), or one about another step.
function answered(d: DebuggerState, reply: { id: number; step: number; type: string }, type: Question["type"]): Question | null {
  const q = d.pending.get(reply.id);
  if (!q || q.type !== type) return null;
  d.pending.delete(reply.id);
  if ("step" in q && q.step !== reply.step) {
    d.error = `the server answered about step ${reply.step} to a question about step ${q.step}`;
    return null;
  }
  return q;
}

export function acceptReply(d: DebuggerState, reply: DebuggerReply, lastPlan: PlanAt | null): Outcome {
  switch (reply.type) {
    case "decision": {
      if (!answered(d, reply, "decision")) return none;
      remember(d.decisions, reply.step, reply, KEEP.decisions);
      treeAt(d, reply.step, lastPlan);
      return none;
    }
    case "subtree": {
      if (!answered(d, reply, "open")) return none;
      const tree = treeAt(d, reply.step, lastPlan);
      graftSubtree(tree, reply);
      return { ask: continueSearch(d, tree) };
    }
    case "what_if": {
      const q = answered(d, reply, "what_if");
      if (q?.type === "what_if") remember(d.whatIf, reply.step, { reply, label: q.label }, KEEP.whatIf);
      return none;
    }
    case "case":
      return answered(d, reply, "case") ? { ask: [], download: reply } : none;
    case "breakpoints":
      takeOldest(d, (q) => q.type === "breakpoints");
      d.breakpoints = reply.set;
      return none;
    case "break":
      d.lastBreak = reply;
      d.breakShown = true;
      return none;
  }
}

function takeOldest(d: DebuggerState, matches: (q: Question) => boolean): Question | null {
  for (const [id, q] of d.pending) {
    if (matches(q)) {
      d.pending.delete(id);
      return q;
    }
  }
  return null;
}

// An answer that could not be read (protocol.ts, readDebuggerReply): its question, if its id is
// one, is not waited for any more, and what was wrong is the debugger's error.
export function rejectReply(d: DebuggerState, raw: unknown, why: string): void {
  const id = typeof raw === "object" && raw !== null ? (raw as { id?: unknown }).id : undefined;
  const q = typeof id === "number" ? d.pending.get(id) : undefined;
  if (q) d.pending.delete(id as number);
  const type = typeof raw === "object" && raw !== null ? String((raw as { type?: unknown }).type) : "message";
  d.error = `${q ? `${questionText(q)}: ` : ""}the server's ${type} could not be read: ${why}`;
}

// The errors a debugger question can get (docs/protocol.md, "error"): `no_decision` is only ever
// about one; the others are the debugger's while a question waits (`unknown_type` from a server
// without the debugger).
const QUESTION_ERRORS = new Set(["no_decision", "bad_field", "unknown_type", "forbidden", "rate_limited", "game_over", "not_joined"]);

export function questionText(q: Question): string {
  switch (q.type) {
    case "decision":
      return `the decision of step ${q.step}`;
    case "open":
      return `opening ${q.path.length ? q.path.join(" ") : "the root"} of step ${q.step}`;
    case "what_if":
      return `what if (${q.label}) at step ${q.step}`;
    case "case":
      return `the case of step ${q.step}`;
    case "breakpoints":
      return "the breakpoints";
  }
}

// Whether the error is about a question of the debugger's; if so it is the debugger's to show.
export function acceptError(d: DebuggerState, e: ErrorMessage): boolean {
  if (!QUESTION_ERRORS.has(e.code) || (d.pending.size === 0 && e.code !== "no_decision")) return false;
  const id = e.id !== undefined && d.pending.has(e.id) ? e.id : d.pending.keys().next().value;
  const q = id === undefined ? null : d.pending.get(id)!;
  if (id !== undefined) d.pending.delete(id);
  if (q?.type === "open" && d.search?.step === q.step) {
    d.search = null;
    d.searchStatus = "";
  }
  const what = e.code === "no_decision" ? "no decision" : e.code;
  d.error = q ? `${questionText(q)}: ${what}: ${e.message}` : `${what}: ${e.message}`;
  return true;
}

// A break's banner stays up while the room is paused by it; the room running again takes it down.
export function noteStatus(d: DebuggerState, status: string): void {
  if (status === "running") d.breakShown = false;
}
