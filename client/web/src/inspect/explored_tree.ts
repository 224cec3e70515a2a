// One decision's tree as the debugger shows it: the plan's bounded tree (the chosen path and the
// best alternative first actions, from `inspect` or `decision`), with the nodes of the literal
// tree of Alg. 1 that the inspector opened (`open` -> `subtree`) grafted in by their action
// paths. A node is known by its path from the decision's state ([] for the root), so a node of
// the bounded tree and the same node of the literal tree are one node with both records.
//
// Nodes can be collapsed and opened again without asking the server twice, and a node can be
// found by its action sequence, opening the path to it one level at a time. No page here: the
// tree panel draws what shownNodes() lays out.

import { ACTIONS } from "../protocol";
import type { Action, EndedStrategy, NodeStrategy, SubtreeNode, SubtreeReply, TreeNode } from "../protocol";

// A path as a map key: its actions with spaces, "" for the root (actions hold no spaces).
export const pathKey = (path: readonly Action[]): string => path.join(" ");
export const keyPath = (key: string): Action[] => (key === "" ? [] : (key.split(" ") as Action[]));
const parentKey = (key: string): string => pathKey(keyPath(key).slice(0, -1));

// What the latest `subtree` answer said of itself, shown small under the tree.
export interface SubtreeStats {
  path: Action[];
  nodes: number;
  expanded: number;
  ms: number;
  truncated: boolean;
}

export interface ExploredTree {
  step: number; // the decision's
  horizon: number | null; // from the first `subtree`; the plan does not carry it
  bounded: Map<string, TreeNode>;
  literal: Map<string, SubtreeNode>;
  kids: Map<string, Set<string>>; // the children known of each node, from either tree
  collapsed: Set<string>;
  found: string | null; // the node the search found, marked until the next search
  lastOpen: SubtreeStats | null;
}

export function exploredTree(step: number): ExploredTree {
  return {
    step, horizon: null, bounded: new Map(), literal: new Map(), kids: new Map(), collapsed: new Set(), found: null,
    lastOpen: null,
  };
}

function link(t: ExploredTree, key: string): void {
  if (key === "") return;
  const up = parentKey(key);
  let set = t.kids.get(up);
  if (!set) t.kids.set(up, (set = new Set()));
  set.add(key);
}

// The plan's bounded tree, a flat list with parent indices: each node's path is its parent's and
// its own action (the root's action is the tree's "stay", not a move).
export function setBoundedTree(t: ExploredTree, nodes: readonly TreeNode[]): void {
  if (t.bounded.size > 0) return; // a decision's tree does not change: the first one stays
  const keys: string[] = [];
  nodes.forEach((n, i) => {
    const key = n.parent < 0 ? "" : pathKey([...keyPath(keys[n.parent]), n.action]);
    keys[i] = key;
    t.bounded.set(key, n);
    link(t, key);
  });
}

// A `subtree` answer's nodes under the node it opened, which is shown open. An answer for
// another decision is not this tree's: false, and nothing changes.
export function graftSubtree(t: ExploredTree, reply: SubtreeReply): boolean {
  if (reply.step !== t.step) return false;
  t.horizon = reply.horizon;
  for (const n of reply.nodes) {
    const key = pathKey(n.path);
    t.literal.set(key, n);
    link(t, key);
  }
  t.collapsed.delete(pathKey(reply.path));
  t.lastOpen = { path: reply.path, nodes: reply.nodes.length, expanded: reply.expanded, ms: reply.ms, truncated: reply.truncated };
  return true;
}

export const hasNode = (t: ExploredTree, key: string): boolean => t.bounded.has(key) || t.literal.has(key);

// The children known of a node, in the planner's action order.
export function childKeys(t: ExploredTree, key: string): string[] {
  const order = (k: string) => ACTIONS.indexOf(keyPath(k).at(-1)!);
  return [...(t.kids.get(key) ?? [])].sort((a, b) => order(a) - order(b));
}

// All of a node's children are here once the literal tree has sent as many as it says it has; a
// truncated answer may have sent only some of the last level's.
export function childrenLoaded(t: ExploredTree, key: string): boolean {
  const node = t.literal.get(key);
  if (!node) return false;
  return childKeys(t, key).filter((k) => t.literal.has(k)).length >= node.children;
}

export type NodeState = "leaf" | "open" | "collapsed" | "unopened";

// leaf: nothing below (the horizon, or every branch ended); open: all its children shown;
// collapsed: its children hidden; unopened: the literal tree's children not asked for yet (the
// bounded tree may show some of them).
export function nodeState(t: ExploredTree, key: string): NodeState {
  const lit = t.literal.get(key);
  const depth = keyPath(key).length;
  if ((lit && lit.children === 0) || (t.horizon !== null && depth >= t.horizon)) return "leaf";
  if (t.collapsed.has(key) && t.kids.has(key)) return "collapsed";
  return childrenLoaded(t, key) ? "open" : "unopened";
}

// A click on a node: an unopened node asks the server for its children ("open"); an open one
// collapses and a collapsed one opens again ("toggled"), asking only if its children never came.
export function clickNode(t: ExploredTree, key: string): "open" | "toggled" | "none" {
  const state = nodeState(t, key);
  if (state === "leaf") return "none";
  if (state === "collapsed") {
    t.collapsed.delete(key);
    return childrenLoaded(t, key) ? "toggled" : "open";
  }
  if (state === "unopened") return "open";
  t.collapsed.add(key);
  return "toggled";
}

// A node as the panel draws it, with the parent's index in the same list (for tree_layout.ts).
export interface ShownNode {
  parent: number;
  key: string;
  path: Action[];
  depth: number;
  action: Action | null; // null for the root
  cost: number; // the planner's: least over the strategies; Infinity when every branch ended
  chosen: boolean;
  state: NodeState;
  bounded?: TreeNode;
  literal?: SubtreeNode;
}

const isLive = (s: NodeStrategy | EndedStrategy): s is NodeStrategy => !("ended" in s);

// The plan compares branches by their least cost over the strategies, so a literal node is
// ranked by that; a node only the bounded tree has keeps the bounded tree's cost.
export function literalCost(n: SubtreeNode): number {
  return Math.min(Infinity, ...n.strategies.filter(isLive).map((s) => s.cost));
}

function shown(t: ExploredTree, key: string, parent: number): ShownNode {
  const bounded = t.bounded.get(key);
  const literal = t.literal.get(key);
  const path = keyPath(key);
  return {
    parent, key, path, depth: path.length, action: path.at(-1) ?? null,
    cost: bounded?.cost ?? (literal ? literalCost(literal) : Infinity),
    chosen: !!(bounded?.chosen || literal?.chosen), state: nodeState(t, key), bounded, literal,
  };
}

// The nodes to draw, depth first from the root in action order, without what is collapsed.
export function shownNodes(t: ExploredTree): ShownNode[] {
  const out: ShownNode[] = [];
  const walk = (key: string, parent: number) => {
    const index = out.length;
    out.push(shown(t, key, parent));
    if (t.collapsed.has(key)) return;
    for (const k of childKeys(t, key)) if (hasNode(t, k)) walk(k, index);
  };
  if (hasNode(t, "")) walk("", -1);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Finding a node by its action sequence ("N NW W").

// The actions as the inspector types them: separated by spaces, commas or arrows, in any case
// ("n nw w", "N, NW, W"); "now", the root's label, may lead. An error's text for anything else.
export function parseActionPath(text: string): Action[] | string {
  const words = text.split(/[\s,>→]+/).filter((w) => w !== "");
  if (words[0]?.toLowerCase() === "now") words.shift();
  const path: Action[] = [];
  for (const w of words) {
    const a = w.toLowerCase() === "stay" ? "stay" : (w.toUpperCase() as Action);
    if (!ACTIONS.includes(a)) return `"${w}" is not an action (${ACTIONS.join(", ")})`;
    path.push(a);
  }
  return path;
}

export type SearchStep =
  | { kind: "found"; key: string }
  | { kind: "open"; path: Action[] } // ask for this node's children, then look again
  | { kind: "missing"; at: number } // path[at] is not a legal action after path[0..at)
  | { kind: "too_deep"; horizon: number };

// The next thing to do to reach a node: down the path while the nodes are known; the first node
// whose child is not known is opened, unless all its children are here, when the action is not
// legal there (or the node is a leaf).
export function searchStep(t: ExploredTree, path: readonly Action[]): SearchStep {
  if (t.horizon !== null && path.length > t.horizon) return { kind: "too_deep", horizon: t.horizon };
  for (let i = 0; i < path.length; i++) {
    if (hasNode(t, pathKey(path.slice(0, i + 1)))) continue;
    const at = path.slice(0, i);
    if (childrenLoaded(t, pathKey(at))) return { kind: "missing", at: i };
    return { kind: "open", path: at };
  }
  return hasNode(t, pathKey(path)) ? { kind: "found", key: pathKey(path) } : { kind: "open", path: [] };
}

// Shows the path to a found node: its ancestors open, the node marked.
export function revealPath(t: ExploredTree, path: readonly Action[]): void {
  for (let i = 0; i < path.length; i++) t.collapsed.delete(pathKey(path.slice(0, i)));
  t.found = pathKey(path);
}

// Why a search stopped, in words.
export function searchText(step: SearchStep, path: readonly Action[]): string {
  const shown = (p: readonly Action[]) => (p.length ? p.join(" ") : "the root");
  switch (step.kind) {
    case "found":
      return `found ${shown(path)}`;
    case "open":
      return `opening ${shown(step.path)}…`;
    case "missing":
      return `${path[step.at]} is not a legal action after ${shown(path.slice(0, step.at))} (or nothing is below it)`;
    case "too_deep":
      return `${path.length} actions is deeper than the horizon (${step.horizon})`;
  }
}
