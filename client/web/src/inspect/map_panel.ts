// The map: both agents and their cones, the CDP heatmap with its key, the seeker's chosen path of
// the latest plan, the hider's predicted path under the strategy that plan was made for, and its
// predicted pose at the horizon under every strategy. The three toggles above the map pick the
// layers.
//
// drawMap (map_view.ts, shared with the play page) draws the layout and the heatmap; this panel
// draws the rest over them, in an order of its own: the cones, the CDPs' outline, the paths, the
// predicted poses, then the agents and their names last. A large room has hundreds of CDPs, and
// with a box round each of them over everything, and the orange path on the heatmap's orange,
// the hider and the seeker were lost among them: the outline goes round the CDPs' regions, thin
// and translucent, and the paths, the poses and the agents are drawn with a casing that stands
// out on the light floor, the heatmap and the walls alike.

import { GridModel } from "../grid";
import { arrowPath, cellPixels, drawMap } from "../map_view";
import type { Agent } from "../map_view";
import { headingDegrees } from "../protocol";
import type { CdpMapMessage, CellRC, Plan } from "../protocol";
import { chosenPath } from "../tree_layout";
import { font, style } from "../style";
import { $, colourOf } from "./panel";
import type { Room } from "./state";

export interface Layers {
  heat: boolean;
  cones: boolean;
  plan: boolean;
}

export interface Scene {
  agents: Agent[];
  paths: { cells: CellRC[]; colour: string }[];
}

const TOGGLES = ["t-heat", "t-cones", "t-plan"];

// The longer side of the map, in CSS pixels.
const MAP_SIZE = 560;
// A swatch of the heatmap's key, in CSS pixels.
const KEY_CELL = 26;

// The toggles are read when the map is drawn, so the checkboxes are the only copy of them.
function readLayers(): Layers {
  const on = (id: string) => $<HTMLInputElement>(id).checked;
  return { heat: on("t-heat"), cones: on("t-cones"), plan: on("t-plan") };
}

export function bindMapToggles(onChange: () => void): void {
  for (const id of TOGGLES) $(id).addEventListener("change", onChange);
}

// Added before the agents: they are drawn in order, so the real poses end up on top.
function addPlan(scene: Scene, plan: Plan, strategies: string[]): void {
  const chosen = chosenPath(plan.tree);
  scene.paths.push({ cells: chosen.map((n) => [n.seeker.row, n.seeker.col]), colour: "#f0a030" });
  // The hider's predicted path under the strategy the plan was made for.
  const k = strategies.indexOf(plan.strategy);
  const hider = style().agents.hider.colour.slice(0, 7);
  if (k >= 0) scene.paths.push({ cells: chosen.map((n) => [n.hider[k].row, n.hider[k].col]), colour: `${hider}99` });
  const last = chosen[chosen.length - 1];
  last?.hider.forEach((pose, i) =>
    scene.agents.push({ pose, colour: colourOf(i), label: strategies[i] ?? "", ghost: true }),
  );
}

export function mapScene(room: Room, layers: Layers): Scene {
  const scene: Scene = { agents: [], paths: [] };
  const m = room.latest;
  if (!m) return scene;
  const strategies = room.welcome.strategies ?? m.belief.map((b) => b.strategy);
  const plan = room.lastPlan?.plan;
  if (layers.plan && plan) addPlan(scene, plan, strategies);
  const cone = layers.cones ? room.welcome.map.field_of_view : undefined;
  // The agents in the style's colours; named as the researcher names them, not the participant.
  const { hider, seeker } = style().agents;
  scene.agents.push({ pose: m.hider, colour: hider.colour, label: "hider", role: "hider", cone });
  scene.agents.push({ pose: m.seeker, colour: seeker.colour, label: "seeker", role: "seeker", cone });
  return scene;
}

// What the map shows besides the heatmap, whose key says what its colours are.
export function mapLegend(room: Room, layers: Layers): string {
  const { latest: m, lastPlan } = room;
  const legend = [
    m ? `hider sees seeker: ${m.hider_sees_seeker ? "yes" : "no"} · seeker sees hider: ${m.seeker_sees_hider ? "yes" : "no"}` : "",
    layers.plan && lastPlan
      ? `orange: the seeker's chosen path (planned at step ${lastPlan.step}); light blue: the hider's predicted ` +
        `path under that plan's strategy; outlines: the hider's predicted pose at the horizon per strategy, ` +
        `in the belief's colours`
      : "",
  ];
  return legend.filter(Boolean).join(" · ");
}

// A segment between two cell corners, [col0, row0, col1, row1], in cells.
export type Segment = [number, number, number, number];

// The CDPs' outline: the cell edges between a CDP and a cell that is not one, so that a region of
// CDPs is drawn as one shape and the cells inside it keep the heatmap's colour unhidden.
export function cdpOutline(critical: readonly CellRC[]): Segment[] {
  const set = new Set(critical.map(([r, c]) => `${r},${c}`));
  const is = (r: number, c: number) => set.has(`${r},${c}`);
  const out: Segment[] = [];
  for (const [r, c] of critical) {
    if (!is(r - 1, c)) out.push([c, r, c + 1, r]);
    if (!is(r + 1, c)) out.push([c, r + 1, c + 1, r + 1]);
    if (!is(r, c - 1)) out.push([c, r, c, r + 1]);
    if (!is(r, c + 1)) out.push([c + 1, r, c + 1, r + 1]);
  }
  return out;
}

// Dark and translucent, over the heatmap's light colours and the grey walls alike.
function strokeOutline(ctx: CanvasRenderingContext2D, segments: Segment[], px: number): void {
  ctx.strokeStyle = "rgba(16, 8, 32, 0.6)";
  ctx.lineWidth = Math.max(1.5, px / 12);
  ctx.lineCap = "square";
  ctx.beginPath();
  for (const [c0, r0, c1, r1] of segments) {
    ctx.moveTo(c0 * px, r0 * px);
    ctx.lineTo(c1 * px, r1 * px);
  }
  ctx.stroke();
}

function rgba(colour: string, alpha: number): string {
  const n = parseInt(colour.slice(1, 7), 16); // colours here are #rrggbb, maybe with an alpha
  return `rgba(${(n >> 16) & 255}, ${(n >> 8) & 255}, ${n & 255}, ${alpha})`;
}

const CASING = "rgba(16, 18, 23, 0.85)";

// The cone as the sector of the field of view, its edge drawn so that it shows on the heatmap.
function drawCone(ctx: CanvasRenderingContext2D, a: Agent, px: number): void {
  if (!a.cone) return;
  const x = (a.pose.col + 0.5) * px;
  const y = (a.pose.row + 0.5) * px;
  const h = (headingDegrees(a.pose.heading) * Math.PI) / 180;
  const half = (a.cone.angle * Math.PI) / 360;
  // Canvas angles grow clockwise (y down); headings counter-clockwise: negated.
  ctx.beginPath();
  ctx.moveTo(x, y);
  ctx.arc(x, y, a.cone.range * px, -h - half, -h + half);
  ctx.closePath();
  ctx.fillStyle = rgba(a.colour, 0.2);
  ctx.fill();
  ctx.strokeStyle = rgba(a.colour, 0.8);
  ctx.lineWidth = 1.5;
  ctx.stroke();
}

function drawPath(ctx: CanvasRenderingContext2D, path: Scene["paths"][number], px: number): void {
  if (path.cells.length < 2) return;
  ctx.beginPath();
  path.cells.forEach(([r, c], i) => (i === 0 ? ctx.moveTo((c + 0.5) * px, (r + 0.5) * px) : ctx.lineTo((c + 0.5) * px, (r + 0.5) * px)));
  ctx.lineJoin = "round";
  ctx.lineCap = "round";
  const width = Math.max(2.5, px / 5);
  ctx.strokeStyle = CASING;
  ctx.lineWidth = width + 3;
  ctx.stroke();
  ctx.strokeStyle = path.colour;
  ctx.lineWidth = width;
  ctx.stroke();
}

// An agent is an arrow pointing its heading, as on the play page's map, but larger: filled, with
// a white halo and a dark edge. A predicted pose is its outline only, in the strategy's colour on
// a dark casing.
function drawAgent(ctx: CanvasRenderingContext2D, a: Agent, px: number): void {
  const h = (headingDegrees(a.pose.heading) * Math.PI) / 180;
  const r = Math.max(7, px * (a.ghost ? 0.45 : 0.58));
  ctx.save();
  ctx.translate((a.pose.col + 0.5) * px, (a.pose.row + 0.5) * px);
  arrowPath(ctx, h, r);
  ctx.lineJoin = "round";
  if (a.ghost) {
    ctx.strokeStyle = CASING;
    ctx.lineWidth = 4;
    ctx.stroke();
    ctx.strokeStyle = a.colour;
    ctx.lineWidth = 2;
    ctx.stroke();
  } else {
    ctx.strokeStyle = "#ffffff";
    ctx.lineWidth = 4;
    ctx.stroke();
    ctx.fillStyle = a.colour;
    ctx.fill();
    ctx.strokeStyle = "#101217";
    ctx.lineWidth = 1.2;
    ctx.stroke();
  }
  ctx.restore();
}

// Above the agent, or below it on the top row, where above is off the map.
function drawLabel(ctx: CanvasRenderingContext2D, a: Agent, px: number): void {
  ctx.font = font(Math.max(10, px * 0.55), true);
  ctx.textAlign = "center";
  ctx.textBaseline = "middle";
  ctx.fillStyle = "#fff";
  ctx.strokeStyle = "rgba(0,0,0,0.8)";
  ctx.lineWidth = 3;
  ctx.lineJoin = "round";
  const x = (a.pose.col + 0.5) * px;
  const y = (a.pose.row < 1 ? a.pose.row + 1.5 : a.pose.row - 0.5) * px;
  ctx.strokeText(a.label, x, y);
  ctx.fillText(a.label, x, y);
}

// The canvas takes the map's shape, so that a map that is not square leaves no empty band.
function fitMapCanvas(canvas: HTMLCanvasElement, grid: GridModel): void {
  const px = Math.max(4, Math.floor(MAP_SIZE / Math.max(grid.rows, grid.cols)));
  if (canvas.width !== grid.cols * px) canvas.width = grid.cols * px;
  if (canvas.height !== grid.rows * px) canvas.height = grid.rows * px;
}

// The key's swatches: every strategy_div from 1 (the strategies agree: no colour) to the map's
// largest.
export function heatKeyValues(cdp: CdpMapMessage): number[] {
  const max = Math.max(1, ...cdp.divergence.map((v) => v[2]));
  return Array.from({ length: max }, (_, i) => i + 1);
}

export function heatKeyText(cdp: CdpMapMessage): string {
  return (
    `colour: strategy_div, how many different moves the hider's strategies make at the cell when the ` +
    `hider does not see the seeker (1: they all agree, no colour) · outlined: the ${cdp.critical.length} ` +
    `CDPs, strategy_div >= ${cdp.theta} · the planner counts the CDPs within ${cdp.radius} steps of the hider`
  );
}

// The swatches are drawn by drawMap itself, on a strip of floor holding each value once: drawMap
// scales its colours to the largest value it is given, which is the map's, so that a swatch is
// exactly the colour of a cell of that value on the map; the values that are CDPs get the map's
// outline.
function drawHeatKey(cdp: CdpMapMessage): void {
  const values = heatKeyValues(cdp);
  const canvas = $<HTMLCanvasElement>("heat-key");
  canvas.width = values.length * KEY_CELL;
  canvas.height = KEY_CELL;
  canvas.dataset.values = values.join(" ");
  const strip = new GridModel({
    name: "key", rows: 1, cols: values.length, cell_size: 1, connectivity: 8,
    field_of_view: { angle: 90, range: 1 }, grid: [".".repeat(values.length)],
  });
  const critical: CellRC[] = values.flatMap((v, i): CellRC[] => (v >= cdp.theta ? [[0, i]] : []));
  drawMap(canvas, { grid: strip, heat: { divergence: values.map((v, i) => [0, i, v]), critical: [], theta: cdp.theta }, agents: [] });
  const ctx = canvas.getContext("2d");
  if (!ctx) return;
  strokeOutline(ctx, cdpOutline(critical), KEY_CELL);
  ctx.font = font(12, true);
  ctx.textAlign = "center";
  ctx.textBaseline = "middle";
  ctx.lineWidth = 3;
  ctx.strokeStyle = "rgba(0,0,0,0.75)";
  ctx.fillStyle = "#fff";
  values.forEach((v, i) => {
    ctx.strokeText(String(v), (i + 0.5) * KEY_CELL, KEY_CELL / 2);
    ctx.fillText(String(v), (i + 0.5) * KEY_CELL, KEY_CELL / 2);
  });
}

export function drawMapPanel(room: Room): void {
  const layers = readLayers();
  const scene = mapScene(room, layers);
  const canvas = $<HTMLCanvasElement>("map");
  fitMapCanvas(canvas, room.grid);
  const cdp = layers.heat ? room.cdp : null;
  // The CDPs are outlined here, over the cones; drawMap only colours the cells.
  drawMap(canvas, { grid: room.grid, heat: cdp ? { ...cdp, critical: [] } : undefined, agents: [] });
  const ctx = canvas.getContext("2d");
  if (ctx) {
    const px = cellPixels(canvas, room.grid);
    for (const a of scene.agents) drawCone(ctx, a, px);
    if (cdp) strokeOutline(ctx, cdpOutline(cdp.critical), px);
    for (const p of scene.paths) drawPath(ctx, p, px);
    for (const a of scene.agents) drawAgent(ctx, a, px); // the scene has the predicted poses first
    for (const a of scene.agents) if (!a.ghost) drawLabel(ctx, a, px);
  }
  $("heat-key-row").hidden = !cdp;
  if (cdp) {
    drawHeatKey(cdp);
    $("heat-key-text").textContent = heatKeyText(cdp);
  }
  $("map-legend").textContent = mapLegend(room, layers);
}
