// The RHP tree's layout for the inspector: the planner's bounded tree (a flat list with parent
// indices, docs/protocol.md "inspect") as a tidy tree (d3-hierarchy's Reingold-Tilford layout),
// depth running left to right, with the chosen path marked. Any flat tree of that shape lays out
// the same way: the debugger's tree, with the literal tree's opened nodes grafted in, is one.

import { stratify, tree } from "d3-hierarchy";
import type { TreeNode } from "./protocol";

// What the layout reads of a node: its parent's index (-1 for the root; parents come first), the
// cost its siblings are ordered by, and whether it is on the chosen path.
export interface LayoutNode {
  parent: number;
  cost: number;
  chosen: boolean;
}

export interface LaidOutNode<N extends LayoutNode = TreeNode> {
  index: number; // into the plan's tree
  node: N;
  x: number; // depth axis, pixels
  y: number; // breadth axis, pixels
}

export interface LaidOutLink<N extends LayoutNode = TreeNode> {
  from: LaidOutNode<N>;
  to: LaidOutNode<N>;
  chosen: boolean;
}

export interface TreeLayout<N extends LayoutNode = TreeNode> {
  nodes: LaidOutNode<N>[];
  links: LaidOutLink<N>[];
  width: number;
  height: number;
}

export function layoutTree<N extends LayoutNode = TreeNode>(nodes: N[], columnWidth = 120, rowHeight = 22): TreeLayout<N> {
  if (nodes.length === 0) return { nodes: [], links: [], width: 0, height: 0 };
  const root = stratify<N & { index: number }>()
    .id((d) => String(d.index))
    .parentId((d) => (d.parent < 0 ? null : String(d.parent)))(nodes.map((n, index) => ({ ...n, index })));
  // Children in the order of their cost, the best on top, so that the chosen path reads first.
  // A node without a cost (every branch below it ended) goes last.
  root.sort((a, b) => byCost(a.data.cost, b.data.cost) || a.data.index - b.data.index);
  const laid = tree<N & { index: number }>().nodeSize([rowHeight, columnWidth])(root);
  let minY = Infinity;
  let maxY = -Infinity;
  let maxX = 0;
  laid.each((n) => {
    minY = Math.min(minY, n.x);
    maxY = Math.max(maxY, n.x);
    maxX = Math.max(maxX, n.y);
  });
  const byIndex = new Map<number, LaidOutNode<N>>();
  const out: LaidOutNode<N>[] = [];
  laid.each((n) => {
    const { index, ...node } = n.data;
    const item = { index, node: node as unknown as N, x: n.y + 30, y: n.x - minY + rowHeight };
    byIndex.set(index, item);
    out.push(item);
  });
  out.sort((a, b) => a.index - b.index);
  const links: LaidOutLink<N>[] = [];
  for (const item of out) {
    if (item.node.parent < 0) continue;
    const from = byIndex.get(item.node.parent)!;
    links.push({ from, to: item, chosen: from.node.chosen && item.node.chosen });
  }
  return { nodes: out, links, width: maxX + 30 + columnWidth, height: maxY - minY + 2 * rowHeight };
}

function byCost(a: number, b: number): number {
  if (Number.isFinite(a) && Number.isFinite(b)) return a - b;
  return Number(!Number.isFinite(a)) - Number(!Number.isFinite(b));
}

// The chosen path's seeker cells from the root down, for drawing on the map.
export function chosenPath(nodes: TreeNode[]): TreeNode[] {
  return nodes.filter((n) => n.chosen).sort((a, b) => a.depth - b.depth);
}
