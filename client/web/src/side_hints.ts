// Facing a wall: when the hider's whole view is blocked close by, the first-person picture is one
// flat face and says nothing about which way to go. The view then tells what lies to the left and
// to the right. The rule is the desktop client's too, and tests/clients/first-person-depths.json
// holds both clients to it (first_person_depths.test.ts): change it in both or in neither.

import { headingOffset, rotateHeading } from "./protocol";
import type { Heading } from "./protocol";

// The symbol at a cell: outside the grid '#', a cell not yet known ' '.
export type SymbolAt = (row: number, col: number) => string;

export interface Look {
  open: number; // floor cells in a row before something else
  then: string; // that something: '#', ' ', an object's symbol, or '.' when the floor went on
}

// Blocked: every column's ray hit something within range, and every hit nearer than 1.5 cells
// (depth along the heading).
export const BLOCKED_DEPTH = 1.5;

export function viewBlocked(depths: readonly (number | null)[]): boolean {
  return depths.length > 0 && depths.every((d) => d !== null && d < BLOCKED_DEPTH);
}

// The cells from (row, col) along `heading`, one step at a time, up to maxCells.
export function lookAlong(symbolAt: SymbolAt, row: number, col: number, heading: Heading, maxCells: number): Look {
  const [dr, dc] = headingOffset(heading);
  let open = 0;
  for (let k = 1; k <= maxCells; k++) {
    const s = symbolAt(row + k * dr, col + k * dc);
    if (s !== ".") return { open, then: s };
    open++;
  }
  return { open, then: "." };
}

export const leftOf = (h: Heading): Heading => rotateHeading(h, 2); // a quarter turn counter-clockwise
export const rightOf = (h: Heading): Heading => rotateHeading(h, -2);

// `objectName`: an object's display name by its symbol (the style's name, else the legend's).
export function sideText(look: Look, objectName: (symbol: string) => string): string {
  const what = (s: string) => (s === "#" ? "wall" : s === " " ? "not seen yet" : objectName(s));
  if (look.open === 0) return what(look.then);
  const n = look.open;
  const cells = `open for ${n} cell${n === 1 ? "" : "s"}`;
  if (look.then === ".") return `open for ${n}+ cells`;
  if (look.then === "#" || look.then === " ") return `${cells}, then ${what(look.then)}`;
  return `${cells}, then the ${what(look.then)}`;
}

export interface SideHints {
  blocked: boolean;
  left: Look;
  right: Look;
}

export function sideHints(
  depths: readonly (number | null)[],
  symbolAt: SymbolAt,
  row: number,
  col: number,
  heading: Heading,
  range: number,
): SideHints {
  const maxCells = Math.floor(range);
  return {
    blocked: viewBlocked(depths),
    left: lookAlong(symbolAt, row, col, leftOf(heading), maxCells),
    right: lookAlong(symbolAt, row, col, rightOf(heading), maxCells),
  };
}
