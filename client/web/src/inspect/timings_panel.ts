// The planner: how the seeker decided this step, the decision time against the game's mean and
// maximum, the nodes expanded, the overruns of the step period, the action, the plan and its
// queue; below, every decision's time as a bar (red: an overrun).

import type { Inspect } from "../protocol";
import { font } from "../style";
import { $, fitCanvas } from "./panel";
import type { Room, Timing } from "./state";

// A row of the list: its name, its value and the value's CSS class, if any.
export type TimingRow = [string, string, string?];

export function timingRows(m: Inspect, timings: readonly Timing[]): TimingRow[] {
  const overruns = timings.filter((t) => t.overrun).length;
  const ms = timings.map((t) => t.ms);
  const mean = ms.length ? ms.reduce((a, b) => a + b, 0) / ms.length : 0;
  return [
    ["mode", m.mode],
    ["decision", `${m.planning_ms.toFixed(2)} ms`],
    ["mean / max", ms.length ? `${mean.toFixed(2)} / ${Math.max(...ms).toFixed(2)} ms` : "-"],
    ["nodes expanded", m.plan ? String(m.plan.expanded) : "-"],
    ["overruns", String(overruns), overruns ? "overrun" : undefined],
    ["action", m.seeker_action ?? "-"],
    ["plan", m.plan ? `${m.plan.action} for "${m.plan.strategy}", cost ${m.plan.cost.toFixed(2)}` : "-"],
    ["queue", m.plan?.queue.length ? m.plan.queue.join(" ") : "-"],
  ];
}

function fillList(rows: TimingRow[]): void {
  $("timing").replaceChildren(
    ...rows.flatMap(([k, v, cls]) => {
      const dt = document.createElement("dt");
      dt.textContent = k;
      const dd = document.createElement("dd");
      dd.textContent = v;
      if (cls) dd.className = cls;
      return [dt, dd];
    }),
  );
}

// Bars 6 px wide, narrower as the game goes on, down to 1 px; then the latest that fit. The scale
// is the game's slowest decision, so that the bars keep their heights as older ones scroll out.
function drawBars(timings: readonly Timing[]): void {
  const canvas = $<HTMLCanvasElement>("timing-history");
  canvas.dataset.bars = String(timings.length); // for the browser tests: a late inspector's are all there
  const fitted = fitCanvas(canvas);
  if (!fitted) return;
  const { ctx, width: W, height: H } = fitted;
  ctx.fillStyle = "#0d0f13";
  ctx.fillRect(0, 0, W, H);
  const max = Math.max(1, ...timings.map((t) => t.ms));
  const bw = Math.max(1, Math.min(6, (W - 10) / Math.max(1, timings.length)));
  timings.slice(-Math.floor((W - 10) / bw)).forEach((t, i) => {
    const h = ((H - 18) * t.ms) / max;
    ctx.fillStyle = t.overrun ? "#ff6b6b" : "#f0a030";
    ctx.fillRect(5 + i * bw, H - 2 - h, Math.max(1, bw - 1), h);
  });
  ctx.fillStyle = "#9aa1ae";
  ctx.font = font(11);
  ctx.textBaseline = "top";
  ctx.fillText(`decision time per step · full height ${max.toFixed(2)} ms · red: overrun`, 6, 3);
}

export function drawTimingsPanel(room: Room): void {
  const m = room.latest;
  if (!m) return;
  fillList(timingRows(m, room.timings));
  drawBars(room.timings);
}
