// What if: the selected decision planned again with another method or other settings
// (`what_if`), beside the room's own. The two choices side by side (action, strategy, cost), the
// server's comparison of the two first actions under both settings with the parts that differ
// marked, and a sentence that says why the two seekers part: "Baseline 2 would have gone NW: its
// best branch under N costs 4.1 (task 4), under NW 3.2 (task 3)".

import { WHAT_IF_METHODS } from "../protocol";
import type { Action, CompareRow, CostParts, JsonValue, SeekerSettings, WhatIfMethod, WhatIfReply } from "../protocol";
import type { WhatIfResult } from "./debugger";
import { $ } from "./panel";

// The form's fields as typed; an empty one keeps the room's setting.
export interface WhatIfFields {
  method: string;
  horizon: string;
  lambda_cdp: string;
  lambda_task: string;
  cone_penalty: string;
  lambda_watch: string;
  intercept_belief: string;
}

export interface WhatIfAsk {
  method?: WhatIfMethod;
  seeker: SeekerSettings;
}

// "Baseline 2 here": the paper's Baseline 2 (the distance seeker) with the room's other settings.
export const BASELINE_2: WhatIfAsk = { method: "distance", seeker: {} };

// The settings' ranges as a room request takes them (docs/protocol.md, "Making a room"): what the
// server would refuse is said here, before asking.
type NumberKey = "lambda_cdp" | "lambda_task" | "cone_penalty" | "lambda_watch" | "intercept_belief";
const NUMBER_FIELDS: { key: NumberKey; max: number }[] = [
  { key: "lambda_cdp", max: 1e6 }, { key: "lambda_task", max: 1e6 }, { key: "cone_penalty", max: 1e6 },
  { key: "lambda_watch", max: 1e6 }, { key: "intercept_belief", max: 1 },
];

function readHorizon(text: string): number | string {
  const v = Number(text);
  return Number.isInteger(v) && v >= 1 && v <= 12 ? v : `the horizon must be a whole number of steps from 1 to 12, not "${text}"`;
}

// The what-if to ask for, or what is wrong with the form.
export function readWhatIfFields(f: WhatIfFields): WhatIfAsk | string {
  const ask: WhatIfAsk = { seeker: {} };
  if (f.method !== "") {
    if (!(WHAT_IF_METHODS as readonly string[]).includes(f.method)) return `"${f.method}" is not a planning method`;
    ask.method = f.method as WhatIfMethod;
  }
  if (f.horizon.trim() !== "") {
    const h = readHorizon(f.horizon.trim());
    if (typeof h === "string") return h;
    ask.seeker.horizon = h;
  }
  for (const { key, max } of NUMBER_FIELDS) {
    const text = f[key].trim();
    if (text === "") continue;
    const v = Number(text);
    if (!Number.isFinite(v) || v < 0 || v > max) return `${key} must be a number from 0 to ${max}, not "${text}"`;
    ask.seeker[key] = v;
  }
  return ask;
}

// The seekers by the paper's names where it has them.
export function methodName(method: string): string {
  if (method === "distance") return "Baseline 2";
  if (method === "random") return "Baseline 1";
  return method;
}

// The what-if's seeker in words: its method (the room's when none was chosen) and the settings
// that differ from the room's.
export function seekerLabel(ask: WhatIfAsk, roomMethod: string): string {
  const changes = Object.entries(ask.seeker).map(([k, v]) => `${k} ${v}`);
  const base = ask.method ? methodName(ask.method) : `${methodName(roomMethod)} (the room's)`;
  return changes.length ? `${ask.method ? base : methodName(roomMethod)} with ${changes.join(", ")}` : base;
}

export interface Choice {
  action: Action;
  strategy: string;
  cost: number;
}

// The two choices: the room's first action, scored under the room's settings, and the what-if's
// plan. `compare` holds the room's first action and the what-if's; one entry when they agree.
export function choices(reply: WhatIfReply): { room: Choice; whatIf: Choice; same: boolean } {
  const { plan, compare } = reply;
  const roomRow = compare.find((c) => c.action !== plan.action) ?? compare[0];
  return {
    room: { action: roomRow.action, strategy: roomRow.room.strategy, cost: roomRow.room.cost },
    whatIf: { action: plan.action, strategy: plan.strategy, cost: plan.cost },
    same: roomRow.action === plan.action,
  };
}

export type PartName = keyof CostParts;
export const PART_NAMES: readonly PartName[] = [
  "cdp_distance", "task", "cone_steps", "end_depth", "caught", "value", "watch_steps", "entropy", "intercept",
];

// A part as the wire has it, missing watch parts as their defaults (docs/protocol.md).
const partValue = (p: CostParts, name: PartName): number | boolean => p[name] ?? (name === "intercept" ? false : 0);

export function differingParts(a: CostParts, b: CostParts): PartName[] {
  return PART_NAMES.filter((n) => partValue(a, n) !== partValue(b, n));
}

// A number as short as it reads: 4.1, 3.25, 6.
export const short = (x: number) => String(Number(x.toFixed(2)));

export function partText(name: PartName, p: CostParts): string {
  const v = partValue(p, name);
  if (name === "caught") return v ? "caught" : "not caught";
  if (name === "intercept") return v ? "intercept" : "no intercept";
  if (name === "entropy") return `entropy ${short((v as number) / 1000)} nats`; // milli-nats on the wire
  return `${name} ${short(v as number)}`;
}

// The parts worth naming in the sentence: those that differ, without `value`, which is made of
// them (unless nothing else differs).
function namedParts(a: CostParts, b: CostParts): PartName[] {
  const differ = differingParts(a, b);
  const named = differ.filter((n) => n !== "value");
  return named.length ? named : differ;
}

const withParts = (names: PartName[], p: CostParts) => (names.length ? ` (${names.map((n) => partText(n, p)).join(", ")})` : "");

function rows(reply: WhatIfReply): { roomRow: CompareRow; whatIfRow: CompareRow } {
  const whatIfRow = reply.compare.find((c) => c.action === reply.plan.action)!;
  const roomRow = reply.compare.find((c) => c.action !== reply.plan.action) ?? whatIfRow;
  return { roomRow, whatIfRow };
}

// Why the two seekers part, in the what-if seeker's own terms: its best branch under the room's
// first action against its best under its own.
export function compareSentence(reply: WhatIfReply, label: string): string {
  const { roomRow, whatIfRow } = rows(reply);
  const a = reply.plan.action;
  if (roomRow === whatIfRow) {
    const names = namedParts(whatIfRow.room.parts, whatIfRow.what_if.parts);
    return (
      `${label} would also have gone ${a}: its best branch under ${a} costs ${short(whatIfRow.what_if.cost)}` +
      `${withParts(names, whatIfRow.what_if.parts)}, the room's ${short(whatIfRow.room.cost)}${withParts(names, whatIfRow.room.parts)}`
    );
  }
  const names = namedParts(roomRow.what_if.parts, whatIfRow.what_if.parts);
  return (
    `${label} would have gone ${a}: its best branch under ${roomRow.action} costs ${short(roomRow.what_if.cost)}` +
    `${withParts(names, roomRow.what_if.parts)}, under ${a} ${short(whatIfRow.what_if.cost)}${withParts(names, whatIfRow.what_if.parts)}`
  );
}

// One line of the comparison: a first action scored under one of the two settings, and the parts
// that differ from the line it is read against. With two first actions, each settings' two lines
// are read against each other (why that seeker prefers one); with one, the room's scoring against
// the what-if's.
export interface CompareLine {
  action: Action;
  side: "room" | "what_if";
  strategy: string;
  cost: number;
  parts: CostParts;
  differs: PartName[];
}

export function compareLines(reply: WhatIfReply): CompareLine[] {
  const { roomRow, whatIfRow } = rows(reply);
  const line = (row: CompareRow, side: "room" | "what_if", differs: PartName[]): CompareLine => ({
    action: row.action, side, strategy: row[side].strategy, cost: row[side].cost, parts: row[side].parts, differs,
  });
  if (roomRow === whatIfRow) {
    const differs = differingParts(roomRow.room.parts, roomRow.what_if.parts);
    return [line(roomRow, "room", differs), line(roomRow, "what_if", differs)];
  }
  const sides = ["room", "what_if"] as const;
  return sides.flatMap((side) => {
    const differs = differingParts(roomRow[side].parts, whatIfRow[side].parts);
    return [line(roomRow, side, differs), line(whatIfRow, side, differs)];
  });
}

// The columns of the comparison: the parts of every plan, and cdp-watch's where a line has them.
export function compareColumns(lines: readonly CompareLine[]): PartName[] {
  const watch: PartName[] = ["watch_steps", "entropy", "intercept"];
  return PART_NAMES.filter((n) => !watch.includes(n) || lines.some((l) => l.parts[n] !== undefined && partValue(l.parts, n)));
}

// ---------------------------------------------------------------------------------------------
// Drawing.

function choiceBox(id: string, title: string, c: Choice): void {
  const box = $(id);
  box.dataset.action = c.action;
  box.replaceChildren();
  const head = document.createElement("h4");
  head.textContent = title;
  const action = document.createElement("div");
  action.className = "action";
  action.textContent = c.action;
  const rest = document.createElement("div");
  rest.textContent = `for "${c.strategy}" · cost ${short(c.cost)}`;
  box.append(head, action, rest);
}

function cell(tag: "td" | "th", text: string, cls?: string): HTMLElement {
  const el = document.createElement(tag);
  el.textContent = text;
  if (cls) el.className = cls;
  return el;
}

function partCell(l: CompareLine, n: PartName): HTMLElement {
  const v = partValue(l.parts, n);
  const text = typeof v === "boolean" ? (v ? "yes" : "no") : n === "entropy" ? short(v / 1000) : short(v);
  return cell("td", text, l.differs.includes(n) ? "differs" : undefined);
}

function compareTable(lines: CompareLine[], label: string): void {
  const cols = compareColumns(lines);
  const head = document.createElement("tr");
  head.append(cell("th", "scored by"), cell("th", "action"), cell("th", "strategy"), cell("th", "cost"), ...cols.map((n) => cell("th", n)));
  const body = lines.map((l) => {
    const tr = document.createElement("tr");
    tr.className = l.side;
    tr.append(
      cell("td", l.side === "room" ? "the room" : label), cell("td", l.action), cell("td", l.strategy), cell("td", short(l.cost)),
      ...cols.map((n) => partCell(l, n)),
    );
    return tr;
  });
  $("wi-compare").replaceChildren(head, ...body);
}

// The what-if's settings one a line by their dotted names ("rhp.horizon = 8"), however nested
// the server sends them.
export function settingLines(config: { [key: string]: JsonValue }, prefix = ""): string[] {
  return Object.entries(config).flatMap(([k, v]) =>
    v !== null && typeof v === "object" && !Array.isArray(v) ? settingLines(v, `${prefix}${k}.`) : [`${prefix}${k} = ${JSON.stringify(v)}`],
  );
}

// The what-if of the decision shown, if one was asked; `waiting` while its answer is due.
export function drawWhatIfPanel(result: WhatIfResult | null, waiting: boolean, roomMethod: string, decision: number | null): void {
  $<HTMLButtonElement>("wi-ask").disabled = decision === null;
  $<HTMLButtonElement>("wi-baseline2").disabled = decision === null;
  $("wi-status").textContent = waiting ? "planning again…" : decision === null ? "select a decision on the timeline" : "";
  const box = $("wi-result");
  box.hidden = !result;
  if (!result) return;
  const { reply, label } = result;
  const c = choices(reply);
  box.dataset.step = String(reply.step);
  $("wi-sentence").textContent = compareSentence(reply, label);
  choiceBox("wi-choice-room", `the room (${methodName(roomMethod)}) at step ${reply.step}`, c.room);
  choiceBox("wi-choice-what-if", label, c.whatIf);
  compareTable(compareLines(reply), label);
  $("wi-config").textContent = settingLines(reply.config).join("\n");
}

function fields(): WhatIfFields {
  const value = (id: string) => $<HTMLInputElement | HTMLSelectElement>(id).value;
  return {
    method: value("wi-method"), horizon: value("wi-horizon"), lambda_cdp: value("wi-lambda-cdp"),
    lambda_task: value("wi-lambda-task"), cone_penalty: value("wi-cone-penalty"),
    lambda_watch: value("wi-lambda-watch"), intercept_belief: value("wi-intercept-belief"),
  };
}

// `onAsk` gets the what-if to ask for; a form that cannot be asked says why in `onInvalid`.
export function bindWhatIf(onAsk: (ask: WhatIfAsk) => void, onInvalid: (why: string) => void): void {
  $<HTMLFormElement>("wi-form").addEventListener("submit", (ev) => {
    ev.preventDefault();
    const ask = readWhatIfFields(fields());
    if (typeof ask === "string") onInvalid(ask);
    else onAsk(ask);
  });
  $("wi-baseline2").addEventListener("click", () => onAsk(BASELINE_2));
}
