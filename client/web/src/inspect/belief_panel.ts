// The seeker's belief over the hider's strategies (Eq. 3): a bar per strategy, the one the hider
// was asked to follow marked, and the belief's history over the game, a line per strategy.

import type { BeliefEntry, Welcome } from "../protocol";
import { $, colourOf } from "./panel";
import type { BeliefSample, Room } from "./state";

export function drawBeliefPanel(room: Room): void {
  drawBars(room);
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

interface Axes {
  x: (step: number) => number;
  y: (p: number) => number;
}

function drawGrid(ctx: CanvasRenderingContext2D, W: number, H: number, span: number, { y }: Axes): void {
  ctx.strokeStyle = "#2c313c";
  ctx.fillStyle = "#9aa1ae";
  ctx.font = "10px system-ui, sans-serif";
  for (const p of [0, 0.5, 1]) {
    ctx.beginPath();
    ctx.moveTo(30, y(p));
    ctx.lineTo(W - 10, y(p));
    ctx.stroke();
    ctx.fillText(p.toFixed(1), 4, y(p) + 3);
  }
  ctx.fillText(`step ${span}`, W - 50, H - 4);
}

// The strategy the hider was asked to follow is the thick line.
function drawLines(ctx: CanvasRenderingContext2D, room: Room, { x, y }: Axes): void {
  const { history, welcome } = room;
  const n = history[0]?.p.length ?? 0;
  for (let k = 0; k < n; k++) {
    ctx.strokeStyle = colourOf(k);
    ctx.lineWidth = welcome.strategies?.[k] === welcome.hider_strategy ? 2.5 : 1.3;
    ctx.beginPath();
    history.forEach((h, i) => (i === 0 ? ctx.moveTo(x(h.step), y(h.p[k])) : ctx.lineTo(x(h.step), y(h.p[k]))));
    ctx.stroke();
  }
}

function drawHistory(room: Room): void {
  const canvas = $<HTMLCanvasElement>("belief-history");
  const ctx = canvas.getContext("2d")!;
  const W = canvas.width;
  const H = canvas.height;
  ctx.clearRect(0, 0, W, H);
  ctx.fillStyle = "#0d0f13";
  ctx.fillRect(0, 0, W, H);
  const span = historySpan(room.history, room.latest?.step_limit ?? 100);
  const axes: Axes = { x: (step) => 30 + ((W - 40) * step) / span, y: (p) => H - 18 - (H - 28) * p };
  drawGrid(ctx, W, H, span, axes);
  drawLines(ctx, room, axes);
}
