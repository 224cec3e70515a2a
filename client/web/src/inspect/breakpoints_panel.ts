// Breakpoints: the conditions on which the room pauses itself after a step (docs/protocol.md,
// "breakpoints"). The form's five checkboxes, with the entropy's threshold (nats) and the
// decision's budget (ms), are sent as one `set`; the server's echo of the room's set (shared by
// its inspectors) is shown beside them, and a `break` as a banner over the panels. The pause
// itself is the room's: the page learns of it from the paused `inspect` like any other.

import type { BreakMessage, Breakpoint, BreakpointKind } from "../protocol";
import { $ } from "./panel";

export interface BreakpointForm {
  cdp_changed_action: boolean;
  entropy_below: boolean;
  nats: string;
  sees_hider_on_cdp: boolean;
  over_budget: boolean;
  ms: string;
  catch_missed: boolean;
}

// The form's defaults: the thresholds of docs/protocol.md's example.
export const DEFAULT_FORM: BreakpointForm = {
  cdp_changed_action: false, entropy_below: false, nats: "0.5", sees_hider_on_cdp: false, over_budget: false, ms: "20",
  catch_missed: false,
};

function positive(text: string, what: string): number | string {
  const v = Number(text.trim());
  return text.trim() !== "" && Number.isFinite(v) && v > 0 ? v : `${what} must be a number above 0, not "${text}"`;
}

// The `set` the form says, in the protocol's order, or what is wrong with it. A threshold is read
// only when its condition is ticked.
export function buildBreakpoints(f: BreakpointForm): Breakpoint[] | string {
  const set: Breakpoint[] = [];
  if (f.cdp_changed_action) set.push({ when: "cdp_changed_action" });
  if (f.entropy_below) {
    const nats = positive(f.nats, "the entropy's threshold (nats)");
    if (typeof nats === "string") return nats;
    set.push({ when: "entropy_below", nats });
  }
  if (f.sees_hider_on_cdp) set.push({ when: "sees_hider_on_cdp" });
  if (f.over_budget) {
    const ms = positive(f.ms, "the decision's budget (ms)");
    if (typeof ms === "string") return ms;
    set.push({ when: "over_budget", ms });
  }
  if (f.catch_missed) set.push({ when: "catch_missed" });
  return set;
}

// The form that shows a set (the server's echo): unticked conditions keep their thresholds.
export function formFromSet(set: readonly Breakpoint[], keep: BreakpointForm = DEFAULT_FORM): BreakpointForm {
  const f: BreakpointForm = { ...keep, cdp_changed_action: false, entropy_below: false, sees_hider_on_cdp: false, over_budget: false, catch_missed: false };
  for (const b of set) {
    f[b.when] = true;
    if (b.when === "entropy_below") f.nats = String(b.nats);
    if (b.when === "over_budget") f.ms = String(b.ms);
  }
  return f;
}

const CONDITION_TEXT: Record<BreakpointKind, string> = {
  cdp_changed_action: "Baseline 2 would have moved otherwise",
  entropy_below: "the belief's entropy falls below",
  sees_hider_on_cdp: "the seeker sees the hider on a CDP",
  over_budget: "a decision takes over",
  catch_missed: "a predicted catch is missed",
};

export function breakpointText(b: Breakpoint): string {
  if (b.when === "entropy_below") return `${CONDITION_TEXT[b.when]} ${b.nats} nats`;
  if (b.when === "over_budget") return `${CONDITION_TEXT[b.when]} ${b.ms} ms`;
  return CONDITION_TEXT[b.when];
}

// The room's set as the server last sent it.
export function breakpointsText(set: readonly Breakpoint[] | null): string {
  if (set === null) return "the room's breakpoints: not known yet (set them to see them)";
  if (set.length === 0) return "the room's breakpoints: none";
  return `the room pauses when ${set.map(breakpointText).join("; or ")}`;
}

export function breakText(b: BreakMessage): string {
  return `Paused by a breakpoint after step ${b.step}: ${b.message}`;
}

// ---------------------------------------------------------------------------------------------
// Drawing and the form.

type CheckKey = Exclude<keyof BreakpointForm, "nats" | "ms">;
const CHECKS: { id: string; key: CheckKey }[] = [
  { id: "bp-cdp-changed", key: "cdp_changed_action" }, { id: "bp-entropy", key: "entropy_below" },
  { id: "bp-sees-cdp", key: "sees_hider_on_cdp" }, { id: "bp-budget", key: "over_budget" }, { id: "bp-catch-missed", key: "catch_missed" },
];
const NUMBERS: { id: string; key: "nats" | "ms" }[] = [{ id: "bp-nats", key: "nats" }, { id: "bp-ms", key: "ms" }];

function readForm(): BreakpointForm {
  const f = { ...DEFAULT_FORM };
  for (const { id, key } of CHECKS) f[key] = $<HTMLInputElement>(id).checked;
  for (const { id, key } of NUMBERS) f[key] = $<HTMLInputElement>(id).value;
  return f;
}

function writeForm(f: BreakpointForm): void {
  for (const { id, key } of CHECKS) $<HTMLInputElement>(id).checked = f[key];
  for (const { id, key } of NUMBERS) $<HTMLInputElement>(id).value = f[key];
}

// Edits not yet sent are the inspector's: an echo (another inspector's set, or this one's) fills
// the form only while it holds none.
let edited = false;
let echoed: readonly Breakpoint[] | null = null;

export function drawBreakpointsPanel(set: readonly Breakpoint[] | null, lastBreak: BreakMessage | null, breakShown: boolean): void {
  if (set !== echoed) {
    echoed = set;
    if (set && !edited) writeForm(formFromSet(set, readForm()));
  }
  $("bp-echo").textContent = breakpointsText(set);
  $("bp-last").textContent = lastBreak && !breakShown ? `last break: ${breakText(lastBreak)}` : "";
  const banner = $("break-banner");
  banner.hidden = !(lastBreak && breakShown);
  if (lastBreak) {
    $("break-text").textContent = breakText(lastBreak);
    banner.dataset.step = String(lastBreak.step);
    banner.dataset.when = lastBreak.when;
  }
}

export function bindBreakpoints(onSet: (set: Breakpoint[]) => void, onInvalid: (why: string) => void, onShowBreak: () => void): void {
  $("bp-form").addEventListener("input", () => (edited = true));
  $<HTMLFormElement>("bp-form").addEventListener("submit", (ev) => {
    ev.preventDefault();
    const set = buildBreakpoints(readForm());
    if (typeof set === "string") return onInvalid(set);
    edited = false;
    onSet(set);
  });
  $("bp-clear").addEventListener("click", () => {
    writeForm(formFromSet([], readForm()));
    edited = false;
    onSet([]);
  });
  $("break-show").addEventListener("click", onShowBreak);
}
