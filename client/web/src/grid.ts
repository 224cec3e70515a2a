// What a client knows of the map's static layout: the symbol of each cell, or nothing yet.
// With the layout shown (the room's show_map), everything is known from the start; with it
// hidden, a cell becomes known when the server reports it in the hider's line of sight
// (`blocked_in_view`) — the person remembers what they have seen, and so does this model.

import type { MapInfo } from "./protocol";

export const FLOOR = ".";
export const WALL = "#";

export class GridModel {
  readonly rows: number;
  readonly cols: number;
  private readonly cells: (string | undefined)[];
  private readonly names = new Map<string, string>(); // symbol -> what it is ("wall", "plant")

  constructor(map: MapInfo) {
    this.rows = map.rows;
    this.cols = map.cols;
    this.cells = new Array<string | undefined>(map.rows * map.cols).fill(undefined);
    if (map.grid) {
      map.grid.forEach((line, r) => {
        for (let c = 0; c < this.cols; c++) this.cells[r * this.cols + c] = line[c] ?? WALL;
      });
    }
    for (const [sym, name] of Object.entries(map.legend ?? {})) this.names.set(sym, name);
  }

  get layoutKnown(): boolean {
    return this.cells.every((c) => c !== undefined);
  }

  inside(r: number, c: number): boolean {
    return r >= 0 && c >= 0 && r < this.rows && c < this.cols;
  }

  symbol(r: number, c: number): string | undefined {
    if (!this.inside(r, c)) return WALL;
    return this.cells[r * this.cols + c];
  }

  // Walls and objects block sight and movement; outside the grid counts as wall.
  blocked(r: number, c: number): boolean {
    const s = this.symbol(r, c);
    return s !== undefined && s !== FLOOR;
  }

  // Records a cell seen in line of sight. A blocked cell is reported with its symbol; the cells
  // of the hider's view are floor.
  learn(r: number, c: number, symbol: string): void {
    if (this.inside(r, c)) this.cells[r * this.cols + c] = symbol;
  }

  nameOf(symbol: string): string {
    if (symbol === WALL) return "wall";
    if (symbol === FLOOR) return "floor";
    return this.names.get(symbol) ?? symbol;
  }
}

// A colour per symbol: walls grey, floor light, each object its own hue, stable across pages.
const OBJECT_HUES = [28, 200, 120, 280, 340, 50, 170, 230, 0, 90, 310, 150, 260, 20, 190, 70];

export function symbolColour(symbol: string, lightness = 50): string {
  if (symbol === WALL) return `hsl(220 8% ${lightness}%)`;
  if (symbol === FLOOR) return `hsl(40 20% ${Math.min(95, lightness + 40)}%)`;
  const hue = OBJECT_HUES[symbol.charCodeAt(0) % OBJECT_HUES.length];
  return `hsl(${hue} 55% ${lightness}%)`;
}
