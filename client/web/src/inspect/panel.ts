// What the inspector's panels share: the page's elements by id, and one colour per strategy so
// that a strategy looks the same in the belief bars, their history and the map's predicted poses.

import { style } from "../style";

export const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

// A colour per strategy, in the belief's order: the style's strategies (assets/style.json), which
// the desktop client's panels use too; more strategies than colours start the list again.
export const colourOf = (i: number) => {
  const palette = style().strategies;
  return palette[i % palette.length];
};

// A chart's canvas drawn at the size it is shown and at the screen's pixel density, so that its
// lines and text are sharp rather than its width attribute's pixels stretched to the card. The
// context is scaled to CSS pixels: the chart draws in `width` x `height` as it appears. Null
// while the canvas is not shown (it has no size to fit).
export interface Fitted {
  ctx: CanvasRenderingContext2D;
  width: number;
  height: number;
}

export function fitCanvas(canvas: HTMLCanvasElement): Fitted | null {
  const width = canvas.clientWidth;
  const height = canvas.clientHeight;
  const ctx = canvas.getContext("2d");
  if (!width || !height || !ctx) return null;
  const dpr = window.devicePixelRatio || 1;
  const w = Math.round(width * dpr);
  const h = Math.round(height * dpr);
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
  }
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  return { ctx, width, height };
}
