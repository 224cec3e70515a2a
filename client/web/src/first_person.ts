// The hider's first-person view: a ray-cast pseudo-3D picture of walls, objects and floor from
// the hider's pose, as wide as the paper's cone (the map's field_of_view angle) and as deep as
// its range; beyond the range it is dark. The seeker is drawn only when the server's state
// carries its pose, which it does only while the seeker is in the hider's cone.

import { GridModel, FLOOR, WALL, symbolColour } from "./grid";
import { castColumns, columnRay, focalLength, project, unhiddenColumns } from "./raycast";
import { headingDegrees } from "./protocol";
import type { CellRC, FieldOfView, Pose, State } from "./protocol";

const WALL_HEIGHT = 1.0; // in cells, eye at half of it: the horizon is the screen's middle

export interface FirstPersonScene {
  grid: GridModel;
  fov: FieldOfView;
  state: State;
  target?: CellRC; // the hiding spot the participant is asked to reach, when the layout is shown
}

// Parses "hsl(h s% l%)" colours of symbolColour into RGB for the floor's pixel buffer.
function hslToRgb(h: number, s: number, l: number): [number, number, number] {
  const a = s * Math.min(l, 1 - l);
  const f = (n: number) => {
    const k = (n + h / 30) % 12;
    return l - a * Math.max(-1, Math.min(k - 3, 9 - k, 1));
  };
  return [f(0) * 255, f(8) * 255, f(4) * 255];
}

export function renderFirstPerson(canvas: HTMLCanvasElement, scene: FirstPersonScene): void {
  const ctx = canvas.getContext("2d");
  if (!ctx) return;
  const W = canvas.width;
  const H = canvas.height;
  const { grid, fov, state } = scene;
  const pose = state.hider;
  const heading = (headingDegrees(pose.heading) * Math.PI) / 180;
  const fovRad = (fov.angle * Math.PI) / 180;
  const range = fov.range;
  const vx = pose.col + 0.5;
  const vy = pose.row + 0.5;
  const focal = focalLength(fovRad, W);
  const horizon = H / 2;

  const inView = new Set<number>(state.view.map(([r, c]) => r * grid.cols + c));

  // Ceiling and floor, pixel by pixel: the floor shows the cells as tiles (the game's grid),
  // bright where the hider's cone reaches, dim where something blocks the sight, dark beyond
  // the range.
  const img = ctx.createImageData(W, H);
  const data = img.data;
  const floorLit = hslToRgb(40, 0.25, 0.72);
  const floorDim = hslToRgb(40, 0.12, 0.42);
  const targetRgb = hslToRgb(140, 0.6, 0.55);
  const ceiling = hslToRgb(220, 0.15, 0.16);
  const rays = Array.from({ length: W }, (_, x) => {
    const { angle, offset } = columnRay(heading, fovRad, x, W);
    return { dx: Math.cos(angle), dy: -Math.sin(angle), perDepth: 1 / Math.cos(offset) };
  });
  for (let y = 0; y < H; y++) {
    const below = y - horizon + 0.5;
    for (let x = 0; x < W; x++) {
      const i = (y * W + x) * 4;
      if (below <= 0) {
        const k = 0.6 + 0.4 * (-below / horizon);
        data[i] = ceiling[0] * k;
        data[i + 1] = ceiling[1] * k;
        data[i + 2] = ceiling[2] * k;
        data[i + 3] = 255;
        continue;
      }
      // The floor point this pixel sees: straight-ahead depth from the eye height, then along
      // the pixel's ray.
      const depth = (focal * (WALL_HEIGHT / 2)) / below;
      const ray = rays[x];
      const dist = depth * ray.perDepth;
      const fx = vx + ray.dx * dist;
      const fy = vy + ray.dy * dist;
      let rgb: [number, number, number];
      let k = 1;
      if (dist > range) {
        rgb = [8, 8, 12];
      } else {
        const r = Math.floor(fy);
        const c = Math.floor(fx);
        const lit = inView.has(r * grid.cols + c);
        rgb = scene.target && scene.target[0] === r && scene.target[1] === c ? targetRgb : lit ? floorLit : floorDim;
        // Tile edges, so that the grid's steps can be counted.
        const ex = Math.min(fx - c, c + 1 - fx);
        const ey = Math.min(fy - r, r + 1 - fy);
        const edge = Math.min(ex, ey) < 0.03 + 0.01 * dist ? 0.75 : 1;
        k = edge * (1 - 0.55 * (dist / range));
      }
      data[i] = rgb[0] * k;
      data[i + 1] = rgb[1] * k;
      data[i + 2] = rgb[2] * k;
      data[i + 3] = 255;
    }
  }
  ctx.putImageData(img, 0, 0);

  // Walls and objects, a column at a time; their depths also hide the seeker behind them.
  const labels = new Map<string, { sum: number; n: number; depth: number; name: string }>();
  const hits = castColumns((r, c) => grid.blocked(r, c), vx, vy, heading, fovRad, range, W);
  hits.forEach((hit, x) => {
    if (!hit) return;
    const h = (focal * WALL_HEIGHT) / hit.depth;
    const sym = grid.symbol(hit.row, hit.col) ?? WALL;
    const light = (hit.side === "x" ? 58 : 46) * (1 - 0.5 * (hit.distance / range)) + 10;
    ctx.fillStyle = symbolColour(sym, light);
    ctx.fillRect(x, horizon - h / 2, 1, h);
    if (sym !== WALL && sym !== FLOOR) {
      const key = sym;
      const l = labels.get(key) ?? { sum: 0, n: 0, depth: Infinity, name: grid.nameOf(sym) };
      l.sum += x;
      l.n += 1;
      l.depth = Math.min(l.depth, hit.depth);
      labels.set(key, l);
    }
  });

  // Object names on their faces, so that "the hiding spot by the plant" can be found.
  ctx.textAlign = "center";
  ctx.textBaseline = "middle";
  for (const l of labels.values()) {
    if (l.n < 12) continue;
    const size = Math.max(11, Math.min(22, 60 / l.depth));
    ctx.font = `600 ${size}px system-ui, sans-serif`;
    ctx.fillStyle = "rgba(255,255,255,0.92)";
    ctx.strokeStyle = "rgba(0,0,0,0.6)";
    ctx.lineWidth = 3;
    const x = l.sum / l.n;
    ctx.strokeText(l.name, x, horizon);
    ctx.fillText(l.name, x, horizon);
  }

  const wallDepths = hits.map((hit) => (hit ? hit.depth : null));
  if (state.seeker) drawSeeker(ctx, W, H, focal, wallDepths, pose, heading, fovRad, state.seeker);
}

// The seeker as a robot standing on its cell, column by column behind the walls in front of it.
// Its face (a lit sensor band) shows when it faces the hider, its back when it faces away.
function drawSeeker(
  ctx: CanvasRenderingContext2D,
  W: number,
  H: number,
  focal: number,
  wallDepths: readonly (number | null)[],
  viewer: Pose,
  heading: number,
  fovRad: number,
  seeker: Pose,
): void {
  const p = project(viewer.col + 0.5, viewer.row + 0.5, heading, fovRad, W, seeker.col + 0.5, seeker.row + 0.5);
  if (!p) return;
  const size = (focal * 0.8) / Math.max(p.depth, 0.35);
  const left = Math.round(p.column - size / 2);
  const bottom = H / 2 + (focal * (WALL_HEIGHT / 2)) / Math.max(p.depth, 0.35);
  const top = bottom - size * 1.15;
  // Does it face us? The angle between its heading and the direction from it to the hider.
  const sh = (headingDegrees(seeker.heading) * Math.PI) / 180;
  const tx = viewer.col - seeker.col;
  const ty = -(viewer.row - seeker.row);
  const facing = Math.cos(sh) * tx + Math.sin(sh) * ty > 0;
  for (const x of unhiddenColumns(left, left + size, p.depth, wallDepths)) {
    const u = (x - left) / size; // 0..1 across the robot
    const body = Math.abs(u - 0.5) < 0.42;
    if (!body) continue;
    const round = Math.sqrt(Math.max(0, 1 - ((u - 0.5) / 0.42) ** 2));
    ctx.fillStyle = `rgb(${40 + 40 * round}, ${50 + 60 * round}, ${90 + 100 * round})`;
    ctx.fillRect(x, top + size * 0.15, 1, bottom - top - size * 0.15);
    // The head, a dome on top.
    const dome = Math.abs(u - 0.5) < 0.3 ? Math.sqrt(1 - ((u - 0.5) / 0.3) ** 2) : 0;
    if (dome > 0) {
      ctx.fillStyle = `rgb(${60 + 60 * round}, ${70 + 70 * round}, ${110 + 100 * round})`;
      ctx.fillRect(x, top + size * 0.15 - size * 0.15 * dome, 1, size * 0.15 * dome + 1);
    }
    if (facing && Math.abs(u - 0.5) < 0.3) {
      ctx.fillStyle = "rgb(255, 70, 60)";
      ctx.fillRect(x, top + size * 0.3, 1, size * 0.08);
    }
  }
}
