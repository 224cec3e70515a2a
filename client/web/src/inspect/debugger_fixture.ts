// The planner debugger's messages for the unit tests, one of every kind, shaped as
// docs/protocol.md shows them ("The planner debugger"), in the room of fixture.ts: two
// strategies, "a" and "b". The decision of step 12 planned N then NW; its bounded tree holds the
// chosen path and one alternative first action, E.

import type {
  Action, BreakMessage, BreakpointsMessage, CaseReply, CostParts, DecisionReply, EndedStrategy, ErrorMessage, NodeStrategy,
  Plan, Pose, SubtreeNode, SubtreeReply, TreeNode, WhatIfReply,
} from "../protocol";

export const DECISION_STEP = 12;

export const at = (row: number, col: number, heading: Pose["heading"] = "N"): Pose => ({ row, col, heading });

export const parts = (extra: Partial<CostParts> = {}): CostParts => ({
  cdp_distance: 1, task: 3, cone_steps: 0, end_depth: 5, caught: false, value: 4, watch_steps: 0, entropy: 0, intercept: false,
  ...extra,
});

const treeNode = (parent: number, depth: number, action: Action, cost: number, chosen: boolean): TreeNode => ({
  parent, depth, action, seeker: at(5 - depth, 9), hider: [at(3, 4, "NE"), at(3, 5, "E")], cost, chosen, watched: false,
  entropy_after: 0, parts: parts(),
});

// now -> N (chosen) -> NW (chosen); now -> E -> E
export const decisionPlan = (): Plan => ({
  action: "N", strategy: "a", cost: 9.5, queue: ["N", "NW"], expanded: 3120, critical_in_radius: [[3, 5]],
  strategies: [
    { strategy: "a", cost: 9.5, actions: ["N", "NW"], parts: parts() },
    { strategy: "b", cost: 12, actions: ["E", "E"], parts: parts({ task: 5, value: 6 }) },
  ],
  tree: [treeNode(-1, 0, "stay", 9.5, true), treeNode(0, 1, "N", 9.5, true), treeNode(1, 2, "NW", 9.5, true), treeNode(0, 1, "E", 11, false), treeNode(3, 2, "E", 11, false)],
});

export const decisionReply = (id = 1, step = DECISION_STEP): DecisionReply => ({
  type: "decision", id, step, seeker: at(5, 9), hider: at(3, 4, "NE"), belief: [0.41, 0.59], planning_ms: 1.8, plan: decisionPlan(),
});

export const live = (cost: number, next: Action | null, extra: Partial<NodeStrategy> = {}): NodeStrategy => ({
  hider: at(3, 5, "E"), caught: false, next, cost, best: parts(), ...extra,
});
export const ended: EndedStrategy = { ended: true };

export const subtreeNode = (path: Action[], parent: number, children: number, strategies: (NodeStrategy | EndedStrategy)[], chosen = false): SubtreeNode => ({
  path, parent, depth: path.length, action: path.length ? path[path.length - 1] : "stay", seeker: at(5 - path.length, 9),
  chosen, children, strategies,
});

// `open` of the root, one level: its four legal first actions (a wall takes the others).
export const rootSubtree = (id = 2, step = DECISION_STEP): SubtreeReply => ({
  type: "subtree", id, step, horizon: 3, path: [], truncated: false, expanded: 5210, ms: 3.4,
  nodes: [
    subtreeNode([], -1, 4, [live(9.5, "N"), live(12, "E")], true),
    subtreeNode(["stay"], 0, 9, [live(10, "N"), live(13, "E")]),
    subtreeNode(["E"], 0, 9, [live(11, "E"), live(12, "E")]),
    subtreeNode(["N"], 0, 3, [live(9.5, "NW"), live(14, "E")], true),
    subtreeNode(["NW"], 0, 9, [live(10.5, "W"), ended]),
  ],
});

// `open` of N, one level: three legal actions; under NW the hider is caught under "a".
export const nSubtree = (id = 3, step = DECISION_STEP): SubtreeReply => ({
  type: "subtree", id, step, horizon: 3, path: ["N"], truncated: false, expanded: 800, ms: 0.9,
  nodes: [
    subtreeNode(["N"], -1, 3, [live(9.5, "NW"), live(14, "E")], true),
    subtreeNode(["N", "stay"], 0, 9, [live(12, "N"), live(15, "E")]),
    subtreeNode(["N", "N"], 0, 9, [live(11, "W"), live(14, "S")]),
    subtreeNode(["N", "NW"], 0, 0, [live(9.5, null, { caught: true }), live(16, "E")], true),
  ],
});

// `open` of the root two levels, cut off after its first grandchild: the last level is partial.
export const truncatedSubtree = (id = 4, step = DECISION_STEP): SubtreeReply => ({
  ...rootSubtree(id, step),
  truncated: true,
  nodes: [...rootSubtree(id, step).nodes, subtreeNode(["stay", "stay"], 1, 9, [live(10, "N"), live(13, "E")])],
});

// Baseline 2 at step 12: NW where the room went N, the branches differing in their task.
export const whatIfReply = (id = 5, step = DECISION_STEP): WhatIfReply => ({
  type: "what_if", id, step, method: "distance", config: { rhp: { horizon: 5, lambda_cdp: 1 }, belief: { likelihood: "state" }, search: "merged" },
  plan: { ...decisionPlan(), action: "NW", strategy: "b", cost: 3.2, queue: ["NW"] },
  compare: [
    {
      action: "N", room: { strategy: "a", cost: 9.5, parts: parts({ cdp_distance: 1, task: 3, value: 4 }) },
      what_if: { strategy: "b", cost: 4.1, parts: parts({ cdp_distance: 0, task: 4, value: 4 }) },
    },
    {
      action: "NW", room: { strategy: "a", cost: 10.25, parts: parts({ cdp_distance: 2, task: 3, value: 5 }) },
      what_if: { strategy: "b", cost: 3.2, parts: parts({ cdp_distance: 0, task: 3, value: 3 }) },
    },
  ],
});

// A what-if that agrees with the room: one entry.
export const sameWhatIfReply = (id = 6, step = DECISION_STEP): WhatIfReply => ({
  type: "what_if", id, step, method: "cdp", config: { "rhp.horizon": 8 }, plan: decisionPlan(),
  compare: [
    {
      action: "N", room: { strategy: "a", cost: 9.5, parts: parts() },
      what_if: { strategy: "a", cost: 8.75, parts: parts({ end_depth: 8, value: 3.5 }) },
    },
  ],
});

export const caseReply = (id = 7, step = DECISION_STEP): CaseReply => ({
  type: "case", id, step,
  case: { format: "cdp-decision-case", version: 1, map: "small-dense-room", method: "cdp", belief: [0.41, 0.59], plan: { action: "N" } },
});

export const breakpointsEcho = (): BreakpointsMessage => ({
  type: "breakpoints",
  set: [
    { when: "cdp_changed_action" }, { when: "entropy_below", nats: 0.5 }, { when: "sees_hider_on_cdp" }, { when: "over_budget", ms: 20 },
    { when: "catch_missed" },
  ],
});

export const breakMessage = (): BreakMessage => ({
  type: "break", step: 14, when: "entropy_below", message: "the belief's entropy fell to 0.41 nats, below 0.5",
});

export const noDecision = (): ErrorMessage => ({
  type: "error", code: "no_decision", message: "the seeker did not plan at step 13",
});
