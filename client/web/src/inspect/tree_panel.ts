// The RHP tree of the latest plan, depth left to right: the chosen path highlighted, each node
// coloured by its cost and labelled with its action, and a tooltip with its costs and the
// predicted hider on hover. For a cdp-watch plan the watched steps are boxed.

import { heatColour } from "../map_view";
import { nodeLabel, nodeText, showsWatch } from "../plan_text";
import { layoutTree } from "../tree_layout";
import type { LaidOutNode, TreeLayout } from "../tree_layout";
import { $ } from "./panel";
import type { PlanAt, Room } from "./state";

const SVG = "http://www.w3.org/2000/svg";

// The tree node under the mouse, by its index in the plan's tree: the tree is redrawn every step,
// and the tooltip follows the node at the same place of the new tree.
export interface TreeState {
  hoverIndex: number | null;
}

export function emptyTree(): TreeState {
  return { hoverIndex: null };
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

function links(layout: TreeLayout): SVGElement[] {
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
  const t = hi > lo ? (cost - lo) / (hi - lo) : 0;
  const [R, G, B] = heatColour(1 - t);
  return `rgb(${R | 0},${G | 0},${B | 0})`;
}

interface NodeDrawing {
  g: SVGGElement;
  circle: SVGCircleElement;
}

function nodeElement(n: LaidOutNode, fill: string, watch: boolean): NodeDrawing {
  const g = document.createElementNS(SVG, "g");
  const classes = ["node"];
  if (n.node.chosen) classes.push("chosen");
  if (watch && n.node.watched) classes.push("watched");
  g.setAttribute("class", classes.join(" "));
  g.setAttribute("transform", `translate(${n.x},${n.y})`);
  const circle = document.createElementNS(SVG, "circle");
  circle.setAttribute("r", n.node.parent < 0 ? "7" : "6");
  circle.setAttribute("fill", fill);
  const label = document.createElementNS(SVG, "text");
  label.setAttribute("x", "10");
  label.setAttribute("y", "4");
  label.textContent = nodeLabel(n.node, watch);
  g.append(circle, label);
  if (watch && n.node.watched) g.prepend(watchMark());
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
function hoverable(room: Room, tree: TreeState, n: LaidOutNode, d: NodeDrawing, watch: boolean): () => void {
  const tip = $("tooltip");
  // The strategies' names are read when shown: the room's welcome may have been replaced since.
  const show = () => placeTooltip(tip, d.circle, nodeText(n.node, room.welcome.strategies ?? [], watch));
  d.g.addEventListener("mouseenter", () => {
    tree.hoverIndex = n.index;
    show();
  });
  d.g.addEventListener("mouseleave", () => {
    tree.hoverIndex = null;
    tip.hidden = true;
  });
  return show;
}

function drawTree(room: Room, tree: TreeState, { plan }: PlanAt): void {
  const svg = $("tree") as unknown as SVGSVGElement;
  const layout = layoutTree(plan.tree);
  const watch = showsWatch(plan, room.welcome.method);
  svg.setAttribute("width", String(Math.max(600, layout.width)));
  svg.setAttribute("height", String(Math.max(120, layout.height)));
  svg.dataset.nodes = String(layout.nodes.length);
  const costs = layout.nodes.map((n) => n.node.cost).filter(Number.isFinite);
  const lo = Math.min(...costs);
  const hi = Math.max(...costs);
  const parts = links(layout);
  let reshow: (() => void) | null = null;
  for (const n of layout.nodes) {
    const d = nodeElement(n, costColour(n.node.cost, lo, hi), watch);
    const show = hoverable(room, tree, n, d, watch);
    if (tree.hoverIndex === n.index) reshow = show;
    parts.push(d.g);
  }
  svg.replaceChildren(...parts);
  if (reshow) reshow(); // placed once the new node is on the page
  else if (tree.hoverIndex !== null) $("tooltip").hidden = true;
}

export function drawTreePanel(room: Room, tree: TreeState): void {
  $("tree-caption").textContent = treeCaption(room);
  if (room.lastPlan) drawTree(room, tree, room.lastPlan);
}
