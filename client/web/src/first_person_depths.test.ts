// One look for both clients: the desktop client's first-person view (client/desktop/src/logic/
// first_person.cpp) wrote tests/clients/first-person-depths.json, the wall depth of each screen
// column for poses on the shipped maps, and the web client's columnDepths must give the same.

import { existsSync, readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { describe, expect, it } from "vitest";
import { columnDepths, gridBlocked } from "./raycast";
import { HEADINGS, headingDegrees } from "./protocol";
import type { Heading } from "./protocol";

const here = dirname(fileURLToPath(import.meta.url));
const GOLDEN = join(here, "../../../tests/clients/first-person-depths.json");

interface DepthCase {
  map: string;
  grid: string[];
  angle_degrees: number;
  range_cells: number;
  pose: { row: number; col: number; heading: Heading };
  depths: (number | null)[];
}

interface Golden {
  columns: number;
  cases: DepthCase[];
}

const golden: Golden | null = existsSync(GOLDEN) ? JSON.parse(readFileSync(GOLDEN, "utf8")) : null;
const radians = (degrees: number) => (degrees * Math.PI) / 180;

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
      const ours = columnDepths(
        gridBlocked(c.grid),
        row,
        col,
        radians(headingDegrees(heading)),
        radians(c.angle_degrees),
        c.range_cells,
        golden!.columns,
      );
      c.depths.forEach((want, i) => {
        const got = ours[i];
        const where = `column ${i}: desktop ${want}, web ${got}`;
        if (want === null) expect(got, where).toBeNull();
        else expect(got !== null && Math.abs(got - want) <= 1e-9, where).toBe(true);
      });
    });
  });
});
