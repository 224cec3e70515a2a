// The RHP tree, depth left to right: the chosen path highlighted, each node coloured by its cost
// and labelled with its action, and a tooltip with its costs and the predicted hider on hover.
// For a cdp-watch plan the watched steps are boxed.
//
// Live, it is the latest plan's bounded tree. With a decision selected on the timeline it is that
// decision's, and the planner debugger's: a click on a node asks for the literal tree below it
// (`open`, as many levels as the depth selector says) and grafts the answer in, a second click
// collapses it; the search box finds a node by its actions and opens the path to it. A node of
// the literal tree tells, per strategy, the hider's predicted pose, the catch, the best branch's
// parts, its cost and next action.

import { heatColour } from "../map_view";
import { literalNodeText, nodeLabel, nodeText, poseText, showsWatch } from "../plan_text";
import type { DecisionReply, Plan } from "../protocol";
import { layoutTree } from "../tree_layout";
import type { LaidOutNode, TreeLayout } from "../tree_layout";
import { shownNodes } from "./explored_tree";
import type { ExploredTree, ShownNode, SubtreeStats } from "./explored_tree";
import { $, colourOf } from "./panel";
import type { Room } from "./state";

const SVG = "http://www.w3.org/2000/svg";

// The node under the mouse, by its path: the tree is redrawn every step and after every answer,
// and the tooltip follows the node at the same path of the new tree.
export interface TreeState {
  hoverKey: string | null;
  scrolledTo: string | null; // the found node last scrolled into view, once per search
}

export function emptyTree(): TreeState {
  return { hoverKey: null, scrolledTo: null };
}

// What the panel shows: the live plan, or the selected step's decision.
export interface TreeView {
  live: boolean;
  selected: number | null; // the timeline's step
  selectedMode: string | null;
  step: number | null; // the decision shown
  tree: ExploredTree | null;
  plan: Plan | null;
  decision: DecisionReply | null; // its answer, with the belief; null live or while asked
  asking: boolean; // its `decision` question is waiting for the answer
  searchStatus: string;
}

export function treeCaption(room: Room): string {
  const { lastPlan, latest } = room;
  if (!lastPlan) return latest ? `no plan yet (mode: ${latest.mode})` : "";
  const plan = lastPlan.plan;
  const age = latest && latest.step !== lastPlan.step ? ` · planned at step ${lastPlan.step}, now ${latest.mode}` : "";
  return (
    `${plan.tree.length} nodes shown of ${plan.expanded} expanded · chosen: ${plan.action} ` +
    `for "${plan.strategy}" (cost ${plan.cost.toFixed(2)})${age} · hover a node for its costs` +
    (showsWatch(plan, room.welcome.method) ? " · boxed: the seeker sees the hider unseen; H: the belief's entropy after (nats)" : "")
  );
}

// The caption of a selected decision: which step it is, the step selected when that plays it,
// and what the tree holds.
export function decisionCaption(view: TreeView, shown: number): string {
  const { selected, step, plan } = view;
  if (step === null) return `step ${selected}: no decision yet (the seeker has not planned)`;
  const plays = selected !== null && selected !== step ? ` (step ${selected}, ${view.selectedMode}, plays it)` : "";
  if (!plan) return `decision of step ${step}${plays} · ${view.asking ? "asking the server…" : "not answered (the debugger says why, below)"}`;
  return (
    `decision of step ${step}${plays} · ${shown} nodes shown · chosen: ${plan.action} for "${plan.strategy}" ` +
    `(cost ${plan.cost.toFixed(2)}) · click a node to open the tree below it, again to close it`
  );
}

export function subtreeStatsText(s: SubtreeStats | null): string {
  if (!s) return "";
  const where = s.path.length ? s.path.join(" ") : "the root";
  return `opened ${where}: ${s.nodes} nodes · ${s.expanded} expanded · ${s.ms.toFixed(1)} ms${s.truncated ? " · truncated" : ""}`;
}

function links(layout: TreeLayout<ShownNode>): SVGElement[] {
  return layout.links.map((l) => {
    const path = document.createElementNS(SVG, "path");
    const mx = (l.from.x + l.to.x) / 2;
    path.setAttribute("d", `M${l.from.x},${l.from.y} C${mx},${l.from.y} ${mx},${l.to.y} ${l.to.x},${l.to.y}`);
    path.setAttribute("class", l.chosen ? "link chosen" : "link");
    return path;
  });
}

// Around a node where the seeker sees the hider while unseen (cdp-watch's predicted observation).
// A square, not a ring: the node's one circle is what the pointer and the browser tests find.
function watchMark(): SVGRectElement {
  const mark = document.createElementNS(SVG, "rect");
  for (const [k, v] of [["x", "-10"], ["y", "-10"], ["width", "20"], ["height", "20"], ["rx", "4"]]) mark.setAttribute(k, v);
  mark.setAttribute("class", "watch-mark");
  return mark;
}

// The node's cost as a colour on the heatmap's scale over the tree's finite costs: cheap is bright.
function costColour(cost: number, lo: number, hi: number): string {
  if (!Number.isFinite(cost)) return "#555b66";
  const t = hi > lo ? (cost - lo) / (hi - lo) : 0;
  const [R, G, B] = heatColour(1 - t);
  return `rgb(${R | 0},${G | 0},${B | 0})`;
}

// A node's label: the bounded tree's when it has the node, else the action and the least cost.
export function shownLabel(n: ShownNode, watch: boolean): string {
  if (n.bounded) return nodeLabel(n.bounded, watch);
  if (n.depth === 0) return "now";
  return Number.isFinite(n.cost) ? `${n.action}  ${n.cost.toFixed(2)}` : `${n.action}  ended`;
}

export function shownText(n: ShownNode, names: string[], watch: boolean): string {
  if (n.literal) return literalNodeText(n.literal, names, watch, n.bounded);
  return n.bounded ? nodeText(n.bounded, names, watch) : "";
}

// The sign in a node's circle: + it opens, − it closes, nothing at a leaf.
const GLYPH = { unopened: "+", collapsed: "+", open: "−", leaf: "" } as const;

interface NodeDrawing {
  g: SVGGElement;
  circle: SVGCircleElement;
}

function nodeClasses(n: ShownNode, watch: boolean, found: string | null): string {
  const classes = ["node", n.state];
  if (n.chosen) classes.push("chosen");
  if (watch && n.bounded?.watched) classes.push("watched");
  if (n.literal) classes.push("literal");
  if (found === n.key) classes.push("found");
  return classes.join(" ");
}

function setData(g: SVGGElement, n: ShownNode, shownChildren: number): void {
  g.dataset.path = n.key;
  g.dataset.depth = String(n.depth);
  g.dataset.state = n.state;
  g.dataset.children = n.literal ? String(n.literal.children) : "";
  g.dataset.shown = String(shownChildren);
}

function nodeElement(l: LaidOutNode<ShownNode>, fill: string, watch: boolean, found: string | null, shownChildren: number): NodeDrawing {
  const n = l.node;
  const g = document.createElementNS(SVG, "g");
  g.setAttribute("class", nodeClasses(n, watch, found));
  g.setAttribute("transform", `translate(${l.x},${l.y})`);
  setData(g, n, shownChildren);
  const circle = document.createElementNS(SVG, "circle");
  circle.setAttribute("r", n.depth === 0 ? "7" : "6");
  circle.setAttribute("fill", fill);
  const glyph = document.createElementNS(SVG, "text");
  glyph.setAttribute("class", "glyph");
  glyph.setAttribute("y", "3.5");
  glyph.textContent = GLYPH[n.state];
  const label = document.createElementNS(SVG, "text");
  label.setAttribute("x", "10");
  label.setAttribute("y", "4");
  label.textContent = shownLabel(n, watch);
  g.append(circle, glyph, label);
  if (watch && n.bounded?.watched) g.prepend(watchMark());
  return { g, circle };
}

// Fixed to the window, next to the node, on the side with room: the tree scrolls sideways.
function placeTooltip(tip: HTMLElement, circle: SVGCircleElement, text: string): void {
  tip.hidden = false;
  tip.textContent = text;
  const box = circle.getBoundingClientRect();
  const right = box.right + 12 + tip.offsetWidth < window.innerWidth;
  tip.style.left = `${right ? box.right + 12 : box.left - 12 - tip.offsetWidth}px`;
  tip.style.top = `${Math.max(4, Math.min(window.innerHeight - tip.offsetHeight - 4, box.top - 8))}px`;
}

// Hovering a node shows its tooltip and remembers it; returns what shows it again.
function hoverable(room: Room, tree: TreeState, n: ShownNode, d: NodeDrawing, watch: boolean): () => void {
  const tip = $("tooltip");
  // The strategies' names are read when shown: the room's welcome may have been replaced since.
  const show = () => placeTooltip(tip, d.circle, shownText(n, room.welcome.strategies ?? [], watch));
  d.g.addEventListener("mouseenter", () => {
    tree.hoverKey = n.key;
    show();
  });
  d.g.addEventListener("mouseleave", () => {
    tree.hoverKey = null;
    tip.hidden = true;
  });
  return show;
}

export interface TreeHandlers {
  onNode: (key: string) => void; // a click: open, collapse or open again
}

function drawNodes(room: Room, view: TreeView, tree: TreeState, handlers: TreeHandlers): number {
  const svg = $("tree") as unknown as SVGSVGElement;
  const nodes = view.tree ? shownNodes(view.tree) : [];
  const layout = layoutTree(nodes);
  const watch = !!view.plan && showsWatch(view.plan, room.welcome.method);
  svg.setAttribute("width", String(Math.max(600, layout.width)));
  svg.setAttribute("height", String(Math.max(120, layout.height)));
  svg.dataset.nodes = String(layout.nodes.length);
  svg.dataset.view = view.live ? "live" : "decision";
  svg.dataset.step = view.step === null ? "" : String(view.step);
  const costs = layout.nodes.map((n) => n.node.cost).filter(Number.isFinite);
  const lo = Math.min(...costs);
  const hi = Math.max(...costs);
  const childCount = new Map<number, number>();
  for (const n of nodes) childCount.set(n.parent, (childCount.get(n.parent) ?? 0) + 1);
  const found = view.tree?.found ?? null;
  const parts = links(layout);
  let reshow: (() => void) | null = null;
  let foundElement: SVGGElement | null = null;
  for (const l of layout.nodes) {
    const d = nodeElement(l, costColour(l.node.cost, lo, hi), watch, found, childCount.get(l.index) ?? 0);
    const show = hoverable(room, tree, l.node, d, watch);
    d.g.addEventListener("click", () => handlers.onNode(l.node.key));
    if (tree.hoverKey === l.node.key) reshow = show;
    if (found === l.node.key) foundElement = d.g;
    parts.push(d.g);
  }
  svg.replaceChildren(...parts);
  if (reshow) reshow(); // placed once the new node is on the page
  else if (tree.hoverKey !== null) $("tooltip").hidden = true;
  scrollToFound(view, tree, foundElement);
  return layout.nodes.length;
}

// A found node is brought into view once, not on every redraw after.
function scrollToFound(view: TreeView, tree: TreeState, el: SVGGElement | null): void {
  const key = el && view.tree ? `${view.tree.step}:${view.tree.found}` : null;
  if (!el || key === tree.scrolledTo) return;
  tree.scrolledTo = key;
  el.scrollIntoView?.({ block: "nearest", inline: "center" });
}

// The decision's belief (after its step's update), a small bar per strategy, and the poses it
// was made from.
function drawDecisionBelief(room: Room, decision: DecisionReply | null): void {
  const box = $("tree-belief");
  box.hidden = !decision;
  if (!decision) return;
  const names = room.welcome.strategies ?? [];
  const head = document.createElement("span");
  head.className = "hint";
  head.textContent =
    `step ${decision.step}: seeker ${poseText(decision.seeker)} · hider seen at ${poseText(decision.hider)} · ` +
    `decided in ${decision.planning_ms.toFixed(2)} ms · belief:`;
  const chips = decision.belief.map((p, i) => {
    const chip = document.createElement("span");
    chip.className = "belief-chip";
    chip.dataset.p = p.toFixed(4);
    const bar = document.createElement("i");
    bar.style.width = `${Math.round(40 * p)}px`;
    bar.style.background = colourOf(i);
    chip.append(bar, `${names[i] ?? i} ${p.toFixed(2)}`);
    return chip;
  });
  box.replaceChildren(head, ...chips);
}

export function drawTreePanel(room: Room, view: TreeView, tree: TreeState, handlers: TreeHandlers): void {
  const shown = view.tree || !view.live ? drawNodes(room, view, tree, handlers) : 0;
  $("tree-caption").textContent = view.live ? treeCaption(room) : decisionCaption(view, shown);
  drawDecisionBelief(room, view.live ? null : view.decision);
  $("subtree-stats").textContent = subtreeStatsText(view.tree?.lastOpen ?? null);
  $("tree-search-status").textContent = view.searchStatus;
}

// The depth selector's levels for the next `open`.
export function openDepth(): number {
  return Number($<HTMLSelectElement>("open-depth").value) || 1;
}

// `onLeave`: the pointer left the tree. A node redrawn under a still pointer never hears it leave
// (the element it entered is gone), so the tree as a whole, which stays, says so.
export function bindTreeTools(onSearch: (text: string) => void, onLeave: () => void): void {
  $<HTMLFormElement>("tree-search-form").addEventListener("submit", (ev) => {
    ev.preventDefault();
    onSearch($<HTMLInputElement>("tree-search").value);
  });
  $("tree").addEventListener("mouseleave", () => {
    $("tooltip").hidden = true;
    onLeave();
  });
}
