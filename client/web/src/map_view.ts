// The top-down map: the static layout, the CDP heatmap as an overlay, cones and agents. Used by
// the inspector, and by the play page when the room lets the participant see the plan, with a
// key of what is on it (legendEntries). Its colours, names and icons are the style's
// (assets/style.json, style.ts), as the desktop client's are.

import { GridModel, FLOOR, WALL, displayName, objectSymbols, symbolColour } from "./grid";
import { headingDegrees } from "./protocol";
import type { CellRC, FieldOfView, Pose } from "./protocol";
import { drawShapes, font, objectStyle, style, withAlpha } from "./style";
import type { Shape, Style } from "./style";

// A sequential colour scale (dark purple -> orange -> pale yellow, like the engine's heatmap
// picture) for strategy_div; t in [0, 1].
const HEAT_STOPS: [number, number, number][] = [
  [40, 11, 84],
  [101, 21, 110],
  [159, 42, 99],
  [212, 72, 66],
  [245, 125, 21],
  [250, 193, 39],
  [252, 255, 164],
];

export function heatColour(t: number): [number, number, number] {
  const x = Math.max(0, Math.min(1, t)) * (HEAT_STOPS.length - 1);
  const i = Math.min(HEAT_STOPS.length - 2, Math.floor(x));
  const f = x - i;
  const a = HEAT_STOPS[i];
  const b = HEAT_STOPS[i + 1];
  return [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f];
}

export interface Agent {
  pose: Pose;
  colour: string;
  label: string;
  role?: "hider" | "seeker"; // at a catch the seeker is a disc under the hider's arrow
  cone?: FieldOfView; // drawn as the sector of the field of view
  coneCells?: CellRC[]; // drawn as exactly these cells (the hider's own view)
  ghost?: boolean; // a predicted pose: outline only
}

export interface MapDrawing {
  grid: GridModel;
  heat?: { divergence: [number, number, number][]; critical: CellRC[]; theta: number };
  path?: { cells: CellRC[]; colour: string }[];
  target?: CellRC;
  targetName?: string; // written by the target's cell
  agents: Agent[];
  labels?: boolean;
}

export function cellPixels(canvas: HTMLCanvasElement, grid: GridModel): number {
  return Math.max(4, Math.floor(Math.min(canvas.width / grid.cols, canvas.height / grid.rows)));
}

// Below this many pixels a cell is too small for an icon to be read.
export const MIN_ICON_PIXELS = 10;

export function drawMap(canvas: HTMLCanvasElement, d: MapDrawing, s: Style = style()): void {
  const ctx = canvas.getContext("2d");
  if (!ctx) return;
  const g = d.grid;
  const px = cellPixels(canvas, g);
  // Beyond the map's edge (a canvas not of the map's shape) is as unknown as an unseen cell.
  ctx.fillStyle = s.terrain.unknown.colour;
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  for (let r = 0; r < g.rows; r++) {
    for (let c = 0; c < g.cols; c++) {
      ctx.fillStyle = symbolColour(g, g.symbol(r, c), s);
      ctx.fillRect(c * px, r * px, px, px);
    }
  }
  if (px >= MIN_ICON_PIXELS) {
    for (const { symbol, cell } of iconCells(g)) {
      const icon = objectStyle(g.nameOf(symbol), s).icon;
      drawShapes(ctx, icon, { x: cell[1] * px, y: cell[0] * px, w: px, h: px }, s.marks.icon_ink);
    }
  }
  if (d.heat) drawHeat(ctx, d.heat, px);
  drawGridLines(ctx, g, px);
  if (d.target) {
    const [r, c] = d.target;
    ctx.strokeStyle = s.marks.target_spot;
    ctx.lineWidth = Math.max(2, px / 6);
    ctx.strokeRect(c * px + 2, r * px + 2, px - 4, px - 4);
  }
  for (const p of d.path ?? []) drawPath(ctx, p, px);
  for (const a of d.agents) {
    if (a.coneCells) {
      ctx.fillStyle = withAlpha(a.colour, 0.28);
      for (const [r, c] of a.coneCells) ctx.fillRect(c * px, r * px, px, px);
    }
    if (a.cone) drawSector(ctx, a.pose, a.cone, px, withAlpha(a.colour, 0.18));
  }
  drawAgents(ctx, d.agents, px);
  if (d.labels) {
    ctx.font = font(Math.max(9, px * 0.5), true);
    drawLabels(ctx, placeLabels(d, px, (t) => ctx.measureText(t).width, s), canvas);
  }
}

function drawHeat(ctx: CanvasRenderingContext2D, heat: NonNullable<MapDrawing["heat"]>, px: number): void {
  const max = Math.max(1, ...heat.divergence.map((v) => v[2]));
  for (const [r, c, v] of heat.divergence) {
    if (v <= 1) continue; // the strategies agree: no overlay
    // Faint where few strategies part ways, strong at the CDPs, so that the layout stays legible.
    const t = (v - 1) / Math.max(1, max - 1);
    const [R, G, B] = heatColour(t);
    ctx.fillStyle = `rgba(${R | 0}, ${G | 0}, ${B | 0}, ${(0.25 + 0.65 * t).toFixed(2)})`;
    ctx.fillRect(c * px, r * px, px, px);
  }
  ctx.strokeStyle = "#ffffff";
  ctx.lineWidth = Math.max(1, px / 10);
  for (const [r, c] of heat.critical) ctx.strokeRect(c * px + 1, r * px + 1, px - 2, px - 2);
}

// Thin grid lines, so that steps can be counted.
function drawGridLines(ctx: CanvasRenderingContext2D, g: GridModel, px: number): void {
  ctx.strokeStyle = "rgba(0,0,0,0.12)";
  ctx.lineWidth = 1;
  ctx.beginPath();
  for (let r = 0; r <= g.rows; r++) {
    ctx.moveTo(0, r * px + 0.5);
    ctx.lineTo(g.cols * px, r * px + 0.5);
  }
  for (let c = 0; c <= g.cols; c++) {
    ctx.moveTo(c * px + 0.5, 0);
    ctx.lineTo(c * px + 0.5, g.rows * px);
  }
  ctx.stroke();
}

function drawPath(ctx: CanvasRenderingContext2D, p: { cells: CellRC[]; colour: string }, px: number): void {
  if (p.cells.length < 2) return;
  ctx.strokeStyle = p.colour;
  ctx.lineWidth = Math.max(2, px / 5);
  ctx.lineJoin = "round";
  ctx.beginPath();
  p.cells.forEach(([r, c], i) => {
    const x = (c + 0.5) * px;
    const y = (r + 0.5) * px;
    if (i === 0) ctx.moveTo(x, y);
    else ctx.lineTo(x, y);
  });
  ctx.stroke();
}

// Where each object's icon goes: once per connected region of its symbol (4-connected), at the
// region's cell nearest the region's centroid (the first such cell, row by row, on a tie), so
// that a long desk carries one icon and two desks apart carry one each.
export function iconCells(g: GridModel): { symbol: string; cell: CellRC }[] {
  const seen = new Uint8Array(g.rows * g.cols);
  const out: { symbol: string; cell: CellRC }[] = [];
  for (let r = 0; r < g.rows; r++) {
    for (let c = 0; c < g.cols; c++) {
      const sym = g.symbol(r, c);
      if (sym === undefined || sym === WALL || sym === FLOOR || seen[r * g.cols + c]) continue;
      const region = floodRegion(g, r, c, sym, seen);
      out.push({ symbol: sym, cell: nearestToCentroid(region) });
    }
  }
  return out;
}

function floodRegion(g: GridModel, r0: number, c0: number, sym: string, seen: Uint8Array): CellRC[] {
  const region: CellRC[] = [];
  const stack: CellRC[] = [[r0, c0]];
  seen[r0 * g.cols + c0] = 1;
  while (stack.length > 0) {
    const [r, c] = stack.pop()!;
    region.push([r, c]);
    for (const [dr, dc] of [[-1, 0], [1, 0], [0, -1], [0, 1]]) {
      const nr = r + dr;
      const nc = c + dc;
      if (!g.inside(nr, nc) || seen[nr * g.cols + nc] || g.symbol(nr, nc) !== sym) continue;
      seen[nr * g.cols + nc] = 1;
      stack.push([nr, nc]);
    }
  }
  return region.sort((a, b) => a[0] - b[0] || a[1] - b[1]);
}

function nearestToCentroid(region: CellRC[]): CellRC {
  const cr = region.reduce((t, [r]) => t + r, 0) / region.length;
  const cc = region.reduce((t, [, c]) => t + c, 0) / region.length;
  let best = region[0];
  let bestD = Infinity;
  for (const cell of region) {
    const d = (cell[0] - cr) ** 2 + (cell[1] - cc) ** 2;
    if (d < bestD - 1e-9) [best, bestD] = [cell, d];
  }
  return best;
}

function drawSector(ctx: CanvasRenderingContext2D, pose: Pose, fov: FieldOfView, px: number, fill: string): void {
  const x = (pose.col + 0.5) * px;
  const y = (pose.row + 0.5) * px;
  const h = (headingDegrees(pose.heading) * Math.PI) / 180;
  const half = (fov.angle * Math.PI) / 360;
  // Canvas angles grow clockwise (y down); ours counter-clockwise: negate.
  ctx.fillStyle = fill;
  ctx.beginPath();
  ctx.moveTo(x, y);
  ctx.arc(x, y, fov.range * px, -h - half, -h + half);
  ctx.closePath();
  ctx.fill();
}

const sameCell = (a: Pose, b: Pose) => a.row === b.row && a.col === b.col;

// A catch shows: where the hider and the seeker share a cell, the seeker is a disc filling the
// cell and the hider's arrow, smaller, is on top of it, so that both stay in sight.
function drawAgents(ctx: CanvasRenderingContext2D, agents: readonly Agent[], px: number): void {
  const hider = agents.find((a) => a.role === "hider" && !a.ghost);
  const seeker = agents.find((a) => a.role === "seeker" && !a.ghost);
  const caught = hider && seeker && sameCell(hider.pose, seeker.pose);
  for (const a of agents) {
    if (caught && a === seeker) drawDisc(ctx, a, px);
    else if (caught && a === hider) continue; // drawn last, on the disc
    else drawArrow(ctx, a, px, 1);
  }
  if (caught) drawArrow(ctx, hider, px, 0.62);
}

function drawDisc(ctx: CanvasRenderingContext2D, a: Agent, px: number): void {
  ctx.beginPath();
  ctx.arc((a.pose.col + 0.5) * px, (a.pose.row + 0.5) * px, px * 0.5, 0, 2 * Math.PI);
  ctx.fillStyle = a.colour;
  ctx.fill();
  ctx.strokeStyle = "#000";
  ctx.lineWidth = 1;
  ctx.stroke();
}

function drawArrow(ctx: CanvasRenderingContext2D, a: Agent, px: number, scale: number): void {
  ctx.save();
  ctx.translate((a.pose.col + 0.5) * px, (a.pose.row + 0.5) * px);
  arrowPath(ctx, (headingDegrees(a.pose.heading) * Math.PI) / 180, px * 0.42 * scale);
  if (a.ghost) {
    ctx.strokeStyle = a.colour;
    ctx.lineWidth = Math.max(1, px / 10);
    ctx.stroke();
  } else {
    ctx.fillStyle = a.colour;
    ctx.fill();
    ctx.strokeStyle = "#000";
    ctx.lineWidth = 1;
    ctx.stroke();
  }
  ctx.restore();
}

// An arrow of radius r at the origin, pointing along `heading` (radians, counter-clockwise): an
// agent on the plan here and on the inspector's map.
export function arrowPath(ctx: CanvasRenderingContext2D, heading: number, r: number): void {
  ctx.rotate(-heading);
  ctx.beginPath();
  ctx.moveTo(r, 0);
  ctx.lineTo(-r * 0.7, r * 0.75);
  ctx.lineTo(-r * 0.35, 0);
  ctx.lineTo(-r * 0.7, -r * 0.75);
  ctx.closePath();
}

export interface PlacedLabel {
  text: string;
  colour: string;
  x: number; // the text's centre, canvas pixels
  y: number;
  w: number;
  h: number;
}

const overlaps = (a: PlacedLabel, b: PlacedLabel) =>
  Math.abs(a.x - b.x) * 2 < a.w + b.w && Math.abs(a.y - b.y) * 2 < a.h + b.h;

// The agents' names and the target's, placed so that none covers another. An agent's name goes
// above its cell (below it on the top row). Two agents on one cell or on neighbouring cells (a
// catch, or nearly one) would put their names on top of each other: the upper one's goes above,
// the other's below. The target's name goes below its cell, else above, else farther out.
export function placeLabels(
  d: MapDrawing,
  px: number,
  measure: (text: string) => number,
  s: Style = style(),
): PlacedLabel[] {
  const h = Math.max(9, px * 0.5) * 1.15;
  const placed: PlacedLabel[] = [];
  const at = (text: string, colour: string, row: number, col: number, rowsOff: number): PlacedLabel => ({
    text, colour, x: (col + 0.5) * px, y: (row + 0.5 + rowsOff) * px, w: measure(text) + 4, h,
  });
  const put = (candidates: PlacedLabel[]) =>
    placed.push(candidates.find((c) => !placed.some((p) => overlaps(p, c))) ?? candidates[0]);
  const agents = d.agents.filter((a) => !a.ghost);
  agents.forEach((a, i) => {
    const apart = (b: Agent) => Math.max(Math.abs(b.pose.row - a.pose.row), Math.abs(b.pose.col - a.pose.col));
    const near = agents.find((b, j) => j !== i && apart(b) <= 1);
    // Of two close together, the upper one's name goes above (the first one's, on one row).
    const upper = near && (near.pose.row > a.pose.row || (near.pose.row === a.pose.row && agents.indexOf(near) > i));
    const above = at(a.label, "#fff", a.pose.row, a.pose.col, -0.85);
    const below = at(a.label, "#fff", a.pose.row, a.pose.col, 0.85);
    const preferAbove = near ? upper : a.pose.row >= 1;
    put(preferAbove ? [above, below] : [below, above]);
  });
  if (d.target && d.targetName) {
    const [r, c] = d.target;
    const colour = s.marks.target_spot;
    put([0.85, -0.85, 1.7, -1.7].map((off) => at(d.targetName!, colour, r, c, off)));
  }
  return placed;
}

// Kept inside the canvas: a name by the edge is moved in, not cut.
function drawLabels(ctx: CanvasRenderingContext2D, labels: PlacedLabel[], canvas: HTMLCanvasElement): void {
  ctx.textAlign = "center";
  ctx.textBaseline = "middle";
  ctx.lineJoin = "round";
  for (const l of labels) {
    const x = Math.max(l.w / 2, Math.min(canvas.width - l.w / 2, l.x));
    const y = Math.max(l.h / 2, Math.min(canvas.height - l.h / 2, l.y));
    ctx.strokeStyle = "rgba(0,0,0,0.75)";
    ctx.lineWidth = 3;
    ctx.strokeText(l.text, x, y);
    ctx.fillStyle = l.colour;
    ctx.fillText(l.text, x, y);
  }
}

export interface LegendEntry {
  kind: "object" | "spot" | "hider" | "seeker";
  name: string;
  colour: string;
  icon?: Shape[]; // an object's
}

// The plan's key: each kind of object on this map (its colour, icon and name, once however many
// symbols or pieces it has), the hiding spot to reach, and the two agents.
export function legendEntries(
  g: GridModel,
  opts: { spotName?: string; hiderName: string; seekerName: string },
  s: Style = style(),
): LegendEntry[] {
  const entries: LegendEntry[] = [];
  for (const sym of objectSymbols(g)) {
    const o = objectStyle(g.nameOf(sym), s);
    if (entries.some((e) => e.name === o.name)) continue;
    entries.push({ kind: "object", name: displayName(g, sym, s), colour: o.colour, icon: o.icon });
  }
  if (opts.spotName) entries.push({ kind: "spot", name: opts.spotName, colour: s.marks.target_spot });
  entries.push({ kind: "hider", name: opts.hiderName, colour: s.agents.hider.colour });
  entries.push({ kind: "seeker", name: opts.seekerName, colour: s.agents.seeker.colour });
  return entries;
}

// A key entry's picture, drawn as the plan draws the thing: the object's cell with its icon, the
// target's outlined cell, an agent's arrow.
export function drawLegendSwatch(canvas: HTMLCanvasElement, e: LegendEntry, s: Style = style()): void {
  const ctx = canvas.getContext("2d");
  if (!ctx) return;
  const px = Math.min(canvas.width, canvas.height);
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  if (e.kind === "object") {
    ctx.fillStyle = e.colour;
    ctx.fillRect(0, 0, px, px);
    drawShapes(ctx, e.icon ?? [], { x: 0, y: 0, w: px, h: px }, s.marks.icon_ink);
  } else if (e.kind === "spot") {
    ctx.fillStyle = s.terrain.floor.colour;
    ctx.fillRect(0, 0, px, px);
    ctx.strokeStyle = e.colour;
    ctx.lineWidth = Math.max(2, px / 6);
    ctx.strokeRect(2, 2, px - 4, px - 4);
  } else {
    drawArrow(ctx, { pose: { row: 0, col: 0, heading: "E" }, colour: e.colour, label: "" }, px, 1.1);
  }
}

// The key as HTML: a list item per entry, its swatch a small canvas.
export function renderLegend(list: HTMLElement, entries: LegendEntry[], s: Style = style()): void {
  list.replaceChildren(
    ...entries.map((e) => {
      const li = document.createElement("li");
      li.dataset.kind = e.kind;
      const swatch = document.createElement("canvas");
      swatch.width = 22;
      swatch.height = 22;
      drawLegendSwatch(swatch, e, s);
      const name = document.createElement("span");
      name.textContent = e.name;
      li.append(swatch, name);
      return li;
    }),
  );
}
