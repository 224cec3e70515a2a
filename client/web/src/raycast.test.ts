import { describe, expect, it } from "vitest";
import {
  castRay,
  columnDepths,
  columnRay,
  gridBlocked,
  planeToScreen,
  project,
  screenToPlane,
  unhiddenColumns,
} from "./raycast";

// A 5x5 room: walls around, one block at (1, 3).
const blocked = (r: number, c: number) => r <= 0 || c <= 0 || r >= 4 || c >= 4 || (r === 1 && c === 3);

describe("castRay", () => {
  it("hits the east wall straight ahead", () => {
    const hit = castRay(blocked, 1.5, 2.5, 0, 10);
    expect(hit).toEqual({ distance: 2.5, row: 2, col: 4, side: "x" });
  });
  it("goes north (angle pi/2) towards row 0", () => {
    const hit = castRay(blocked, 1.5, 3.5, Math.PI / 2, 10)!;
    expect(hit.row).toBe(0);
    expect(hit.col).toBe(1);
    expect(hit.side).toBe("y");
    expect(hit.distance).toBeCloseTo(2.5); // the bottom face of row 0 is at y = 1
  });
  it("finds the block on a diagonal", () => {
    const hit = castRay(blocked, 1.5, 3.5, Math.PI / 4, 10)!;
    // North-east from (row 3, col 1): (2, 2), then (1, 3) is the block.
    expect([hit.row, hit.col]).toEqual([1, 3]);
  });
  it("returns null beyond the range", () => {
    expect(castRay(blocked, 1.5, 2.5, 0, 2)).toBeNull();
  });
});

// The reference the view is held to: column i of W sits at x_i = (W/2 - (i + 0.5)) / (W/2) on a
// flat image plane, and its ray looks along heading + atan(x_i * tan(fov/2)).
const planeXOf = (i: number, width: number) => (width / 2 - (i + 0.5)) / (width / 2);
const referenceAngle = (heading: number, fov: number, i: number, width: number) =>
  heading + Math.atan(planeXOf(i, width) * Math.tan(fov / 2));
const QUARTER = Math.PI / 2;
const columnsOf = (n: number) => Array.from({ length: n }, (_, i) => i);

describe("columnRay", () => {
  it("is the flat image plane's ray, the left edge on the counter-clockwise side", () => {
    for (const [heading, fov, width] of [
      [0, QUARTER, 48],
      [Math.PI / 4, Math.PI / 4, 800],
      [3, 1.2, 7],
    ]) {
      for (const i of [0, 1, Math.floor(width / 2), width - 1]) {
        const ray = columnRay(heading, fov, i, width);
        expect(ray.angle).toBeCloseTo(referenceAngle(heading, fov, i, width), 12);
        expect(ray.offset).toBeCloseTo(ray.angle - heading, 12);
      }
      expect(columnRay(heading, fov, 0, width).offset).toBeGreaterThan(0);
      expect(columnRay(heading, fov, width - 1, width).offset).toBeLessThan(0);
    }
  });
  it("spaces the columns evenly on the plane, not in angle, and stays inside the cone", () => {
    const fov = QUARTER;
    const tans = columnsOf(100).map((i) => Math.tan(columnRay(0, fov, i, 100).offset));
    for (let i = 1; i < 100; i++) expect(tans[i - 1] - tans[i]).toBeCloseTo(2 / 100, 12);
    const offsets = columnsOf(100).map((i) => columnRay(0, fov, i, 100).offset);
    expect(offsets[0] - offsets[1]).toBeLessThan(offsets[49] - offsets[50]); // denser at the edges
    expect(Math.max(...offsets.map(Math.abs))).toBeLessThan(fov / 2);
  });
  it("maps screen to plane and back", () => {
    expect(screenToPlane(0, 800)).toBe(1);
    expect(screenToPlane(400, 800)).toBe(0);
    expect(screenToPlane(800, 800)).toBe(-1);
    for (const x of [0, 13.25, 400, 799.5]) expect(planeToScreen(screenToPlane(x, 800), 800)).toBeCloseTo(x, 12);
  });
});

// Hand-made rooms: a blocked half-plane is a straight wall, whatever the heading.
const eastOf = (k: number) => (_r: number, c: number) => c >= k;
const northOf = (k: number) => (r: number) => r <= k;

describe("columnDepths", () => {
  it("gives a straight wall faced head-on the same depth in every column", () => {
    const poses: [ReturnType<typeof eastOf>, number, number, number, number][] = [
      [eastOf(9), 5, 2, 0, 6.5], // facing east from (2.5, 5.5): the wall's face is x = 9
      [northOf(1), 6, 3, QUARTER, 4.5], // facing north from y = 6.5: the face is y = 2
      [(_r, c) => c <= 0, 4, 6, Math.PI, 5.5], // facing west: the face is x = 1
    ];
    for (const [blocked, row, col, heading, expected] of poses) {
      const depths = columnDepths(blocked, row, col, heading, QUARTER, 100, 48);
      expect(depths).toHaveLength(48);
      for (const d of depths) expect(Math.abs(d! - expected)).toBeLessThan(1e-9);
    }
  });
  it("gives a wall at 45 degrees an inverse depth linear in x_i, so that its edges are straight", () => {
    // Facing north-east from (2.5, 5.5) at the wall x = 9: a point at plane x_i lies along
    // forward + x_i * tan(fov/2) * left, so its depth is 6.5 / (cos h - x_i * tan(fov/2) * sin h).
    const h = Math.PI / 4;
    const fov = QUARTER;
    const depths = columnDepths(eastOf(9), 5, 2, h, fov, 1e4, 48);
    columnsOf(48).forEach((i) => {
      const inverse = (Math.cos(h) - planeXOf(i, 48) * Math.tan(fov / 2) * Math.sin(h)) / 6.5;
      expect(Math.abs(1 / depths[i]! - inverse)).toBeLessThan(1e-9);
    });
    for (let i = 1; i < 47; i++) {
      expect(Math.abs(1 / depths[i - 1]! - 2 / depths[i]! + 1 / depths[i + 1]!)).toBeLessThan(1e-9);
    }
  });
  it("has no wall where the ray reaches none within the range along it", () => {
    // Head-on at the wall 6.5 ahead, range 8: a ray reaches it when 6.5 / cos(offset) <= 8.
    const depths = columnDepths(eastOf(9), 5, 2, 0, QUARTER, 8, 48);
    columnsOf(48).forEach((i) => {
      const along = 6.5 / Math.cos(referenceAngle(0, QUARTER, i, 48));
      if (along <= 8) expect(depths[i]).toBeCloseTo(6.5, 9);
      else expect(depths[i]).toBeNull();
    });
    expect(depths[0]).toBeNull();
    expect(depths[24]).not.toBeNull();
  });
  it("reads a grid by the desktop's rule: '.' and ' ' are open, outside is wall", () => {
    const blocked = gridBlocked(["#####", "#. B#", "#####"]);
    expect([blocked(1, 1), blocked(1, 2), blocked(1, 3), blocked(0, 1)]).toEqual([false, false, true, true]);
    expect([blocked(-1, 1), blocked(3, 1), blocked(1, -1), blocked(1, 5)]).toEqual([true, true, true, true]);
    // From the centre of (1, 1) facing east: the object's face x = 3 is 1.5 ahead.
    expect(columnDepths(blocked, 1, 1, 0, 0.2, 10, 4)).toEqual([1.5, 1.5, 1.5, 1.5].map((d) => expect.closeTo(d, 12)));
  });
});

describe("the seeker's sprite and the walls", () => {
  it("puts a point a column's ray hits in that column, at that column's depth", () => {
    for (const heading of [0, Math.PI / 4, 2.5]) {
      const x0 = 2.5;
      const y0 = 5.5;
      const depths = columnDepths(eastOf(9), 5, 2, heading, QUARTER, 1e4, 800);
      for (const i of [0, 1, 150, 234, 399, 400, 565, 799]) {
        const { angle } = columnRay(heading, QUARTER, i, 800);
        const hit = castRay(eastOf(9), x0, y0, angle, 1e4);
        if (!hit) continue;
        const p = project(x0, y0, heading, QUARTER, 800, x0 + Math.cos(angle) * hit.distance, y0 - Math.sin(angle) * hit.distance)!;
        expect(Math.floor(p.column)).toBe(i);
        expect(p.column).toBeCloseTo(i + 0.5, 6);
        expect(p.depth).toBeCloseTo(depths[i]!, 9);
      }
    }
  });
  it("is hidden exactly in the columns where a wall is nearer", () => {
    // Facing east from (1.5, 5.5); a pillar fills cell (5, 4), the back wall is x = 12. The
    // seeker stands at (7.5, 4.5), behind the pillar's left corner.
    const blocked = (r: number, c: number) => c >= 12 || (r === 5 && c === 4);
    const W = 200;
    const depths = columnDepths(blocked, 5, 1, 0, QUARTER, 20, W);
    const p = project(1.5, 5.5, 0, QUARTER, W, 7.5, 4.5)!;
    const left = Math.round(p.column - 8);
    const shown = unhiddenColumns(left, left + 16, p.depth, depths);
    // Reference: a column is hidden when its ray crosses the pillar's square [4, 5] x [5, 6].
    const crossesPillar = (i: number) => {
      const a = referenceAngle(0, QUARTER, i, W);
      const [dx, dy] = [Math.cos(a), -Math.sin(a)];
      const [tx0, tx1] = [(4 - 1.5) / dx, (5 - 1.5) / dx];
      const [ty0, ty1] = [(5 - 5.5) / dy, (6 - 5.5) / dy].sort((u, v) => u - v);
      return Math.max(tx0, ty0) < Math.min(tx1, ty1);
    };
    const span = columnsOf(16).map((k) => left + k);
    expect(shown).toEqual(span.filter((i) => !crossesPillar(i)));
    expect(shown.length).toBeGreaterThan(0);
    expect(shown.length).toBeLessThan(span.length);
    for (const i of shown) expect(depths[i]!).toBeGreaterThan(p.depth); // the back wall is farther
  });
  it("shows where there is no wall, hides where the wall is as near, and stays on screen", () => {
    const depths = [null, 3, 2.999, 5, null];
    expect(unhiddenColumns(-3, 9, 3, depths)).toEqual([0, 3, 4]);
    expect(unhiddenColumns(1.5, 4, 3, depths)).toEqual([3]);
  });
});

describe("project", () => {
  it("puts a point straight ahead in the middle of the screen", () => {
    const p = project(0.5, 0.5, 0, Math.PI / 2, 200, 3.5, 0.5)!;
    expect(p.column).toBeCloseTo(100);
    expect(p.depth).toBeCloseTo(3);
  });
  it("puts a point to the left (north when facing east) on the left half", () => {
    const p = project(0.5, 2.5, 0, Math.PI / 2, 200, 2.5, 1.5)!;
    expect(p.column).toBeLessThan(100);
    expect(p.column).toBeCloseTo(100 - (1 / 2) * 100);
  });
  it("says nothing of a point behind", () => {
    expect(project(2.5, 2.5, 0, Math.PI / 2, 200, 1.5, 2.5)).toBeNull();
  });
});
