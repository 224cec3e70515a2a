// The planner debugger's messages (docs/protocol.md, "The planner debugger"): the fixtures are
// instances of protocol.ts's types as the compiler reads them (as the golden files are, in
// protocol.test.ts), and readDebuggerReply takes each of them and refuses what is malformed,
// naming where.

import { readdirSync, readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { describe, expect, it } from "vitest";
import { readDebuggerReply, WireError } from "./protocol";
import type { DebuggerReply, NodeStrategy, SubtreeReply } from "./protocol";
import { ask, emptyDebugger } from "./inspect/debugger";
import type { Question } from "./inspect/debugger";
import * as F from "./inspect/debugger_fixture";
import { checkJson, compileTypes } from "./testing/type_check";

const here = dirname(fileURLToPath(import.meta.url));
const table = compileTypes(
  `import type * as P from "./protocol";\nexport type S = P.ServerMessage;\nexport type C = P.ClientMessage;`,
  here,
);

const replies: [string, DebuggerReply][] = [
  ["decision", F.decisionReply()], ["subtree of the root", F.rootSubtree()], ["subtree of N", F.nSubtree()],
  ["truncated subtree", F.truncatedSubtree()], ["what_if", F.whatIfReply()], ["what_if that agrees", F.sameWhatIfReply()],
  ["case", F.caseReply()], ["breakpoints", F.breakpointsEcho()], ["break", F.breakMessage()],
];

// A fixture as it comes off the wire: JSON, then changed by `edit`.
function wire(reply: DebuggerReply, edit: (o: any) => void = () => {}): unknown {
  const o = JSON.parse(JSON.stringify(reply));
  edit(o);
  return o;
}

const refusal = (raw: unknown): string => {
  try {
    readDebuggerReply(raw);
  } catch (e) {
    if (e instanceof WireError) return e.message;
    throw e;
  }
  return "taken";
};

describe("the debugger's answers", () => {
  for (const [name, reply] of replies) {
    it(`${name} is a ServerMessage and is read back as it was`, () => {
      expect(checkJson(table, "S", wire(reply))).toEqual([]);
      expect(readDebuggerReply(wire(reply))).toEqual(reply);
    });
  }

  it("takes the no_decision error as a ServerMessage", () => {
    expect(checkJson(table, "S", F.noDecision())).toEqual([]);
  });

  it("reads a plan's missing cdp-watch parts, and a best branch's missing caught, as their defaults", () => {
    const raw = wire(F.rootSubtree(), (o) => {
      delete o.nodes[1].strategies[0].best.caught;
      delete o.nodes[1].strategies[0].best.watch_steps;
    });
    const read = readDebuggerReply(raw) as SubtreeReply;
    const best = (read.nodes[1].strategies[0] as NodeStrategy).best;
    expect(best.caught).toBe(false);
    expect(best.watch_steps).toBeUndefined();
  });

  it("passes over a field it does not know", () => {
    expect(readDebuggerReply(wire(F.decisionReply(), (o) => (o.later = 1)))).toEqual(F.decisionReply());
  });

  it("refuses ids and steps that are not integers, as the server's reader does", () => {
    expect(refusal(wire(F.decisionReply(), (o) => (o.id = 1.5)))).toBe("$.id: expected an integer, got number 1.5");
    expect(refusal(wire(F.decisionReply(), (o) => (o.step = "12")))).toBe('$.step: expected an integer, got string "12"');
    expect(refusal({ ...F.decisionReply(), id: -0 })).toMatch(/^\$\.id: expected an integer/);
    expect(refusal(wire(F.decisionReply(), (o) => (o.id = -1)))).toBe("$.id: must be between 0 and 2147483647, not -1");
  });

  it("names the path of what is wrong deep inside", () => {
    expect(refusal(wire(F.decisionReply(), (o) => (o.plan.tree[2].seeker.heading = "UP")))).toBe(
      '$.plan.tree[2].seeker.heading: expected E | NE | N | NW | W | SW | S | SE, got string "UP"',
    );
    expect(refusal(wire(F.rootSubtree(), (o) => delete o.nodes[3].strategies[1].cost))).toBe(
      "$.nodes[3].strategies[1].cost: expected a number, got nothing",
    );
    expect(refusal(wire(F.rootSubtree(), (o) => (o.nodes[4].strategies[1] = { ended: false })))).toBe(
      "$.nodes[4].strategies[1].ended: expected true, got boolean false",
    );
    expect(refusal(wire(F.whatIfReply(), (o) => (o.compare[1].what_if.parts.task = 3.5)))).toBe(
      "$.compare[1].what_if.parts.task: expected an integer, got number 3.5",
    );
  });

  it("refuses a subtree whose nodes do not hang together by their paths", () => {
    expect(refusal(wire(F.nSubtree(), (o) => (o.nodes[0].path = [])))).toMatch(/^\$\.nodes\[0\]\.depth/);
    expect(refusal(wire(F.nSubtree(), (o) => (o.path = ["E"])))).toBe("$.nodes[0]: the first node must be the opened one, at $.path");
    expect(refusal(wire(F.nSubtree(), (o) => (o.nodes[2].parent = 2)))).toBe("$.nodes[2].parent: 2 is not an earlier node");
    expect(refusal(wire(F.nSubtree(), (o) => (o.nodes[2].path = ["E", "N"])))).toBe("$.nodes[2].path: not one action below its parent's");
    expect(refusal(wire(F.nSubtree(), (o) => (o.nodes[2].action = "W")))).toBe("$.nodes[2].path: not one action below its parent's");
    expect(refusal(wire(F.nSubtree(), (o) => (o.nodes = [])))).toBe("$.nodes: expected the opened node at least");
    expect(refusal(wire(F.nSubtree(), (o) => (o.nodes[1].path = ["N", "UP"])))).toMatch(/^\$\.nodes\[1\]\.path\[1\]: expected stay/);
  });

  it("refuses a plan whose tree's parents do not come first", () => {
    expect(refusal(wire(F.decisionReply(), (o) => (o.plan.tree[1].parent = 3)))).toBe("$.plan.tree[1].parent: 3 is not an earlier node");
  });

  it("refuses a what-if that compares nothing, too much, or not its own action", () => {
    expect(refusal(wire(F.whatIfReply(), (o) => (o.compare = [])))).toBe("$.compare: expected one or two first actions, got 0");
    expect(refusal(wire(F.whatIfReply(), (o) => o.compare.push(o.compare[0])))).toBe("$.compare: expected one or two first actions, got 3");
    expect(refusal(wire(F.whatIfReply(), (o) => o.compare.pop()))).toBe("$.compare: the what-if's action NW is not compared");
    expect(refusal(wire(F.whatIfReply(), (o) => (o.method = "random")))).toMatch(/^\$\.method: expected cdp \| distance \| cdp-watch/);
    expect(refusal(wire(F.whatIfReply(), (o) => (o.config = [])))).toBe("$.config: expected an object, got an array");
  });

  it("refuses a case that is not a decision case", () => {
    expect(refusal(wire(F.caseReply(), (o) => (o.case.format = "other")))).toBe('$.case.format: expected "cdp-decision-case", got string "other"');
    expect(refusal(wire(F.caseReply(), (o) => delete o.case.version))).toBe("$.case.version: expected an integer, got nothing");
    expect(refusal(wire(F.caseReply(), (o) => (o.case = [])))).toBe("$.case: expected an object, got an array");
  });

  it("refuses breakpoints of unknown kinds or without their thresholds", () => {
    expect(refusal({ type: "breakpoints", set: [{ when: "sometimes" }] })).toMatch(/^\$\.set\[0\]\.when: expected cdp_changed_action/);
    expect(refusal({ type: "breakpoints", set: [{ when: "over_budget" }] })).toBe("$.set[0].ms: expected a number, got nothing");
    expect(refusal({ type: "break", step: 3, when: "entropy_below" })).toBe("$.message: expected a string, got nothing");
  });

  it("refuses what is not one of its answers", () => {
    expect(refusal({ type: "inspect" })).toMatch(/^\$\.type: expected decision \| subtree/);
    expect(refusal([])).toBe("$: expected an object, got an array");
  });
});

describe("the debugger's questions", () => {
  const questions: Question[] = [
    { type: "decision", step: 12 },
    { type: "open", step: 12, path: ["N", "NW"], depth: 2 },
    { type: "what_if", step: 12, method: "distance", seeker: { horizon: 8 }, label: "Baseline 2 with horizon 8" },
    { type: "what_if", step: 12, seeker: {}, label: "cdp (the room's)" },
    { type: "case", step: 12 },
    { type: "breakpoints", set: F.breakpointsEcho().set },
    { type: "breakpoints", set: [] },
  ];
  for (const q of questions) {
    it(`${q.type} is sent as a ClientMessage`, () => {
      expect(checkJson(table, "C", JSON.parse(JSON.stringify(ask(emptyDebugger(), q))))).toEqual([]);
    });
  }

  it("are shaped as docs/protocol.md shows them", () => {
    const d = emptyDebugger();
    expect(ask(d, questions[0])).toEqual({ type: "decision", id: 1, step: 12 });
    expect(ask(d, questions[1])).toEqual({ type: "open", id: 2, step: 12, path: ["N", "NW"], depth: 2, max_nodes: 500 });
    expect(ask(d, questions[2])).toEqual({ type: "what_if", id: 3, step: 12, method: "distance", seeker: { horizon: 8 } });
    expect(ask(d, questions[3])).toEqual({ type: "what_if", id: 4, step: 12 }); // the room's own settings
    expect(ask(d, questions[4])).toEqual({ type: "case", id: 5, step: 12 });
    expect(ask(d, questions[6])).toEqual({ type: "breakpoints", set: [] }); // the one without an id
  });
});

// The server's own answers (tests/session/golden, written by its wire_golden_test) are read as
// the page reads them: a change on either side that the other does not follow fails here.
describe("readDebuggerReply on the server's golden answers", () => {
  const golden = join(here, "../../../tests/session/golden");
  const files = readdirSync(golden).filter((f) => /^(answer-|break-)/.test(f));
  it("finds them", () => expect(files.length).toBeGreaterThanOrEqual(6));
  for (const file of files) {
    it(`reads ${file}`, () => {
      const value = JSON.parse(readFileSync(join(golden, file), "utf8"));
      expect(readDebuggerReply(value).type).toBe(value.type);
    });
  }
});
