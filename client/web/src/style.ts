// The look both clients share: assets/style.json (assets/README.md says what each field is),
// bundled by Vite at build time and read by Vitest the same way. Nothing here is fetched at run
// time: a change to the file shows after the next build, in the web and the desktop client alike.
//
// The drawing code takes its colours from `style()`, so that a test can swap in another style
// (`setStyle`) and see the picture change with it.

import styleJson from "../../../assets/style.json";

export interface RectShape {
  shape: "rect";
  x: number;
  y: number;
  w: number;
  h: number;
  r?: number; // corner radius, box units
  fill?: boolean; // default true; false: the outline
}

export interface CircleShape {
  shape: "circle";
  x: number;
  y: number;
  r: number;
  fill?: boolean;
}

export interface LineShape {
  shape: "line";
  x0: number;
  y0: number;
  x1: number;
  y1: number;
}

// A shape of an icon or of the robot's sprite, in a unit box (x right, y down).
export type Shape = (RectShape | CircleShape | LineShape) & {
  colour?: string;
  width?: number; // a line's or an outline's stroke, box units
  facing?: boolean; // robot parts only: shown only when the robot faces the viewer
};

export interface Named {
  name: string;
  colour: string;
}

export interface ObjectStyle {
  name: string;
  colour: string;
  icon: Shape[];
}

export interface Seam {
  width: number; // cells either side of an edge
  shade: number; // factor on the colour
}

export interface Style {
  terrain: { wall: Named; floor: Named; unknown: Named };
  agents: { hider: Named; seeker: Named };
  marks: { target_spot: string; hiding_spot: string; caught: string; escaped: string; icon_ink: string };
  strategies: string[];
  first_person: {
    ceiling: string;
    floor_lit: string;
    floor_dim: string;
    beyond_range: string;
    tile_seam: Seam;
    wall_seam: Seam;
    side_face_shade: number;
    object_height: number;
  };
  objects: Record<string, ObjectStyle>;
  object_default: { colour: string; icon: Shape[] };
  robot: { height: number; parts: Shape[] };
  fonts: { text: string; bold: string };
  sounds: { robot_seen: string; caught: string; spot_reached: string };
}

// The file as shipped. Its shapes' "shape" fields are strings to TypeScript: the cast names them;
// style.test.ts checks every one against the types above.
export const SHIPPED_STYLE = styleJson as Style;

let current: Style = SHIPPED_STYLE;

export function style(): Style {
  return current;
}

// For tests: draw with another style; null goes back to the shipped one.
export function setStyle(s: Style | null): void {
  current = s ?? SHIPPED_STYLE;
}

// A deep copy to change a field of, for tests.
export function copyStyle(s: Style = current): Style {
  return JSON.parse(JSON.stringify(s)) as Style;
}

// The style of an object kind by the map legend's name for it ("coffee-table"); a kind the style
// does not list is drawn as object_default and named as the legend names it.
export function objectStyle(legendName: string, s: Style = current): ObjectStyle {
  const known = Object.prototype.hasOwnProperty.call(s.objects, legendName) ? s.objects[legendName] : undefined;
  return known ?? { name: legendName, colour: s.object_default.colour, icon: s.object_default.icon };
}

export type Rgb = [number, number, number];

// "#rrggbb" or "#rrggbbaa" (the alpha is dropped) to [r, g, b], 0..255.
export function hexToRgb(hex: string): Rgb {
  const n = parseInt(hex.slice(1, 7), 16);
  return [(n >> 16) & 255, (n >> 8) & 255, n & 255];
}

// The colour at `k` times its brightness, as a canvas colour string; k = 1 gives the colour itself.
export function shade(hex: string, k: number): string {
  const [r, g, b] = hexToRgb(hex);
  const f = (v: number) => Math.max(0, Math.min(255, Math.round(v * k)));
  return `rgb(${f(r)}, ${f(g)}, ${f(b)})`;
}

export function withAlpha(hex: string, alpha: number): string {
  const [r, g, b] = hexToRgb(hex);
  return `rgba(${r}, ${g}, ${b}, ${alpha})`;
}

export interface Box {
  x: number;
  y: number;
  w: number;
  h: number;
}

// The clients' thin stroke, box units, for a line or an outline that gives no width.
export const DEFAULT_STROKE = 0.06;

// The shapes drawn into `box` on the canvas, in order, each in its own colour or else `ink`.
// Parts with `facing` are left out unless `facing` is true (the robot turned towards the viewer).
export function drawShapes(
  ctx: CanvasRenderingContext2D,
  shapes: readonly Shape[],
  box: Box,
  ink: string,
  facing = false,
): void {
  const sx = (v: number) => box.x + v * box.w;
  const sy = (v: number) => box.y + v * box.h;
  const unit = Math.min(box.w, box.h);
  ctx.save();
  ctx.lineCap = "round";
  ctx.lineJoin = "round";
  for (const p of shapes) {
    if (p.facing && !facing) continue;
    const colour = p.colour ?? ink;
    ctx.fillStyle = colour;
    ctx.strokeStyle = colour;
    ctx.lineWidth = Math.max(1, (p.width ?? DEFAULT_STROKE) * unit);
    ctx.beginPath();
    if (p.shape === "line") {
      ctx.moveTo(sx(p.x0), sy(p.y0));
      ctx.lineTo(sx(p.x1), sy(p.y1));
      ctx.stroke();
      continue;
    }
    if (p.shape === "rect") roundedRect(ctx, sx(p.x), sy(p.y), p.w * box.w, p.h * box.h, (p.r ?? 0) * unit);
    else ctx.arc(sx(p.x), sy(p.y), p.r * unit, 0, 2 * Math.PI);
    if (p.fill === false) ctx.stroke();
    else ctx.fill();
  }
  ctx.restore();
}

// A rectangle with round corners as a path (the context's roundRect is newer than some browsers
// the study may meet).
function roundedRect(ctx: CanvasRenderingContext2D, x: number, y: number, w: number, h: number, r: number): void {
  const q = Math.max(0, Math.min(r, w / 2, h / 2));
  if (q === 0) {
    ctx.rect(x, y, w, h);
    return;
  }
  ctx.moveTo(x + q, y);
  ctx.arcTo(x + w, y, x + w, y + h, q);
  ctx.arcTo(x + w, y + h, x, y + h, q);
  ctx.arcTo(x, y + h, x, y, q);
  ctx.arcTo(x, y, x + w, y, q);
  ctx.closePath();
}

// The page's text font (the @font-face in style.css, from assets/fonts/), for canvas text too.
export const FONT_FAMILY = `"DejaVu Sans", sans-serif`;

export function font(px: number, bold = false): string {
  return `${bold ? "bold " : ""}${Math.round(px)}px ${FONT_FAMILY}`;
}
