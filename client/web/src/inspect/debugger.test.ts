import { describe, expect, it } from "vitest";
import {
  acceptError, acceptReply, ask, decisionStep, emptyDebugger, forgetPending, isOpenAsked, needsDecision, noteStatus, pin,
  rejectReply, shownTree, startSearch, treeAt,
} from "./debugger";
import type { DebuggerState } from "./debugger";
import * as F from "./debugger_fixture";
import { childKeys, shownNodes } from "./explored_tree";
import type { PlanAt, StepMark } from "./state";

const mark = (step: number, mode: string): StepMark => ({ step, mode, ms: 1, overrun: false });
// Steps 10 to 14: the seeker planned at 12 and played its queue after.
const steps = [mark(10, "explore"), mark(11, "explore"), mark(12, "plan"), mark(13, "queue"), mark(14, "queue")];
const livePlan: PlanAt = { step: 12, plan: F.decisionPlan() };

// A debugger that asked these, in order (their ids 1, 2, ...).
function asked(...qs: Parameters<typeof ask>[1][]): DebuggerState {
  const d = emptyDebugger();
  for (const q of qs) ask(d, q);
  return d;
}

describe("which decision the debugger is about", () => {
  it("is the live plan's when following, and the selected step's when not", () => {
    const d = emptyDebugger();
    expect(decisionStep(d, steps, livePlan)).toBe(12);
    expect(decisionStep(d, steps, null)).toBeNull();
    d.selected = 14; // a queue step plays the decision before it
    expect(decisionStep(d, steps, livePlan)).toBe(12);
    d.selected = 11;
    expect(decisionStep(d, steps, livePlan)).toBeNull();
  });

  it("holds the live decision once the inspector acts on it", () => {
    const d = emptyDebugger();
    pin(d, livePlan);
    expect(d.selected).toBe(12);
    pin(d, { ...livePlan, step: 20 });
    expect(d.selected).toBe(12);
  });

  it("asks for a selected decision once, and never for the live one", () => {
    const d = emptyDebugger();
    expect(needsDecision(d, 12)).toBe(false); // live: the inspect has it
    d.selected = 12;
    expect(needsDecision(d, 12)).toBe(true);
    ask(d, { type: "decision", step: 12 });
    expect(needsDecision(d, 12)).toBe(false);
    acceptReply(d, F.decisionReply(1), null);
    expect(needsDecision(d, 12)).toBe(false);
    expect(needsDecision(d, null)).toBe(false);
  });

  it("shows the live plan's tree without keeping it, and keeps a selected one", () => {
    const d = emptyDebugger();
    expect(shownNodes(shownTree(d, 12, livePlan))).toHaveLength(5);
    expect(d.trees.size).toBe(0);
    d.selected = 12;
    shownTree(d, 12, livePlan);
    expect(d.trees.size).toBe(1);
  });
});

describe("the questions and their answers", () => {
  it("numbers the questions and remembers them until answered", () => {
    const d = asked({ type: "decision", step: 12 }, { type: "case", step: 12 });
    expect([...d.pending.keys()]).toEqual([1, 2]);
    expect(d.nextId).toBe(3);
  });

  it("wraps the ids within the protocol's range", () => {
    const d = emptyDebugger();
    d.nextId = 2 ** 31 - 1;
    expect(ask(d, { type: "decision", step: 1 })).toMatchObject({ id: 2 ** 31 - 1 });
    expect(ask(d, { type: "decision", step: 1 })).toMatchObject({ id: 0 });
  });

  it("takes a decision's answer: its tree becomes the decision's", () => {
    const d = asked({ type: "decision", step: 12 });
    d.selected = 12;
    acceptReply(d, F.decisionReply(1), null);
    expect(d.pending.size).toBe(0);
    expect(d.decisions.get(12)?.belief).toEqual([0.41, 0.59]);
    expect(shownNodes(treeAt(d, 12, null)).map((n) => n.key)).toEqual(["", "E", "E E", "N", "N NW"]);
  });

  it("matches answers by id, not by the order they come in", () => {
    const d = asked({ type: "open", step: 12, path: [], depth: 1 }, { type: "open", step: 12, path: ["N"], depth: 1 });
    acceptReply(d, F.nSubtree(2), livePlan);
    acceptReply(d, F.rootSubtree(1), livePlan);
    expect(d.pending.size).toBe(0);
    expect(childKeys(treeAt(d, 12, livePlan), "N")).toEqual(["N stay", "N N", "N NW"]);
  });

  it("drops an answer to no question of this page's", () => {
    const d = emptyDebugger();
    acceptReply(d, F.rootSubtree(9), livePlan);
    acceptReply(d, F.decisionReply(9), livePlan);
    expect(d.trees.size).toBe(0);
    expect(d.decisions.size).toBe(0);
  });

  it("says so when an answer is about another step than its question", () => {
    const d = asked({ type: "decision", step: 11 });
    acceptReply(d, F.decisionReply(1, 12), null);
    expect(d.decisions.size).toBe(0);
    expect(d.error).toBe("the server answered about step 12 to a question about step 11");
  });

  it("keeps a what-if with the words for its seeker", () => {
    const d = asked({ type: "what_if", step: 12, method: "distance", seeker: {}, label: "Baseline 2" });
    acceptReply(d, F.whatIfReply(1), null);
    expect(d.whatIf.get(12)?.label).toBe("Baseline 2");
    expect(d.whatIf.get(12)?.reply.plan.action).toBe("NW");
  });

  it("hands a case over to be downloaded", () => {
    const d = asked({ type: "case", step: 12 });
    expect(acceptReply(d, F.caseReply(1), null).download?.case.format).toBe("cdp-decision-case");
    expect(acceptReply(d, F.caseReply(1), null).download).toBeUndefined(); // answered already
  });

  it("keeps the room's breakpoints as echoed, whoever set them", () => {
    const d = asked({ type: "breakpoints", set: [] });
    acceptReply(d, F.breakpointsEcho(), null);
    expect(d.pending.size).toBe(0);
    expect(d.breakpoints).toHaveLength(5);
    acceptReply(d, { type: "breakpoints", set: [] }, null); // another inspector cleared them
    expect(d.breakpoints).toEqual([]);
  });

  it("puts a break's banner up until the room runs again", () => {
    const d = emptyDebugger();
    acceptReply(d, F.breakMessage(), null);
    expect(d.breakShown).toBe(true);
    noteStatus(d, "paused");
    expect(d.breakShown).toBe(true);
    noteStatus(d, "running");
    expect(d.breakShown).toBe(false);
    expect(d.lastBreak?.step).toBe(14);
  });

  it("forgets the questions of a dropped connection, and keeps what was answered", () => {
    const d = asked({ type: "decision", step: 12 }, { type: "decision", step: 14 });
    acceptReply(d, F.decisionReply(1), null);
    forgetPending(d);
    expect(d.pending.size).toBe(0);
    expect(d.decisions.has(12)).toBe(true);
  });

  it("keeps a bounded number of decisions", () => {
    const d = emptyDebugger();
    for (let s = 0; s < 250; s++) {
      ask(d, { type: "decision", step: s });
      acceptReply(d, F.decisionReply(d.nextId - 1, s), null);
    }
    expect(d.decisions.size).toBe(200);
    expect(d.decisions.has(49)).toBe(false);
    expect(d.decisions.has(249)).toBe(true);
  });
});

describe("finding a node through the server", () => {
  it("opens one level after another until the node is there", () => {
    const d = emptyDebugger();
    d.selected = 12;
    const tree = treeAt(d, 12, null); // the decision's tree not come yet: the root is opened first
    const first = startSearch(d, tree, ["N", "N"]);
    expect(first).toEqual([{ type: "open", step: 12, path: [], depth: 1 }]);
    expect(d.searchStatus).toBe("opening the root…");
    for (const q of first) ask(d, q);
    const second = acceptReply(d, F.rootSubtree(1), null).ask;
    expect(second).toEqual([{ type: "open", step: 12, path: ["N"], depth: 1 }]);
    for (const q of second) ask(d, q);
    expect(acceptReply(d, F.nSubtree(2), null).ask).toEqual([]);
    expect(d.search).toBeNull();
    expect(d.searchStatus).toBe("found N N");
    expect(treeAt(d, 12, null).found).toBe("N N");
  });

  it("does not ask twice for a node already asked", () => {
    const d = emptyDebugger();
    ask(d, { type: "open", step: 12, path: ["N"], depth: 2 });
    expect(isOpenAsked(d, 12, ["N"])).toBe(true);
    expect(startSearch(d, treeAt(d, 12, livePlan), ["N", "N"])).toEqual([]);
  });

  it("stops at an action that is not legal", () => {
    const d = emptyDebugger();
    const tree = treeAt(d, 12, livePlan);
    ask(d, { type: "open", step: 12, path: [], depth: 1 });
    acceptReply(d, F.rootSubtree(1), livePlan);
    expect(startSearch(d, tree, ["SE"])).toEqual([]);
    expect(d.searchStatus).toMatch(/^SE is not a legal action after the root/);
    expect(d.search).toBeNull();
  });
});

describe("errors", () => {
  it("shows no_decision as the debugger's, against its question", () => {
    const d = asked({ type: "decision", step: 13 });
    expect(acceptError(d, F.noDecision())).toBe(true);
    expect(d.pending.size).toBe(0);
    expect(d.error).toBe("the decision of step 13: no decision: the seeker did not plan at step 13");
  });

  it("takes no_decision even with nothing waiting", () => {
    const d = emptyDebugger();
    expect(acceptError(d, F.noDecision())).toBe(true);
    expect(d.error).toBe("no decision: the seeker did not plan at step 13");
  });

  it("puts a bad_field on the oldest question waiting, or the one its id names", () => {
    const d = asked({ type: "open", step: 12, path: ["N"], depth: 1 }, { type: "case", step: 12 });
    expect(acceptError(d, { type: "error", code: "bad_field", message: "field \"path\": W is not legal" })).toBe(true);
    expect(d.error).toBe('opening N of step 12: bad_field: field "path": W is not legal');
    expect([...d.pending.keys()]).toEqual([2]);
    const e = asked({ type: "open", step: 12, path: ["N"], depth: 1 }, { type: "case", step: 12 });
    acceptError(e, { type: "error", code: "bad_field", message: "x", id: 2 });
    expect([...e.pending.keys()]).toEqual([1]);
  });

  it("tells a server without the debugger", () => {
    const d = asked({ type: "decision", step: 12 });
    expect(acceptError(d, { type: "error", code: "unknown_type", message: 'unknown message type "decision"' })).toBe(true);
    expect(d.error).toMatch(/^the decision of step 12: unknown_type/);
  });

  it("leaves the page's other errors alone", () => {
    const d = emptyDebugger();
    expect(acceptError(d, { type: "error", code: "bad_field", message: "x" })).toBe(false);
    expect(acceptError(asked({ type: "case", step: 1 }), { type: "error", code: "unauthorized", message: "x" })).toBe(false);
    expect(d.error).toBeNull();
  });

  it("ends a search whose open was refused", () => {
    const d = emptyDebugger();
    for (const q of startSearch(d, treeAt(d, 12, null), ["N"])) ask(d, q);
    acceptError(d, { type: "error", code: "bad_field", message: "x" });
    expect(d.search).toBeNull();
  });

  it("says which answer could not be read, and stops waiting for it", () => {
    const d = asked({ type: "case", step: 12 });
    rejectReply(d, { type: "case", id: 1 }, "$.case: expected an object, got nothing");
    expect(d.pending.size).toBe(0);
    expect(d.error).toBe("the case of step 12: the server's case could not be read: $.case: expected an object, got nothing");
  });

  it("clears the last error with the next question", () => {
    const d = emptyDebugger();
    acceptError(d, F.noDecision());
    ask(d, { type: "decision", step: 12 });
    expect(d.error).toBeNull();
  });
});
