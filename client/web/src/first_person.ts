// The hider's first-person view: a ray-cast pseudo-3D picture of walls, objects and floor from
// the hider's pose, as wide as the paper's cone (the map's field_of_view angle) and as deep as
// its range; beyond the range it is dark. The seeker is drawn only when the server's state
// carries its pose, which it does only while the seeker is in the hider's cone.
//
// Every colour, name and the robot's sprite come from the style (assets/style.json, style.ts),
// as the desktop client's (client/desktop/src/panels/first_person_scene.cpp) do.

import { GridModel, FLOOR, WALL, displayName, symbolColour } from "./grid";
import { castColumns, castRay, columnRay, focalLength, project, unhiddenColumns } from "./raycast";
import type { ColumnHit } from "./raycast";
import { headingDegrees } from "./protocol";
import type { CellRC, FieldOfView, Pose, State } from "./protocol";
import { sideHints, sideText } from "./side_hints";
import { drawShapes, font, hexToRgb, shade, style } from "./style";
import type { Box, Rgb, Style } from "./style";

const WALL_HEIGHT = 1.0; // in cells, eye at half of it: the horizon is the screen's middle

export interface FirstPersonScene {
  grid: GridModel;
  fov: FieldOfView;
  state: State;
  target?: CellRC; // the hiding spot the participant is asked to reach, when the layout is shown
  targetLabel?: string; // written above the target's tile: "your spot: behind desk"
  caught?: boolean; // the game ended in a catch: the robot stands right in front
}

// What the drawing needs of the viewer, worked out once.
interface Eye {
  W: number;
  H: number;
  vx: number;
  vy: number;
  heading: number;
  fovRad: number;
  range: number;
  focal: number;
  horizon: number;
}

function eyeOf(canvas: HTMLCanvasElement, scene: FirstPersonScene): Eye {
  const { W, H } = { W: canvas.width, H: canvas.height };
  const fovRad = (scene.fov.angle * Math.PI) / 180;
  const pose = scene.state.hider;
  return {
    W,
    H,
    vx: pose.col + 0.5,
    vy: pose.row + 0.5,
    heading: (headingDegrees(pose.heading) * Math.PI) / 180,
    fovRad,
    range: scene.fov.range,
    focal: focalLength(fovRad, W),
    horizon: H / 2,
  };
}

// What the picture shows besides itself, for the page to tell: whether the view was blocked and
// the side hints drawn.
export interface Drawn {
  blocked: boolean;
}

export function renderFirstPerson(canvas: HTMLCanvasElement, scene: FirstPersonScene, s: Style = style()): Drawn {
  const ctx = canvas.getContext("2d");
  if (!ctx) return { blocked: false };
  const eye = eyeOf(canvas, scene);
  const { grid, state } = scene;
  drawFloorAndCeiling(ctx, eye, scene, s);
  // Walls and objects, a column at a time; their depths also hide the seeker behind them.
  const hits = castColumns((r, c) => grid.blocked(r, c), eye.vx, eye.vy, eye.heading, eye.fovRad, eye.range, eye.W);
  const wallsBehind = drawColumns(ctx, eye, grid, hits, s);
  labelObjects(ctx, eye, grid, hits, s);
  const wallDepths = hits.map((hit) => (hit ? hit.depth : null));
  const columns = { first: wallDepths, wall: wallsBehind };
  labelTarget(ctx, eye, scene, wallDepths, s);
  const atHider = state.seeker && state.seeker.row === state.hider.row && state.seeker.col === state.hider.col;
  if (scene.caught || atHider) {
    drawRobotClose(ctx, eye, s);
    return { blocked: false };
  }
  if (state.seeker) drawRobot(ctx, eye, columns, state.hider, state.seeker, s);
  return { blocked: drawSideHints(ctx, eye, scene, wallDepths) };
}

// Ceiling and floor, pixel by pixel: the floor shows the cells as tiles (the game's grid),
// bright where the hider's cone reaches, dim where something blocks the sight, dark beyond the
// range.
function drawFloorAndCeiling(ctx: CanvasRenderingContext2D, eye: Eye, scene: FirstPersonScene, s: Style): void {
  const { W, H, horizon, focal, range, vx, vy } = eye;
  const fp = s.first_person;
  const { grid } = scene;
  const inView = new Set<number>(scene.state.view.map(([r, c]) => r * grid.cols + c));
  const img = ctx.createImageData(W, H);
  const data = img.data;
  const floorLit = hexToRgb(fp.floor_lit);
  const floorDim = hexToRgb(fp.floor_dim);
  const targetRgb = hexToRgb(s.marks.target_spot);
  const ceiling = hexToRgb(fp.ceiling);
  const beyond = hexToRgb(fp.beyond_range);
  const target = scene.target;
  const rays = Array.from({ length: W }, (_, x) => {
    const { angle, offset } = columnRay(eye.heading, eye.fovRad, x, W);
    return { dx: Math.cos(angle), dy: -Math.sin(angle), perDepth: 1 / Math.cos(offset) };
  });
  const put = (i: number, rgb: Rgb, k: number) => {
    data[i] = rgb[0] * k;
    data[i + 1] = rgb[1] * k;
    data[i + 2] = rgb[2] * k;
    data[i + 3] = 255;
  };
  for (let y = 0; y < H; y++) {
    const below = y - horizon + 0.5;
    for (let x = 0; x < W; x++) {
      const i = (y * W + x) * 4;
      if (below <= 0) {
        put(i, ceiling, 0.6 + 0.4 * (-below / horizon));
        continue;
      }
      // The floor point this pixel sees: straight-ahead depth from the eye height, then along
      // the pixel's ray.
      const ray = rays[x];
      const dist = ((focal * (WALL_HEIGHT / 2)) / below) * ray.perDepth;
      if (dist > range) {
        put(i, beyond, 1);
        continue;
      }
      const fx = vx + ray.dx * dist;
      const fy = vy + ray.dy * dist;
      const r = Math.floor(fy);
      const c = Math.floor(fx);
      const isTarget = target && target[0] === r && target[1] === c;
      const rgb = isTarget ? targetRgb : inView.has(r * grid.cols + c) ? floorLit : floorDim;
      // Tile edges, so that the grid's steps can be counted; a little wider far off, where a
      // seam of the style's width would be thinner than a pixel.
      const edge = Math.min(fx - c, c + 1 - fx, fy - r, r + 1 - fy);
      const seam = edge < fp.tile_seam.width + 0.01 * dist ? fp.tile_seam.shade : 1;
      put(i, rgb, seam * (1 - 0.55 * (dist / range)));
    }
  }
  ctx.putImageData(img, 0, 0);
}

// How bright a face is: side_face_shade of the style's colour on an "x" face (one running
// north-south, met crossing a column line), the colour itself up close on a "y" face, so that
// corners show; darker with distance. The desktop client shades its faces the same
// (assets/README.md, first_person.side_face_shade).
export function faceLight(side: "x" | "y", distance: number, s: Style = style()): number {
  return (side === "x" ? s.first_person.side_face_shade : 1) / (1 + 0.18 * distance);
}

// Where along its face a ray hit a cell, 0..1: what the wall seams are placed by.
function alongFace(eye: Eye, x: number, hit: ColumnHit): number {
  const { angle } = columnRay(eye.heading, eye.fovRad, x, eye.W);
  const at = hit.side === "x" ? eye.vy - Math.sin(angle) * hit.distance : eye.vx + Math.cos(angle) * hit.distance;
  return at - Math.floor(at);
}

// Objects are lower than walls (first_person.object_height), so over an object the wall behind
// it shows: that column is cast again past the objects, the wall drawn, then the object on it.
// The cast stops at a cell not seen yet (a hidden layout), and draws nothing there.
// Returns each column's wall depth, past its objects (null: no wall within range).
function drawColumns(
  ctx: CanvasRenderingContext2D,
  eye: Eye,
  grid: GridModel,
  hits: readonly (ColumnHit | null)[],
  s: Style,
): (number | null)[] {
  const wallOrUnseen = (r: number, c: number) => {
    const sym = grid.symbol(r, c);
    return sym === WALL || sym === undefined;
  };
  return hits.map((hit, x) => {
    if (!hit) return null;
    const sym = grid.symbol(hit.row, hit.col) ?? WALL;
    if (sym === WALL) {
      drawFace(ctx, eye, x, hit, sym, grid, s);
      return hit.depth;
    }
    const { angle, offset } = columnRay(eye.heading, eye.fovRad, x, eye.W);
    const behind = castRay(wallOrUnseen, eye.vx, eye.vy, angle, eye.range);
    const wall = behind && { ...behind, depth: behind.distance * Math.cos(offset) };
    if (wall && grid.symbol(wall.row, wall.col) === WALL) drawFace(ctx, eye, x, wall, WALL, grid, s);
    drawFace(ctx, eye, x, hit, sym, grid, s);
    return wall && wall.depth;
  });
}

function drawFace(
  ctx: CanvasRenderingContext2D,
  eye: Eye,
  x: number,
  hit: ColumnHit,
  sym: string,
  grid: GridModel,
  s: Style,
): void {
  const fp = s.first_person;
  const h = (eye.focal * WALL_HEIGHT) / hit.depth;
  const bottom = eye.horizon + h / 2; // on the floor, as a wall's bottom
  const height = sym === WALL ? h : h * fp.object_height;
  let k = faceLight(hit.side, hit.distance, s);
  if (sym === WALL) {
    const along = alongFace(eye, x, hit);
    if (Math.min(along, 1 - along) < fp.wall_seam.width) k *= fp.wall_seam.shade;
  }
  ctx.fillStyle = shade(symbolColour(grid, sym, s), k);
  ctx.fillRect(x, bottom - height, 1, height);
}

// Object names on their faces, so that "the hiding spot by the plant" can be found.
function labelObjects(
  ctx: CanvasRenderingContext2D,
  eye: Eye,
  grid: GridModel,
  hits: readonly (ColumnHit | null)[],
  s: Style,
): void {
  const labels = new Map<string, { sum: number; n: number; depth: number }>();
  hits.forEach((hit, x) => {
    const sym = hit && grid.symbol(hit.row, hit.col);
    if (!hit || !sym || sym === WALL || sym === FLOOR) return;
    const l = labels.get(sym) ?? { sum: 0, n: 0, depth: Infinity };
    l.sum += x;
    l.n += 1;
    l.depth = Math.min(l.depth, hit.depth);
    labels.set(sym, l);
  });
  ctx.textAlign = "center";
  ctx.textBaseline = "middle";
  for (const [sym, l] of labels) {
    if (l.n < 12) continue;
    // The middle of what the canvas shows of the object's face at its nearest: up close the face
    // runs off the bottom edge.
    const h = (eye.focal * WALL_HEIGHT) / l.depth;
    const bottom = eye.horizon + h / 2;
    const top = bottom - h * s.first_person.object_height;
    const y = (Math.max(0, top) + Math.min(eye.H, bottom)) / 2;
    outlinedText(ctx, displayName(grid, sym, s), l.sum / l.n, y, Math.max(11, Math.min(22, 60 / l.depth)), "#fff");
  }
}

function outlinedText(
  ctx: CanvasRenderingContext2D,
  text: string,
  x: number,
  y: number,
  size: number,
  colour: string,
): void {
  ctx.font = font(size, true);
  ctx.lineJoin = "round";
  ctx.strokeStyle = "rgba(0,0,0,0.65)";
  ctx.lineWidth = 3;
  ctx.strokeText(text, x, y);
  ctx.fillStyle = colour;
  ctx.fillText(text, x, y);
}

// Text on a dark backing, legible over any wall or floor; `align` as the canvas's textAlign.
function backedText(
  ctx: CanvasRenderingContext2D,
  text: string,
  x: number,
  y: number,
  size: number,
  colour: string,
  align: "left" | "center" | "right",
): void {
  ctx.font = font(size, true);
  const w = ctx.measureText(text).width;
  const left = align === "left" ? x : align === "right" ? x - w : x - w / 2;
  ctx.fillStyle = "rgba(0, 0, 0, 0.72)";
  ctx.fillRect(left - 8, y - size * 0.75, w + 16, size * 1.5);
  ctx.textAlign = align;
  ctx.textBaseline = "middle";
  ctx.fillStyle = colour;
  ctx.fillText(text, x, y);
}

// The spot to reach, named above its tile when the tile's centre is in view and within range, and
// no nearer wall or object hides it.
function labelTarget(
  ctx: CanvasRenderingContext2D,
  eye: Eye,
  scene: FirstPersonScene,
  wallDepths: readonly (number | null)[],
  s: Style,
): void {
  if (!scene.target || !scene.targetLabel) return;
  const [r, c] = scene.target;
  const p = project(eye.vx, eye.vy, eye.heading, eye.fovRad, eye.W, c + 0.5, r + 0.5);
  if (!p || p.depth < 0.3 || Math.hypot(c + 0.5 - eye.vx, r + 0.5 - eye.vy) > eye.range) return;
  const column = Math.floor(p.column);
  if (column < 0 || column >= eye.W) return;
  const wall = wallDepths[column];
  if (wall !== null && wall < p.depth) return;
  const floorY = eye.horizon + (eye.focal * (WALL_HEIGHT / 2)) / p.depth;
  const size = 17;
  ctx.font = font(size, true);
  const half = ctx.measureText(scene.targetLabel).width / 2 + 10;
  const x = Math.max(half, Math.min(eye.W - half, p.column));
  backedText(ctx, scene.targetLabel, x, Math.min(eye.H - size, floorY - size - 6), size, s.marks.target_spot, "center");
}

// Does the robot face the viewer? Its heading against the direction from it to the viewer.
function facesViewer(viewer: Pose, seeker: Pose): boolean {
  const sh = (headingDegrees(seeker.heading) * Math.PI) / 180;
  const tx = viewer.col - seeker.col;
  const ty = -(viewer.row - seeker.row);
  return Math.cos(sh) * tx + Math.sin(sh) * ty > 0;
}

// Per screen column, the depth of what it hits first (a wall or an object) and of the first wall.
export interface ColumnDepths {
  first: readonly (number | null)[];
  wall: readonly (number | null)[];
}

// Where a sprite from `left` to `right` at `depth` shows, as clip rectangles [x, y, w, h]: whole
// columns where nothing nearer stands (raycast.ts's unhiddenColumns), one rectangle per run; and,
// where only objects are nearer, the part above the highest of their tops in the run, since an
// object is lower than a wall and the robot taller than most objects.
export function robotClipRects(
  left: number,
  right: number,
  depth: number,
  columns: ColumnDepths,
  objectTop: (x: number) => number,
  height: number,
): [number, number, number, number][] {
  const whole = unhiddenColumns(left, right, depth, columns.first);
  const inWhole = new Set(whole);
  const overObjects = unhiddenColumns(left, right, depth, columns.wall).filter((x) => !inWhole.has(x));
  const rects = columnRuns(whole).map(([a, b]): [number, number, number, number] => [a, 0, b + 1 - a, height]);
  for (const [a, b] of columnRuns(overObjects)) {
    let top = Infinity;
    for (let x = a; x <= b; x++) top = Math.min(top, objectTop(x));
    if (top > 0) rects.push([a, 0, b + 1 - a, top]);
  }
  return rects;
}

// The robot as the style's sprite, in a box as wide as tall standing on its cell, hidden where a
// wall or an object is nearer. The cone test is the server's, on cell centres: a robot whose
// centre is just inside the cone's edge would be drawn half off the picture, so its box is moved
// in to lie whole inside the canvas, and the picture keeps the robot in view whenever the server
// says it is.
function drawRobot(
  ctx: CanvasRenderingContext2D,
  eye: Eye,
  columns: ColumnDepths,
  viewer: Pose,
  seeker: Pose,
  s: Style,
): void {
  const p = project(eye.vx, eye.vy, eye.heading, eye.fovRad, eye.W, seeker.col + 0.5, seeker.row + 0.5);
  if (!p) return;
  const depth = Math.max(p.depth, 0.3);
  const size = Math.min(eye.H * 1.5, (eye.focal * WALL_HEIGHT * s.robot.height) / depth);
  const bottom = eye.horizon + (eye.focal * (WALL_HEIGHT / 2)) / depth;
  const left = Math.max(0, Math.min(eye.W - size, p.column - size / 2));
  const box: Box = { x: left, y: bottom - size, w: size, h: size };
  // An object's top in a column: its face's bottom on the floor, object_height of a wall up.
  const objectTop = (x: number) => {
    const h = (eye.focal * WALL_HEIGHT) / columns.first[x]!;
    return eye.horizon + h / 2 - h * s.first_person.object_height;
  };
  const rects = robotClipRects(left, left + size, p.depth, columns, objectTop, eye.H);
  if (rects.length === 0) return;
  // One clip path of a rectangle per run of unhidden columns, and the sprite drawn once in it.
  ctx.save();
  ctx.beginPath();
  for (const [x, y, w, h] of rects) ctx.rect(x, y, w, h);
  ctx.clip();
  drawShapes(ctx, s.robot.parts, box, s.agents.seeker.colour, facesViewer(viewer, seeker));
  ctx.restore();
  ctx.textAlign = "center";
  ctx.textBaseline = "bottom";
  const size2 = Math.max(12, Math.min(20, size / 5));
  ctx.font = font(size2, true);
  const half = ctx.measureText(s.agents.seeker.name).width / 2 + 2;
  const x = Math.max(half, Math.min(eye.W - half, left + size / 2));
  outlinedText(ctx, s.agents.seeker.name, x, Math.max(size2 + 2, box.y - 4), size2, "#fff");
}

// Consecutive columns as [first, last] runs.
export function columnRuns(columns: readonly number[]): [number, number][] {
  const runs: [number, number][] = [];
  for (const x of columns) {
    const last = runs[runs.length - 1];
    if (last && x === last[1] + 1) last[1] = x;
    else runs.push([x, x]);
  }
  return runs;
}

// A catch: the robot is on the hider's cell, so it stands right in front, large and facing.
function drawRobotClose(ctx: CanvasRenderingContext2D, eye: Eye, s: Style): void {
  const size = Math.min(eye.H * 0.92, eye.W * 0.9);
  const box: Box = { x: (eye.W - size) / 2, y: eye.H - size, w: size, h: size };
  drawShapes(ctx, s.robot.parts, box, s.agents.seeker.colour, true);
}

// Facing a wall (side_hints.ts): what lies to the left and to the right, at the view's edges.
// True when the view was blocked and the hints drawn.
function drawSideHints(
  ctx: CanvasRenderingContext2D,
  eye: Eye,
  scene: FirstPersonScene,
  wallDepths: readonly (number | null)[],
): boolean {
  const { grid, state } = scene;
  const symbolAt = (r: number, c: number) => (grid.inside(r, c) ? (grid.symbol(r, c) ?? " ") : WALL);
  const h = sideHints(wallDepths, symbolAt, state.hider.row, state.hider.col, state.hider.heading, eye.range);
  if (!h.blocked) return false;
  const name = (sym: string) => displayName(grid, sym);
  const left = `\u2190 left: ${sideText(h.left, name)}`;
  const right = `right: ${sideText(h.right, name)} \u2192`;
  // As large as lets both fit side by side; one above the other when even the smallest does not.
  let size = 20;
  const widths = () => {
    ctx.font = font(size, true);
    return ctx.measureText(left).width + ctx.measureText(right).width;
  };
  while (size > 13 && widths() > eye.W - 64) size--;
  const stacked = widths() > eye.W - 64;
  const y = eye.horizon - eye.H * 0.18;
  backedText(ctx, left, 14, stacked ? y - size : y, size, "#fff", "left");
  backedText(ctx, right, eye.W - 14, stacked ? y + size : y, size, "#fff", "right");
  return true;
}
