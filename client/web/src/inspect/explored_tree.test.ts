import { describe, expect, it } from "vitest";
import {
  childKeys, childrenLoaded, clickNode, exploredTree, graftSubtree, hasNode, keyPath, literalCost, nodeState, parseActionPath,
  pathKey, revealPath, searchStep, searchText, setBoundedTree, shownNodes,
} from "./explored_tree";
import type { ExploredTree } from "./explored_tree";
import * as F from "./debugger_fixture";

// The decision of step 12 with its bounded tree.
function decisionTree(): ExploredTree {
  const t = exploredTree(F.DECISION_STEP);
  setBoundedTree(t, F.decisionPlan().tree);
  return t;
}

const keys = (t: ExploredTree) => shownNodes(t).map((n) => n.key);

describe("a decision's tree, by paths", () => {
  it("keys a path by its actions, the root by nothing", () => {
    expect(pathKey([])).toBe("");
    expect(pathKey(["N", "NW"])).toBe("N NW");
    expect(keyPath("")).toEqual([]);
    expect(keyPath("stay N")).toEqual(["stay", "N"]);
  });

  it("gives each node of the bounded tree its path from the root's children down", () => {
    const t = decisionTree();
    expect([...t.bounded.keys()]).toEqual(["", "N", "N NW", "E", "E E"]);
    expect(childKeys(t, "")).toEqual(["E", "N"]); // in the planner's action order
    expect(keys(t)).toEqual(["", "E", "E E", "N", "N NW"]);
  });

  it("keeps the first bounded tree of a decision", () => {
    const t = decisionTree();
    setBoundedTree(t, F.decisionPlan().tree.slice(0, 1));
    expect(t.bounded.size).toBe(5);
  });
});

describe("grafting a subtree", () => {
  it("puts the opened node's children under it, beside the bounded tree's", () => {
    const t = decisionTree();
    expect(graftSubtree(t, F.rootSubtree())).toBe(true);
    expect(childKeys(t, "")).toEqual(["stay", "E", "N", "NW"]);
    expect(keys(t)).toEqual(["", "stay", "E", "E E", "N", "N NW", "NW"]);
    expect(t.horizon).toBe(3);
    expect(t.lastOpen).toEqual({ path: [], nodes: 5, expanded: 5210, ms: 3.4, truncated: false });
  });

  it("makes one node of a node both trees have", () => {
    const t = decisionTree();
    graftSubtree(t, F.rootSubtree());
    const n = shownNodes(t).find((s) => s.key === "N")!;
    expect(n.bounded?.cost).toBe(9.5);
    expect(n.literal?.children).toBe(3);
    expect(n.chosen).toBe(true);
  });

  it("grafts deeper levels under the right nodes", () => {
    const t = decisionTree();
    graftSubtree(t, F.rootSubtree());
    graftSubtree(t, F.nSubtree());
    expect(childKeys(t, "N")).toEqual(["N stay", "N N", "N NW"]);
    const shown = shownNodes(t);
    const byKey = new Map(shown.map((s, i) => [s.key, i]));
    expect(shown[byKey.get("N N")!].parent).toBe(byKey.get("N"));
    expect(shown[byKey.get("N NW")!].depth).toBe(2);
  });

  it("refuses an answer about another decision", () => {
    const t = decisionTree();
    expect(graftSubtree(t, F.rootSubtree(2, 13))).toBe(false);
    expect(t.literal.size).toBe(0);
  });

  it("knows a node's children are all here only when the server sent as many as it has", () => {
    const t = decisionTree();
    expect(childrenLoaded(t, "")).toBe(false); // the bounded tree's two are not all
    graftSubtree(t, F.truncatedSubtree());
    expect(childrenLoaded(t, "")).toBe(true);
    expect(childrenLoaded(t, "stay")).toBe(false); // one of its nine came before the cut
    expect(t.lastOpen?.truncated).toBe(true);
  });

  it("ranks a literal node by its least cost over the strategies, an ended strategy left out", () => {
    expect(literalCost(F.subtreeNode(["NW"], 0, 9, [F.live(10.5, "W"), F.ended]))).toBe(10.5);
    expect(literalCost(F.subtreeNode(["NW"], 0, 9, [F.ended, F.ended]))).toBe(Infinity);
  });
});

describe("opening and collapsing", () => {
  it("says what each node is", () => {
    const t = decisionTree();
    graftSubtree(t, F.rootSubtree());
    graftSubtree(t, F.nSubtree());
    expect(nodeState(t, "")).toBe("open");
    expect(nodeState(t, "E")).toBe("unopened"); // the bounded tree shows one of its nine
    expect(nodeState(t, "N NW")).toBe("leaf"); // a catch: nothing below
    expect(nodeState(t, "N N N")).toBe("leaf"); // at the horizon (3)
  });

  it("asks for an unopened node, collapses an open one, and opens it again without asking", () => {
    const t = decisionTree();
    expect(clickNode(t, "")).toBe("open");
    graftSubtree(t, F.rootSubtree());
    expect(clickNode(t, "")).toBe("toggled");
    expect(nodeState(t, "")).toBe("collapsed");
    expect(keys(t)).toEqual([""]);
    expect(clickNode(t, "")).toBe("toggled");
    expect(keys(t)).toHaveLength(7);
  });

  it("asks again for a collapsed node whose children never all came", () => {
    const t = decisionTree();
    t.collapsed.add("E");
    expect(nodeState(t, "E")).toBe("collapsed");
    expect(clickNode(t, "E")).toBe("open");
    expect(t.collapsed.has("E")).toBe(false);
  });

  it("does nothing at a leaf", () => {
    const t = decisionTree();
    graftSubtree(t, F.nSubtree());
    expect(clickNode(t, "N NW")).toBe("none");
  });

  it("shows an opened node again that was collapsed", () => {
    const t = decisionTree();
    t.collapsed.add("N");
    graftSubtree(t, F.nSubtree());
    expect(keys(t)).toContain("N N");
  });
});

describe("finding a node by its actions", () => {
  it("reads the actions as typed", () => {
    expect(parseActionPath("N NW W")).toEqual(["N", "NW", "W"]);
    expect(parseActionPath(" n, nw > stay ")).toEqual(["N", "NW", "stay"]);
    expect(parseActionPath("now N")).toEqual(["N"]);
    expect(parseActionPath("")).toEqual([]);
    expect(parseActionPath("N UP")).toBe('"UP" is not an action (stay, E, NE, N, NW, W, SW, S, SE)');
  });

  it("opens the path one level at a time, then finds the node", () => {
    const t = decisionTree();
    const path = parseActionPath("N N") as ReturnType<typeof keyPath>;
    expect(searchStep(t, path)).toEqual({ kind: "open", path: ["N"] }); // N is the bounded tree's
    graftSubtree(t, F.nSubtree());
    expect(searchStep(t, path)).toEqual({ kind: "found", key: "N N" });
  });

  it("opens the root first when nothing is known", () => {
    const t = exploredTree(F.DECISION_STEP);
    expect(searchStep(t, ["stay"])).toEqual({ kind: "open", path: [] });
    expect(searchStep(t, [])).toEqual({ kind: "open", path: [] });
    graftSubtree(t, F.rootSubtree());
    expect(searchStep(t, ["stay"])).toEqual({ kind: "found", key: "stay" });
  });

  it("says an action is not legal where all the children are known and it is not among them", () => {
    const t = decisionTree();
    graftSubtree(t, F.rootSubtree());
    expect(searchStep(t, ["SE", "N"])).toEqual({ kind: "missing", at: 0 });
    graftSubtree(t, F.nSubtree());
    expect(searchStep(t, ["N", "NW", "W"])).toEqual({ kind: "missing", at: 2 }); // below a catch
    expect(searchText({ kind: "missing", at: 0 }, ["SE", "N"])).toBe("SE is not a legal action after the root (or nothing is below it)");
  });

  it("refuses a path deeper than the horizon once the horizon is known", () => {
    const t = decisionTree();
    expect(searchStep(t, ["N", "N", "N", "N"]).kind).toBe("open");
    graftSubtree(t, F.rootSubtree());
    expect(searchStep(t, ["N", "N", "N", "N"])).toEqual({ kind: "too_deep", horizon: 3 });
  });

  it("opens the way to a found node and marks it", () => {
    const t = decisionTree();
    graftSubtree(t, F.rootSubtree());
    graftSubtree(t, F.nSubtree());
    t.collapsed.add("");
    t.collapsed.add("N");
    revealPath(t, ["N", "N"]);
    expect(t.found).toBe("N N");
    expect(keys(t)).toContain("N N");
    expect(hasNode(t, "N N")).toBe(true);
  });
});
