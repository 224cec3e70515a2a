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

// The angle of screen column i of `width` columns: the left edge of the screen is the
// counter-clockwise edge of the cone.
export function columnAngle(heading: number, fov: number, i: number, width: number): number {
  return heading + fov / 2 - (fov * (i + 0.5)) / width;
}

// Where a point lands on screen: its column (may be off screen), and its distance along the
// view direction (the depth that walls are compared with), or null when it is behind the viewer.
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
  const focal = width / 2 / Math.tan(fov / 2);
  const column = width / 2 - (lateral / depth) * focal;
  return { column, depth, bearing: Math.atan2(lateral, depth) };
}
