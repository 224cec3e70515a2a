import { describe, expect, it } from "vitest";
import { decisionCaption, shownLabel, shownText, subtreeStatsText, treeCaption } from "./tree_panel";
import type { TreeView } from "./tree_panel";
import { inspect, plan, roomAfter } from "./fixture";
import { decisionPlan, rootSubtree } from "./debugger_fixture";
import { exploredTree, graftSubtree, setBoundedTree, shownNodes } from "./explored_tree";

describe("the tree's caption", () => {
  it("says why there is no tree", () => {
    expect(treeCaption(roomAfter())).toBe("");
    expect(treeCaption(roomAfter(inspect(0, { mode: "start" })))).toBe("no plan yet (mode: start)");
  });

  it("summarises the plan, and its age while the seeker follows its queue", () => {
    const room = roomAfter(inspect(3, { plan: plan() }), inspect(4, { mode: "queue" }));
    expect(treeCaption(room)).toBe(
      '4 nodes shown of 12 expanded · chosen: E for "b" (cost 1.50) · planned at step 3, now queue · hover a node for its costs',
    );
  });

  it("explains the boxes for a cdp-watch plan", () => {
    const room = roomAfter(inspect(3, { plan: plan({ tree: plan().tree.map((n) => ({ ...n, watched: n.depth === 2 })) }) }));
    expect(treeCaption(room)).toMatch(/hover a node for its costs · boxed: the seeker sees the hider unseen; H: /);
  });
});

describe("the debugger's tree", () => {
  const view = (extra: Partial<TreeView> = {}): TreeView => ({
    live: false, selected: 12, selectedMode: "plan", step: 12, tree: null, plan: decisionPlan(), decision: null, asking: false,
    searchStatus: "", ...extra,
  });

  it("captions the selected decision, and the step that plays it", () => {
    expect(decisionCaption(view(), 7)).toBe(
      'decision of step 12 · 7 nodes shown · chosen: N for "a" (cost 9.50) · click a node to open the tree below it, again to close it',
    );
    expect(decisionCaption(view({ selected: 14, selectedMode: "queue" }), 7)).toMatch(/^decision of step 12 \(step 14, queue, plays it\) · /);
    expect(decisionCaption(view({ plan: null, asking: true }), 0)).toBe("decision of step 12 · asking the server…");
    expect(decisionCaption(view({ plan: null }), 0)).toBe("decision of step 12 · not answered (the debugger says why, below)");
    expect(decisionCaption(view({ step: null, selected: 2 }), 0)).toBe("step 2: no decision yet (the seeker has not planned)");
  });

  it("tells the latest open's answer small", () => {
    expect(subtreeStatsText(null)).toBe("");
    expect(subtreeStatsText({ path: ["N", "NW"], nodes: 90, expanded: 5210, ms: 3.44, truncated: true })).toBe(
      "opened N NW: 90 nodes · 5210 expanded · 3.4 ms · truncated",
    );
    expect(subtreeStatsText({ path: [], nodes: 10, expanded: 9, ms: 1, truncated: false })).toBe("opened the root: 10 nodes · 9 expanded · 1.0 ms");
  });

  it("labels a node by the bounded tree where it has it, else by its action and least cost", () => {
    const t = exploredTree(12);
    setBoundedTree(t, decisionPlan().tree);
    graftSubtree(t, rootSubtree());
    const byKey = new Map(shownNodes(t).map((n) => [n.key, n]));
    expect(shownLabel(byKey.get("")!, false)).toBe("now");
    expect(shownLabel(byKey.get("N")!, false)).toBe("N  9.50");
    expect(shownLabel(byKey.get("stay")!, false)).toBe("stay  10.00");
    const allEnded = { ...byKey.get("NW")!, cost: Infinity };
    expect(shownLabel(allEnded, false)).toBe("NW  ended");
  });

  it("tells a literal node per strategy, and a bounded one as before", () => {
    const t = exploredTree(12);
    setBoundedTree(t, decisionPlan().tree);
    graftSubtree(t, rootSubtree());
    const byKey = new Map(shownNodes(t).map((n) => [n.key, n]));
    expect(shownText(byKey.get("NW")!, ["a", "b"], false)).toMatch(/^path NW · depth 1\n[\s\S]*\n {2}b {18}ended: caught above this node$/);
    expect(shownText(byKey.get("E E")!, ["a", "b"], false)).toMatch(/^depth 2 {2}action E\n[\s\S]*predicted hider:\n/);
  });
});
