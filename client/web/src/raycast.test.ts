import { describe, expect, it } from "vitest";
import { castRay, columnAngle, project } from "./raycast";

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

describe("columnAngle", () => {
  it("spans the cone from its counter-clockwise edge on the left", () => {
    const fov = Math.PI / 2;
    expect(columnAngle(0, fov, 0, 100)).toBeCloseTo(fov / 2 - fov / 200);
    expect(columnAngle(0, fov, 99, 100)).toBeCloseTo(-fov / 2 + fov / 200);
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
