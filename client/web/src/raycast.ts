// Ray casting for the first-person view. Continuous coordinates: x grows east along columns, y
// grows south along rows, the centre of cell (r, c) is (c + 0.5, r + 0.5). Angles are in radians,
// counter-clockwise from east as the engine's headings are, so a direction is (cos a, -sin a).
//
// This draws the picture only. What the hider sees is decided by the server with the engine's
// exact integer visibility; the seeker is drawn when, and only when, the server's state carries
// it (docs/protocol.md, "state").

export interface Hit {
  distance: number; // along the ray, in cells
  row: number;
  col: number;
  side: "x" | "y"; // the face hit: a vertical (x) or horizontal (y) grid line
}

export type Blocked = (row: number, col: number) => boolean;

// The first blocked cell along the ray from (x, y) at angle `angle`, within maxDistance cells
// (grid DDA, Amanatides and Woo), or null when the ray runs out of range first.
export function castRay(blocked: Blocked, x: number, y: number, angle: number, maxDistance: number): Hit | null {
  const dx = Math.cos(angle);
  const dy = -Math.sin(angle);
  let col = Math.floor(x);
  let row = Math.floor(y);
  const stepCol = dx > 0 ? 1 : -1;
  const stepRow = dy > 0 ? 1 : -1;
  const tDeltaX = dx === 0 ? Infinity : Math.abs(1 / dx);
  const tDeltaY = dy === 0 ? Infinity : Math.abs(1 / dy);
  let tMaxX = dx === 0 ? Infinity : (dx > 0 ? col + 1 - x : x - col) * tDeltaX;
  let tMaxY = dy === 0 ? Infinity : (dy > 0 ? row + 1 - y : y - row) * tDeltaY;
  for (;;) {
    let side: "x" | "y";
    let t: number;
    if (tMaxX < tMaxY) {
      t = tMaxX;
      tMaxX += tDeltaX;
      col += stepCol;
      side = "x";
    } else {
      t = tMaxY;
      tMaxY += tDeltaY;
      row += stepRow;
      side = "y";
    }
    if (t > maxDistance) return null;
    if (blocked(row, col)) return { distance: t, row, col, side };
  }
}

// The view is a flat image plane, as a camera's is, so that straight walls stay straight: the
// screen's columns are evenly spaced on the plane, not in angle. A plane cannot reach 90 degrees
// off the heading, so a cone of 180 degrees or more is drawn 179 wide (as the desktop does).
const MAX_FOV = (179 * Math.PI) / 180;

function halfTan(fov: number): number {
  return Math.tan(Math.min(fov, MAX_FOV) / 2);
}

// The screen-to-plane mapping that walls, floor and sprites all go through. A screen x (pixel i
// spans [i, i + 1)) is at plane coordinate +1 on the left edge (the cone's counter-clockwise
// side), 0 in the middle and -1 on the right edge; plane coordinate p looks along
// heading + atan(p * tan(fov / 2)). Written as the desktop's column_offset writes it, so that
// both clients round alike.
export function screenToPlane(screenX: number, width: number): number {
  return 1 - (2 * screenX) / width;
}

export function planeToScreen(p: number, width: number): number {
  return (width / 2) * (1 - p);
}

// Pixels per cell of lateral offset at depth 1: what walls' and sprites' heights scale by.
export function focalLength(fov: number, width: number): number {
  return width / 2 / halfTan(fov);
}

// The ray through the middle of screen column i of `width`: its angle, and its offset from the
// heading, whose cosine turns a distance along the ray into a depth along the view direction.
export function columnRay(heading: number, fov: number, i: number, width: number): { angle: number; offset: number } {
  const offset = Math.atan(screenToPlane(i + 0.5, width) * halfTan(fov));
  return { angle: heading + offset, offset };
}

export interface ColumnHit extends Hit {
  depth: number; // along the view direction: what the plane scales a wall's height by
}

// One ray per screen column, left to right, from (x, y). The cone is the paper's: nothing counts
// beyond `range` cells along the ray, so a ray that reaches no blocked cell within it is null
// (no wall in that column).
export function castColumns(
  blocked: Blocked,
  x: number,
  y: number,
  heading: number,
  fov: number,
  range: number,
  columns: number,
): (ColumnHit | null)[] {
  const out: (ColumnHit | null)[] = [];
  for (let i = 0; i < columns; i++) {
    const ray = columnRay(heading, fov, i, columns);
    const hit = castRay(blocked, x, y, ray.angle, range);
    out.push(hit && { ...hit, depth: hit.distance * Math.cos(ray.offset) });
  }
  return out;
}

// The wall depth per column seen from the centre of cell (row, col): the figures the desktop
// client's first_person.cpp is held to (tests/clients/first-person-depths.json).
export function columnDepths(
  blocked: Blocked,
  row: number,
  col: number,
  headingRad: number,
  fovRad: number,
  range: number,
  columns: number,
): (number | null)[] {
  return castColumns(blocked, col + 0.5, row + 0.5, headingRad, fovRad, range, columns).map((h) => h && h.depth);
}

// Blocked cells of a whole grid by the desktop's rule: '.' (floor) and ' ' (unknown) let sight
// through, any other symbol blocks it, and outside the grid counts as wall, as in the engine.
export function gridBlocked(grid: readonly string[]): Blocked {
  return (row, col) => {
    const line = grid[row];
    if (line === undefined || col < 0 || col >= line.length) return true;
    return line[col] !== "." && line[col] !== " ";
  };
}

// Where a point lands on screen: its screen x (may be off screen) by the same plane as the
// columns' rays, so that a point a column's ray hits lands in that column; and its depth, or
// null when it is behind the viewer.
export function project(
  viewX: number,
  viewY: number,
  heading: number,
  fov: number,
  width: number,
  px: number,
  py: number,
): { column: number; depth: number; bearing: number } | null {
  const ex = px - viewX;
  const ey = -(py - viewY); // counter-clockwise angles: flip the south-growing y
  const depth = ex * Math.cos(heading) + ey * Math.sin(heading);
  if (depth <= 1e-6) return null;
  const lateral = -ex * Math.sin(heading) + ey * Math.cos(heading); // positive: to the left
  const column = planeToScreen(lateral / depth / halfTan(fov), width);
  return { column, depth, bearing: Math.atan2(lateral, depth) };
}

// The screen columns from `left` up to `right` where a sprite at `depth` shows: exactly those
// whose wall is farther than it, or that have no wall.
export function unhiddenColumns(
  left: number,
  right: number,
  depth: number,
  wallDepths: readonly (number | null)[],
): number[] {
  const out: number[] = [];
  for (let i = Math.max(0, Math.ceil(left)); i < Math.min(wallDepths.length, right); i++) {
    const wall = wallDepths[i];
    if (wall === null || depth < wall) out.push(i);
  }
  return out;
}
