// The top-down map: the static layout, the CDP heatmap as an overlay, cones and agents. Used by
// the inspector, and by the play page when the room lets the participant see the plan.

import { GridModel, FLOOR, symbolColour } from "./grid";
import { headingDegrees } from "./protocol";
import type { CellRC, FieldOfView, Pose } from "./protocol";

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
  cone?: FieldOfView; // drawn as the sector of the field of view
  coneCells?: CellRC[]; // drawn as exactly these cells (the hider's own view)
  ghost?: boolean; // a predicted pose: outline only
}

export interface MapDrawing {
  grid: GridModel;
  heat?: { divergence: [number, number, number][]; critical: CellRC[]; theta: number };
  path?: { cells: CellRC[]; colour: string }[];
  target?: CellRC;
  agents: Agent[];
  labels?: boolean;
}

export function cellPixels(canvas: HTMLCanvasElement, grid: GridModel): number {
  return Math.max(4, Math.floor(Math.min(canvas.width / grid.cols, canvas.height / grid.rows)));
}

export function drawMap(canvas: HTMLCanvasElement, d: MapDrawing): void {
  const ctx = canvas.getContext("2d");
  if (!ctx) return;
  const g = d.grid;
  const px = cellPixels(canvas, g);
  ctx.fillStyle = "#15171c";
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  for (let r = 0; r < g.rows; r++) {
    for (let c = 0; c < g.cols; c++) {
      const s = g.symbol(r, c);
      ctx.fillStyle = s === undefined ? "#2a2d35" : symbolColour(s, s === FLOOR ? 52 : 46);
      ctx.fillRect(c * px, r * px, px, px);
    }
  }
  if (d.heat) {
    const max = Math.max(1, ...d.heat.divergence.map((v) => v[2]));
    for (const [r, c, v] of d.heat.divergence) {
      if (v <= 1) continue; // the strategies agree: no overlay
      // Faint where few strategies part ways, strong at the CDPs, so that the layout stays legible.
      const t = (v - 1) / Math.max(1, max - 1);
      const [R, G, B] = heatColour(t);
      ctx.fillStyle = `rgba(${R | 0}, ${G | 0}, ${B | 0}, ${(0.25 + 0.65 * t).toFixed(2)})`;
      ctx.fillRect(c * px, r * px, px, px);
    }
    ctx.strokeStyle = "#ffffff";
    ctx.lineWidth = Math.max(1, px / 10);
    for (const [r, c] of d.heat.critical) ctx.strokeRect(c * px + 1, r * px + 1, px - 2, px - 2);
  }
  // Thin grid lines, so that steps can be counted.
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

  if (d.target) {
    const [r, c] = d.target;
    ctx.strokeStyle = "#38d070";
    ctx.lineWidth = Math.max(2, px / 6);
    ctx.strokeRect(c * px + 2, r * px + 2, px - 4, px - 4);
  }

  for (const p of d.path ?? []) {
    if (p.cells.length < 2) continue;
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

  for (const a of d.agents) {
    if (a.coneCells) {
      ctx.fillStyle = withAlpha(a.colour, 0.28);
      for (const [r, c] of a.coneCells) ctx.fillRect(c * px, r * px, px, px);
    }
    if (a.cone) drawSector(ctx, a.pose, a.cone, px, withAlpha(a.colour, 0.18));
  }
  for (const a of d.agents) drawAgent(ctx, a, px);

  if (d.labels) {
    ctx.font = `600 ${Math.max(9, px * 0.5)}px system-ui, sans-serif`;
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    for (const a of d.agents) {
      if (a.ghost) continue;
      ctx.fillStyle = "#fff";
      ctx.strokeStyle = "rgba(0,0,0,0.7)";
      ctx.lineWidth = 3;
      const x = (a.pose.col + 0.5) * px;
      const y = (a.pose.row - 0.35) * px;
      ctx.strokeText(a.label, x, y);
      ctx.fillText(a.label, x, y);
    }
  }
}

function withAlpha(colour: string, alpha: number): string {
  // colours here are #rrggbb
  const n = parseInt(colour.slice(1), 16);
  return `rgba(${(n >> 16) & 255}, ${(n >> 8) & 255}, ${n & 255}, ${alpha})`;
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

function drawAgent(ctx: CanvasRenderingContext2D, a: Agent, px: number): void {
  const x = (a.pose.col + 0.5) * px;
  const y = (a.pose.row + 0.5) * px;
  const h = (headingDegrees(a.pose.heading) * Math.PI) / 180;
  const r = px * 0.42;
  ctx.save();
  ctx.translate(x, y);
  ctx.rotate(-h);
  ctx.beginPath();
  ctx.moveTo(r, 0);
  ctx.lineTo(-r * 0.7, r * 0.75);
  ctx.lineTo(-r * 0.35, 0);
  ctx.lineTo(-r * 0.7, -r * 0.75);
  ctx.closePath();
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
