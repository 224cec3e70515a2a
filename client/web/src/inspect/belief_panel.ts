// The seeker's belief over the hider's strategies (Eq. 3): a bar per strategy, the one the hider
// was asked to follow marked, and the belief's history over the game, a line per strategy in its
// bar's colour, with a key naming them and the axes named (step, probability).

import type { BeliefEntry, Welcome } from "../protocol";
import { font } from "../style";
import { $, colourOf, fitCanvas } from "./panel";
import type { BeliefSample, Room } from "./state";

export function drawBeliefPanel(room: Room): void {
  drawBars(room);
  drawLegend(room);
  drawHistory(room);
}

// The rows are made once per set of strategies and then only updated, so that the bars' widths
// animate (the page's CSS transition) instead of being drawn anew each step.
function makeRows(belief: BeliefEntry[], welcome: Welcome): HTMLElement[] {
  return belief.map((b, i) => {
    const row = document.createElement("div");
    row.className = "belief-row";
    if (b.strategy === welcome.hider_strategy) row.classList.add("truth");
    row.innerHTML = `<span class="name"></span><div class="track"><div class="fill"></div></div><span class="p"></span>`;
    (row.querySelector(".name") as HTMLElement).textContent = b.strategy;
    (row.querySelector(".fill") as HTMLElement).style.background = colourOf(i);
    return row;
  });
}

function drawBars(room: Room): void {
  const m = room.latest;
  if (!m) return;
  const box = $("belief");
  if (box.children.length !== m.belief.length) box.replaceChildren(...makeRows(m.belief, room.welcome));
  m.belief.forEach((b, i) => {
    const row = box.children[i] as HTMLElement;
    row.dataset.p = b.p.toFixed(4);
    (row.querySelector(".fill") as HTMLElement).style.width = `${(100 * b.p).toFixed(1)}%`;
    (row.querySelector(".p") as HTMLElement).textContent = b.p.toFixed(3);
  });
}

// The history's x axis, in steps: the game so far fills the width, with 5 steps to spare, from
// 10 steps up to the step limit.
export function historySpan(history: readonly BeliefSample[], stepLimit: number): number {
  const lastStep = history.length ? history[history.length - 1].step : 0;
  return Math.max(10, Math.min(stepLimit, lastStep + 5));
}

// The steps marked on the x axis: from 0 at a round interval, no more than 10 intervals to the
// span, so that the labels never crowd however long the game.
export function stepTicks(span: number): number[] {
  const every = [1, 2, 5, 10, 20, 25, 50, 100, 200, 250, 500, 1000].find((e) => span / e <= 10) ?? Math.ceil(span / 10);
  const ticks: number[] = [];
  for (let s = 0; s <= span; s += every) ticks.push(s);
  return ticks;
}

// The history's key: a line per strategy in its bar's colour, the one the hider was asked to
// follow drawn thick (and marked, as its bar is).
export interface LegendEntry {
  strategy: string;
  colour: string;
  asked: boolean;
}

export function historyLegend(room: Room): LegendEntry[] {
  const names = room.welcome.strategies ?? room.latest?.belief.map((b) => b.strategy) ?? [];
  return names.map((strategy, i) => ({ strategy, colour: colourOf(i), asked: strategy === room.welcome.hider_strategy }));
}

// Made once per set of strategies, as the bars are.
function drawLegend(room: Room): void {
  const entries = historyLegend(room);
  const box = $("belief-legend");
  const key = entries.map((e) => e.strategy).join("\n");
  if (box.dataset.key === key) return;
  box.dataset.key = key;
  box.replaceChildren(
    ...entries.map((e) => {
      const item = document.createElement("span");
      item.className = e.asked ? "key asked" : "key";
      const line = document.createElement("i");
      line.style.borderColor = e.colour;
      item.append(line, e.asked ? `${e.strategy} (asked)` : e.strategy);
      return item;
    }),
  );
}

// Room for the tick labels and the axes' names around the plot.
const MARGIN = { left: 46, right: 12, top: 10, bottom: 34 };

interface Axes {
  x: (step: number) => number;
  y: (p: number) => number;
}

function drawAxes(ctx: CanvasRenderingContext2D, W: number, H: number, span: number, { x, y }: Axes): void {
  ctx.font = font(11);
  ctx.fillStyle = "#9aa1ae";
  ctx.lineWidth = 1;
  // Probability: a line at every quarter, the half and the ends brighter.
  ctx.textAlign = "right";
  ctx.textBaseline = "middle";
  for (const p of [0, 0.25, 0.5, 0.75, 1]) {
    ctx.strokeStyle = p === 0.25 || p === 0.75 ? "#1f232b" : "#2c313c";
    ctx.beginPath();
    ctx.moveTo(MARGIN.left, Math.round(y(p)) + 0.5);
    ctx.lineTo(W - MARGIN.right, Math.round(y(p)) + 0.5);
    ctx.stroke();
    ctx.fillText(String(p), MARGIN.left - 6, y(p));
  }
  // Steps: ticks under the zero line.
  ctx.textAlign = "center";
  ctx.textBaseline = "top";
  ctx.strokeStyle = "#4a5160";
  for (const s of stepTicks(span)) {
    const px = Math.round(x(s)) + 0.5;
    ctx.beginPath();
    ctx.moveTo(px, y(0));
    ctx.lineTo(px, y(0) + 4);
    ctx.stroke();
    ctx.fillText(String(s), px, y(0) + 6);
  }
  // The axes' names.
  ctx.fillStyle = "#c3c8d2";
  ctx.textBaseline = "bottom";
  ctx.fillText("step", (MARGIN.left + W - MARGIN.right) / 2, H - 1);
  ctx.save();
  ctx.translate(12, (MARGIN.top + y(0)) / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textBaseline = "middle";
  ctx.fillText("probability", 0, 0);
  ctx.restore();
}

// The strategy the hider was asked to follow is the thick line, drawn last so that the others,
// which often lie on one another near 0, never hide it.
function drawLines(ctx: CanvasRenderingContext2D, room: Room, { x, y }: Axes): void {
  const { history } = room;
  const legend = historyLegend(room);
  const n = history[0]?.p.length ?? 0;
  const keys = [...Array(n).keys()];
  const order = [...keys.filter((k) => !legend[k]?.asked), ...keys.filter((k) => legend[k]?.asked)];
  ctx.lineJoin = "round";
  for (const k of order) {
    ctx.strokeStyle = colourOf(k);
    ctx.lineWidth = legend[k]?.asked ? 2.5 : 1.3;
    ctx.beginPath();
    history.forEach((h, i) => (i === 0 ? ctx.moveTo(x(h.step), y(h.p[k])) : ctx.lineTo(x(h.step), y(h.p[k]))));
    ctx.stroke();
  }
}

function drawHistory(room: Room): void {
  const canvas = $<HTMLCanvasElement>("belief-history");
  // What the chart holds, for whoever drives the page (the browser tests): a late inspector's
  // starts at step 0.
  const { history } = room;
  canvas.dataset.samples = String(history.length);
  canvas.dataset.steps = history.length ? `${history[0].step}-${history[history.length - 1].step}` : "";
  const fitted = fitCanvas(canvas);
  if (!fitted) return;
  const { ctx, width: W, height: H } = fitted;
  ctx.fillStyle = "#0d0f13";
  ctx.fillRect(0, 0, W, H);
  const span = historySpan(history, room.latest?.step_limit ?? room.welcome.step_limit);
  const plotW = W - MARGIN.left - MARGIN.right;
  const plotH = H - MARGIN.top - MARGIN.bottom;
  const axes: Axes = { x: (step) => MARGIN.left + (plotW * step) / span, y: (p) => MARGIN.top + plotH * (1 - p) };
  drawAxes(ctx, W, H, span, axes);
  drawLines(ctx, room, axes);
}
