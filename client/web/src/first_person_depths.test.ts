// One look for both clients: the desktop client's first-person view (client/desktop/src/logic/
// first_person.cpp) wrote tests/clients/first-person-depths.json, the wall depth of each screen
// column for poses on the shipped maps, and the web client's columnDepths must give the same.
// Each case also has the side hints of its pose (side_hints.ts: is the view blocked, what lies to
// the left and to the right, in words), which the web's must match word for word.

import { existsSync, readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { describe, expect, it } from "vitest";
import { columnDepths, gridBlocked } from "./raycast";
import { HEADINGS, headingDegrees } from "./protocol";
import type { Heading } from "./protocol";
import { leftOf, lookAlong, rightOf, sideText, viewBlocked } from "./side_hints";
import { objectStyle } from "./style";

const here = dirname(fileURLToPath(import.meta.url));
const GOLDEN = join(here, "../../../tests/clients/first-person-depths.json");

interface DepthCase {
  map: string;
  grid: string[];
  angle_degrees: number;
  range_cells: number;
  pose: { row: number; col: number; heading: Heading };
  depths: (number | null)[];
  legend?: Record<string, string>; // symbol -> the legend's object name ("K": "coffee-table")
  sides?: { blocked: boolean; left: SideCase; right: SideCase };
}

interface SideCase {
  open: number;
  then: string;
  text: string;
}

interface Golden {
  columns: number;
  cases: DepthCase[];
}

const golden: Golden | null = existsSync(GOLDEN) ? JSON.parse(readFileSync(GOLDEN, "utf8")) : null;
const radians = (degrees: number) => (degrees * Math.PI) / 180;

// The web's depth per column for a case's pose.
const webDepths = (c: DepthCase) =>
  columnDepths(
    gridBlocked(c.grid),
    c.pose.row,
    c.pose.col,
    radians(headingDegrees(c.pose.heading)),
    radians(c.angle_degrees),
    c.range_cells,
    golden!.columns,
  );

describe("columnDepths against the desktop client's depths", () => {
  it("has the golden file, with cases", () => {
    expect(golden, `${GOLDEN} is missing: the desktop side writes it`).not.toBeNull();
    expect(Number.isInteger(golden!.columns) && golden!.columns > 0).toBe(true);
    expect(golden!.cases.length).toBeGreaterThan(0);
  });
  (golden?.cases ?? []).forEach((c, n) => {
    const { row, col, heading } = c.pose;
    it(`case ${n}: ${c.map}, (${row}, ${col}) facing ${heading}, ${c.angle_degrees} degrees, ${c.range_cells} cells`, () => {
      expect(HEADINGS).toContain(heading);
      expect(c.depths).toHaveLength(golden!.columns);
      const ours = webDepths(c);
      c.depths.forEach((want, i) => {
        const got = ours[i];
        const where = `column ${i}: desktop ${want}, web ${got}`;
        if (want === null) expect(got, where).toBeNull();
        else expect(got !== null && Math.abs(got - want) <= 1e-9, where).toBe(true);
      });
    });
  });
});

// The grid's symbol by the desktop's rule: outside the grid '#', the rest as written.
const symbolAtOf = (grid: string[]) => (r: number, c: number) => {
  const line = grid[r];
  return line === undefined || c < 0 || c >= line.length ? "#" : line[c];
};

describe("the side hints against the desktop client's", () => {
  it("has the side hints and the legend in every case", () => {
    const missing = (golden?.cases ?? []).filter((c) => !c.sides || !c.legend).length;
    expect(missing, `${missing} cases of ${GOLDEN} have no "sides" or "legend" yet`).toBe(0);
  });
  (golden?.cases ?? []).forEach((c, n) => {
    if (!c.sides) return;
    const { row, col, heading } = c.pose;
    it(`case ${n}: ${c.map}, (${row}, ${col}) facing ${heading}`, () => {
      const depths = webDepths(c);
      expect(viewBlocked(depths), "blocked").toBe(c.sides!.blocked);
      // An object's display name: the style's, else the legend's name for it.
      const name = (sym: string) => objectStyle(c.legend?.[sym] ?? sym).name;
      const maxCells = Math.floor(c.range_cells);
      for (const [side, turned] of [["left", leftOf(heading)], ["right", rightOf(heading)]] as const) {
        const want = c.sides![side];
        const look = lookAlong(symbolAtOf(c.grid), row, col, turned, maxCells);
        expect({ ...look, text: sideText(look, name) }, side).toEqual(want);
      }
    });
  });
});
