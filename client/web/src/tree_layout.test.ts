import { describe, expect, it } from "vitest";
import { chosenPath, layoutTree } from "./tree_layout";
import type { TreeNode } from "./protocol";

const pose = { row: 1, col: 1, heading: "E" as const };
const node = (parent: number, depth: number, cost: number, chosen: boolean): TreeNode => ({
  parent, depth, action: "E", seeker: pose, hider: [pose], cost, chosen,
});

// now -> a (chosen, cost 1) -> a1 (chosen); now -> b (cost 3) -> b1
const tree = [node(-1, 0, 1, true), node(0, 1, 3, false), node(0, 1, 1, true), node(2, 2, 1, true), node(1, 2, 3, false)];

describe("layoutTree", () => {
  it("lays every node out, depth along x", () => {
    const l = layoutTree(tree, 100, 20);
    expect(l.nodes).toHaveLength(5);
    const x = l.nodes.map((n) => n.x);
    expect(x[1]).toBe(x[2]);
    expect(x[3] - x[0]).toBe(200);
    expect(l.width).toBeGreaterThanOrEqual(x[3]);
  });
  it("puts the cheaper branch on top and links the chosen path", () => {
    const l = layoutTree(tree, 100, 20);
    expect(l.nodes[2].y).toBeLessThan(l.nodes[1].y);
    const chosenLinks = l.links.filter((k) => k.chosen).map((k) => [k.from.index, k.to.index]);
    expect(chosenLinks).toEqual([[0, 2], [2, 3]]);
    expect(l.links).toHaveLength(4);
  });
  it("is empty for no tree", () => {
    expect(layoutTree([]).nodes).toEqual([]);
  });
});

describe("chosenPath", () => {
  it("is the chosen nodes from the root down", () => {
    expect(chosenPath(tree).map((n) => n.depth)).toEqual([0, 1, 2]);
  });
});

describe("layoutTree of any flat tree", () => {
  it("lays out nodes of its own kind, a node without a cost last", () => {
    const flat = [
      { parent: -1, cost: 1, chosen: true, name: "root" },
      { parent: 0, cost: Infinity, chosen: false, name: "ended" },
      { parent: 0, cost: 2, chosen: false, name: "dear" },
      { parent: 0, cost: 1, chosen: true, name: "cheap" },
    ];
    const l = layoutTree(flat, 100, 20);
    const order = [...l.nodes].filter((n) => n.index > 0).sort((a, b) => a.y - b.y).map((n) => n.node.name);
    expect(order).toEqual(["cheap", "dear", "ended"]);
    expect(l.links.filter((k) => k.chosen).map((k) => k.to.node.name)).toEqual(["cheap"]);
  });
});
