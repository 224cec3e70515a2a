// What a client knows of the map's static layout: the symbol of each cell, or nothing yet.
// With the layout shown (the room's show_map), everything is known from the start; with it
// hidden, a cell becomes known when the server reports it in the hider's line of sight
// (`blocked_in_view`) — the person remembers what they have seen, and so does this model.

import type { MapInfo } from "./protocol";
import { objectStyle, style } from "./style";
import type { Style } from "./style";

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

// A symbol's colour and the name a participant reads for it, from the style (assets/style.json):
// terrain for walls and floor, the object's kind (by the legend's name for the symbol) for the
// rest; a kind the style does not list is object_default under the legend's name.
export function symbolColour(grid: GridModel, symbol: string | undefined, s: Style = style()): string {
  if (symbol === undefined) return s.terrain.unknown.colour;
  if (symbol === WALL) return s.terrain.wall.colour;
  if (symbol === FLOOR) return s.terrain.floor.colour;
  return objectStyle(grid.nameOf(symbol), s).colour;
}

export function displayName(grid: GridModel, symbol: string, s: Style = style()): string {
  if (symbol === WALL) return s.terrain.wall.name;
  if (symbol === FLOOR) return s.terrain.floor.name;
  return objectStyle(grid.nameOf(symbol), s).name;
}

// The object symbols of the layout known so far, in the order they first appear (row by row).
export function objectSymbols(grid: GridModel): string[] {
  const out: string[] = [];
  for (let r = 0; r < grid.rows; r++) {
    for (let c = 0; c < grid.cols; c++) {
      const sym = grid.symbol(r, c);
      if (sym !== undefined && sym !== WALL && sym !== FLOOR && !out.includes(sym)) out.push(sym);
    }
  }
  return out;
}
