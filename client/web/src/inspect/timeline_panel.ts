// The decision timeline: one mark per step of the game (the welcome's history, then every
// inspect), a tall one where the seeker planned (a decision the debugger can ask about), short
// ones where it played its queue, explored or moved at random. Clicking, dragging or the arrow
// keys select a step; "Live" follows the latest step again.
//
// The marks are an SVG in step units (its viewBox is the span of steps, stretched to the card),
// so a long game costs one small rect per step, added as the steps come, and a step's mark can be
// found by its data-step. Over some 800 steps a mark is narrower than a pixel: the keys then step
// one by one, and Shift with them from decision to decision.

import { stepTicks } from "./belief_panel";
import { $ } from "./panel";
import type { StepMark } from "./state";

// The latest mark at or before `step` (its index), -1 when none is: the marks are in step order.
export function indexAtOrBefore(steps: readonly StepMark[], step: number): number {
  let lo = 0;
  let hi = steps.length - 1;
  let found = -1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (steps[mid].step <= step) {
      found = mid;
      lo = mid + 1;
    } else hi = mid - 1;
  }
  return found;
}

export const isDecision = (m: StepMark) => m.mode === "plan";

// The decision a step plays: its own when the seeker planned, else the latest before it (a queue
// step plays the queue of that plan). Null before the first.
export function decisionStepFor(steps: readonly StepMark[], step: number): number | null {
  for (let i = indexAtOrBefore(steps, step); i >= 0; i--) if (isDecision(steps[i])) return steps[i].step;
  return null;
}

export const decisionSteps = (steps: readonly StepMark[]) => steps.filter(isDecision).map((m) => m.step);

// The recorded step nearest to `step` (a reconnect may leave the odd gap), null with none.
export function nearestStep(steps: readonly StepMark[], step: number): number | null {
  if (steps.length === 0) return null;
  const i = indexAtOrBefore(steps, step);
  if (i < 0) return steps[0].step;
  const after = steps[i + 1];
  return after && after.step - step < step - steps[i].step ? after.step : steps[i].step;
}

// The steps across the timeline's width: the game so far with 5 to spare, from 10 up to the step
// limit, as the belief's history chart has it, so that the two read against each other.
export function timelineSpan(steps: readonly StepMark[], stepLimit: number): number {
  const last = steps.length ? steps[steps.length - 1].step : 0;
  return Math.max(10, last + 1, Math.min(stepLimit + 1, last + 5));
}

// The step under a point `fraction` of the way across the timeline.
export function stepAtFraction(steps: readonly StepMark[], fraction: number, span: number): number | null {
  return nearestStep(steps, Math.floor(Math.max(0, Math.min(1, fraction)) * span));
}

export type Move = "back" | "forward" | "previous_decision" | "next_decision" | "first" | "last";

// The step a key moves the selection to, from the selected step (the latest when live). A
// decision move with no decision that way stays put.
export function moveSelection(steps: readonly StepMark[], selected: number | null, move: Move): number | null {
  if (steps.length === 0) return selected;
  const last = steps.length - 1;
  const at = selected === null ? last : Math.max(0, indexAtOrBefore(steps, selected));
  const index = (() => {
    switch (move) {
      case "back":
        return Math.max(0, at - 1);
      case "forward":
        return Math.min(last, at + 1);
      case "first":
        return 0;
      case "last":
        return last;
      case "previous_decision":
        for (let i = at - 1; i >= 0; i--) if (isDecision(steps[i])) return i;
        return at;
      case "next_decision":
        for (let i = at + 1; i <= last; i++) if (isDecision(steps[i])) return i;
        return at;
    }
  })();
  return steps[index].step;
}

export function moveForKey(key: string, shift: boolean): Move | "live" | null {
  if (key === "ArrowLeft") return shift ? "previous_decision" : "back";
  if (key === "ArrowRight") return shift ? "next_decision" : "forward";
  if (key === "Home") return "first";
  if (key === "End") return "last";
  if (key === "Escape") return "live";
  return null;
}

// How a mark is drawn, by how the seeker decided its step.
export type MarkKind = "plan" | "queue" | "explore" | "random" | "start";

export function markKind(mode: string): MarkKind {
  return mode === "plan" || mode === "queue" || mode === "explore" || mode === "random" ? mode : "start";
}

// The words under the timeline: the step shown and the decision behind it.
export function readoutText(steps: readonly StepMark[], selected: number | null): string {
  if (steps.length === 0) return "no steps yet";
  const i = selected === null ? steps.length - 1 : indexAtOrBefore(steps, selected);
  const m = steps[Math.max(0, i)];
  const head = `${selected === null ? "live · " : ""}step ${m.step} · ${m.mode}`;
  if (isDecision(m)) return `${head} · decided in ${m.ms.toFixed(2)} ms${m.overrun ? " (overrun)" : ""}`;
  const d = decisionStepFor(steps, m.step);
  return d === null ? `${head} · no decision yet` : `${head} · playing the decision of step ${d}`;
}

// ---------------------------------------------------------------------------------------------
// Drawing.

const SVG = "http://www.w3.org/2000/svg";
const HEIGHT = 100; // the viewBox's, in which the marks' heights are given

// Where each kind of mark stands: a decision the full height, the others short.
const MARK_TOP: Record<MarkKind, number> = { plan: 12, queue: 56, explore: 56, random: 70, start: 84 };

interface Drawn {
  steps: readonly StepMark[];
  span: number;
  selected: number | null;
}

// What the last draw showed, for the pointer and the keys to act on.
let drawn: Drawn = { steps: [], span: 10, selected: null };

function markElements(m: StepMark, gap: number): SVGRectElement[] {
  const kind = markKind(m.mode);
  const mark = document.createElementNS(SVG, "rect");
  const attrs: [string, string][] = [
    ["x", String(m.step + gap / 2)], ["y", String(MARK_TOP[kind])], ["width", String(1 - gap)],
    ["height", String(HEIGHT - MARK_TOP[kind])],
  ];
  for (const [k, v] of attrs) mark.setAttribute(k, v);
  mark.setAttribute("class", `mark ${kind}`);
  mark.dataset.step = String(m.step);
  if (!m.overrun) return [mark];
  const cap = document.createElementNS(SVG, "rect");
  for (const [k, v] of [["x", String(m.step)], ["y", "0"], ["width", "1"], ["height", "9"]]) cap.setAttribute(k, v);
  cap.setAttribute("class", "overrun");
  return [mark, cap];
}

// The marks are only added to while the game goes on; a welcome that replaced the history (a
// reconnect) draws them all again.
function drawMarks(svg: SVGSVGElement, steps: readonly StepMark[], span: number): void {
  const group = svg.querySelector("g.marks") ?? svg.appendChild(document.createElementNS(SVG, "g"));
  group.setAttribute("class", "marks");
  const gap = span <= 200 ? 0.18 : 0;
  const count = Number(svg.dataset.steps ?? 0);
  const fresh = count > steps.length || svg.dataset.first !== String(steps[0]?.step ?? "") || svg.dataset.gap !== String(gap);
  const from = fresh ? 0 : count;
  if (fresh) group.replaceChildren();
  for (const m of steps.slice(from)) group.append(...markElements(m, gap));
  svg.dataset.steps = String(steps.length);
  svg.dataset.first = String(steps[0]?.step ?? "");
  svg.dataset.gap = String(gap);
  svg.dataset.plans = steps.filter(isDecision).map((m) => m.step).join(" ");
}

function drawSelection(svg: SVGSVGElement, steps: readonly StepMark[], span: number, selected: number | null): void {
  const shown = selected ?? steps.at(-1)?.step ?? null;
  svg.dataset.selected = selected === null ? "live" : String(selected);
  svg.setAttribute("aria-valuenow", String(shown ?? 0));
  svg.setAttribute("aria-valuemax", String(steps.at(-1)?.step ?? 0));
  const cursor = $("tl-cursor");
  cursor.hidden = shown === null;
  cursor.classList.toggle("live", selected === null);
  if (shown !== null) cursor.style.left = `${((shown + 0.5) / span) * 100}%`;
  let band = svg.querySelector<SVGRectElement>("rect.selected");
  if (!band) {
    band = document.createElementNS(SVG, "rect");
    band.setAttribute("class", "selected");
    svg.prepend(band);
  }
  band.setAttribute("x", String(shown ?? -1));
  for (const [k, v] of [["y", "0"], ["width", "1"], ["height", String(HEIGHT)]]) band.setAttribute(k, v);
}

// The ticks under the marks' middles; the span's own end has no mark to stand under.
function drawAxis(span: number): void {
  $("tl-axis").replaceChildren(
    ...stepTicks(span).filter((s) => s < span).map((s) => {
      const tick = document.createElement("span");
      tick.textContent = String(s);
      tick.style.left = `${((s + 0.5) / span) * 100}%`;
      return tick;
    }),
  );
}

export function drawTimelinePanel(steps: readonly StepMark[], stepLimit: number, selected: number | null): void {
  const svg = $("timeline") as unknown as SVGSVGElement;
  const span = timelineSpan(steps, stepLimit);
  svg.setAttribute("viewBox", `0 0 ${span} ${HEIGHT}`);
  svg.setAttribute("preserveAspectRatio", "none");
  drawMarks(svg, steps, span);
  drawSelection(svg, steps, span, selected);
  if (drawn.span !== span) drawAxis(span);
  drawn = { steps, span, selected };
  $("tl-readout").textContent = readoutText(steps, selected);
  $<HTMLButtonElement>("tl-live").disabled = selected === null;
}

// ---------------------------------------------------------------------------------------------
// The pointer and the keys. `onSelect(null)` is "follow the live step again".

function stepUnder(svg: SVGSVGElement, clientX: number): number | null {
  const box = svg.getBoundingClientRect();
  return box.width > 0 ? stepAtFraction(drawn.steps, (clientX - box.left) / box.width, drawn.span) : null;
}

function bindPointer(svg: SVGSVGElement, onSelect: (step: number | null) => void): void {
  let scrubbing = false;
  const pick = (ev: PointerEvent) => {
    const step = stepUnder(svg, ev.clientX);
    if (step !== null && step !== drawn.selected) onSelect(step);
  };
  svg.addEventListener("pointerdown", (ev) => {
    scrubbing = true;
    svg.setPointerCapture?.(ev.pointerId);
    svg.focus();
    pick(ev);
  });
  svg.addEventListener("pointermove", (ev) => scrubbing && pick(ev));
  const stop = () => (scrubbing = false);
  svg.addEventListener("pointerup", stop);
  svg.addEventListener("pointercancel", stop);
}

function bindKeys(svg: SVGSVGElement, onSelect: (step: number | null) => void): void {
  svg.addEventListener("keydown", (ev) => {
    const move = moveForKey(ev.key, ev.shiftKey);
    if (!move) return;
    ev.preventDefault();
    onSelect(move === "live" ? null : moveSelection(drawn.steps, drawn.selected, move));
  });
}

export function bindTimeline(onSelect: (step: number | null) => void): void {
  const svg = $("timeline") as unknown as SVGSVGElement;
  bindPointer(svg, onSelect);
  bindKeys(svg, onSelect);
  $("tl-prev").addEventListener("click", () => onSelect(moveSelection(drawn.steps, drawn.selected, "previous_decision")));
  $("tl-next").addEventListener("click", () => onSelect(moveSelection(drawn.steps, drawn.selected, "next_decision")));
  $("tl-live").addEventListener("click", () => onSelect(null));
}
