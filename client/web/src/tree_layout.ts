// The RHP tree's layout for the inspector: the planner's bounded tree (a flat list with parent
// indices, docs/protocol.md "inspect") as a tidy tree (d3-hierarchy's Reingold-Tilford layout),
// depth running left to right, with the chosen path marked.

import { stratify, tree } from "d3-hierarchy";
import type { TreeNode } from "./protocol";

export interface LaidOutNode {
  index: number; // into the plan's tree
  node: TreeNode;
  x: number; // depth axis, pixels
  y: number; // breadth axis, pixels
}

export interface LaidOutLink {
  from: LaidOutNode;
  to: LaidOutNode;
  chosen: boolean;
}

export interface TreeLayout {
  nodes: LaidOutNode[];
  links: LaidOutLink[];
  width: number;
  height: number;
}

export function layoutTree(nodes: TreeNode[], columnWidth = 120, rowHeight = 22): TreeLayout {
  if (nodes.length === 0) return { nodes: [], links: [], width: 0, height: 0 };
  const root = stratify<TreeNode & { index: number }>()
    .id((d) => String(d.index))
    .parentId((d) => (d.parent < 0 ? null : String(d.parent)))(nodes.map((n, index) => ({ ...n, index })));
  // Children in the order of their cost, the best on top, so that the chosen path reads first.
  root.sort((a, b) => a.data.cost - b.data.cost || a.data.index - b.data.index);
  const laid = tree<TreeNode & { index: number }>().nodeSize([rowHeight, columnWidth])(root);
  let minY = Infinity;
  let maxY = -Infinity;
  let maxX = 0;
  laid.each((n) => {
    minY = Math.min(minY, n.x);
    maxY = Math.max(maxY, n.x);
    maxX = Math.max(maxX, n.y);
  });
  const byIndex = new Map<number, LaidOutNode>();
  const out: LaidOutNode[] = [];
  laid.each((n) => {
    const { index, ...node } = n.data;
    const item = { index, node: node as TreeNode, x: n.y + 30, y: n.x - minY + rowHeight };
    byIndex.set(index, item);
    out.push(item);
  });
  out.sort((a, b) => a.index - b.index);
  const links: LaidOutLink[] = [];
  for (const item of out) {
    if (item.node.parent < 0) continue;
    const from = byIndex.get(item.node.parent)!;
    links.push({ from, to: item, chosen: from.node.chosen && item.node.chosen });
  }
  return { nodes: out, links, width: maxX + 30 + columnWidth, height: maxY - minY + 2 * rowHeight };
}

// The chosen path's seeker cells from the root down, for drawing on the map.
export function chosenPath(nodes: TreeNode[]): TreeNode[] {
  return nodes.filter((n) => n.chosen).sort((a, b) => a.depth - b.depth);
}
