import { describe, expect, it } from "vitest";
import { treeCaption } from "./tree_panel";
import { inspect, plan, roomAfter } from "./fixture";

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
