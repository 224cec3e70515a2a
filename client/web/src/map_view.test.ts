import { afterEach, describe, expect, it } from "vitest";
import { GridModel } from "./grid";
import { MIN_ICON_PIXELS, drawMap, iconCells, legendEntries, placeLabels } from "./map_view";
import type { Agent, MapDrawing, PlacedLabel } from "./map_view";
import type { Heading } from "./protocol";
import { SHIPPED_STYLE, copyStyle, setStyle } from "./style";
import { fakeCanvas } from "./testing/fake_canvas";
import type { Op } from "./testing/fake_canvas";

afterEach(() => setStyle(null));

// Two desks apart (one of three cells in an L, one of one cell), a plant touching the L only at a
// corner, and a kind the style does not list.
const LINES = ["########", "#DD....#", "#.DP...#", "#.....D#", "#QQ....#", "########"];
const grid = (lines = LINES) =>
  new GridModel({
    name: "t", rows: lines.length, cols: lines[0].length, cell_size: 1, connectivity: 8,
    field_of_view: { angle: 90, range: 8 }, grid: lines, legend: { D: "desk", P: "plant", Q: "filing-cabinet" },
  });

describe("the plan's icons", () => {
  it("go once on each 4-connected region of an object, at its cell nearest the centroid", () => {
    expect(iconCells(grid())).toEqual([
      { symbol: "D", cell: [1, 2] }, // the L (1,1) (1,2) (2,2): centroid (1.33, 1.67)
      { symbol: "P", cell: [2, 3] }, // touches the L's corner only: a region of its own
      { symbol: "D", cell: [3, 6] },
      { symbol: "Q", cell: [4, 1] }, // a tie between (4,1) and (4,2): the first
    ]);
  });

  const iconOps = (ops: Op[]) =>
    ops.filter((o) => (o.op === "fill" && o.fillStyle === SHIPPED_STYLE.marks.icon_ink) || (o.op === "stroke" && o.strokeStyle === SHIPPED_STYLE.marks.icon_ink));

  it("are drawn one cell in size in the style's ink, and not at all on cells under 10 px", () => {
    const big = fakeCanvas(8 * 20, 6 * 20);
    drawMap(big.canvas, { grid: grid(), agents: [] });
    const desk = SHIPPED_STYLE.objects.desk.icon.length;
    const plant = SHIPPED_STYLE.objects.plant.icon.length;
    const other = SHIPPED_STYLE.object_default.icon.length;
    expect(iconOps(big.ops)).toHaveLength(2 * desk + plant + other);
    const small = fakeCanvas(8 * (MIN_ICON_PIXELS - 1), 6 * (MIN_ICON_PIXELS - 1));
    drawMap(small.canvas, { grid: grid(), agents: [] });
    expect(iconOps(small.ops)).toHaveLength(0);
  });
});

describe("the plan's colours are the style's", () => {
  const cellFill = (ops: Op[], r: number, c: number, px = 20) =>
    ops.find((o) => o.op === "fillRect" && o.args[0] === c * px && o.args[1] === r * px && o.args[2] === px)!.fillStyle;

  it("colours each cell by its terrain or its object's kind, and follows a changed style", () => {
    const { canvas, ops } = fakeCanvas(160, 120);
    drawMap(canvas, { grid: grid(), agents: [] });
    expect(cellFill(ops, 0, 0)).toBe(SHIPPED_STYLE.terrain.wall.colour);
    expect(cellFill(ops, 1, 4)).toBe(SHIPPED_STYLE.terrain.floor.colour);
    expect(cellFill(ops, 1, 1)).toBe(SHIPPED_STYLE.objects.desk.colour);
    expect(cellFill(ops, 4, 1)).toBe(SHIPPED_STYLE.object_default.colour);
    const other = copyStyle();
    other.objects.desk.colour = "#010203";
    setStyle(other);
    const again = fakeCanvas(160, 120);
    drawMap(again.canvas, { grid: grid(), agents: [] });
    expect(cellFill(again.ops, 1, 1)).toBe("#010203");
  });

  it("marks the target spot in the style's colour, with its name", () => {
    const { canvas, ops } = fakeCanvas(160, 120);
    drawMap(canvas, { grid: grid(), agents: [], target: [3, 3], targetName: "behind desk", labels: true });
    expect(ops.some((o) => o.op === "strokeRect" && o.strokeStyle === SHIPPED_STYLE.marks.target_spot)).toBe(true);
    const name = ops.find((o) => o.op === "fillText" && o.text === "behind desk")!;
    expect(name.fillStyle).toBe(SHIPPED_STYLE.marks.target_spot);
  });
});

describe("the plan's key", () => {
  it("lists each kind on the map once, with the style's name, colour and icon, then the spot and the agents", () => {
    const entries = legendEntries(grid(), { spotName: "your hiding spot: behind desk", hiderName: "you", seekerName: "robot" });
    expect(entries.map((e) => [e.kind, e.name, e.colour])).toEqual([
      ["object", "desk", SHIPPED_STYLE.objects.desk.colour],
      ["object", "plant", SHIPPED_STYLE.objects.plant.colour],
      ["object", "filing-cabinet", SHIPPED_STYLE.object_default.colour],
      ["spot", "your hiding spot: behind desk", SHIPPED_STYLE.marks.target_spot],
      ["hider", "you", SHIPPED_STYLE.agents.hider.colour],
      ["seeker", "robot", SHIPPED_STYLE.agents.seeker.colour],
    ]);
    expect(entries[0].icon).toEqual(SHIPPED_STYLE.objects.desk.icon);
  });

  it("uses the style's display names (coffee table, not coffee-table)", () => {
    const g = new GridModel({
      name: "t", rows: 3, cols: 3, cell_size: 1, connectivity: 8, field_of_view: { angle: 90, range: 8 },
      grid: ["###", "#K#", "###"], legend: { K: "coffee-table" },
    });
    expect(legendEntries(g, { hiderName: "you", seekerName: "robot" })[0].name).toBe("coffee table");
  });
});

describe("the names on the plan", () => {
  const px = 20;
  const measure = (t: string) => t.length * 6;
  const agent = (role: "hider" | "seeker", row: number, col: number, heading: Heading = "E"): Agent => ({
    pose: { row, col, heading }, colour: "#fff", label: role === "hider" ? "you" : "robot", role,
  });
  const overlap = (a: PlacedLabel, b: PlacedLabel) => Math.abs(a.x - b.x) * 2 < a.w + b.w && Math.abs(a.y - b.y) * 2 < a.h + b.h;
  const drawing = (agents: Agent[], extra: Partial<MapDrawing> = {}): MapDrawing => ({ grid: grid(), agents, labels: true, ...extra });

  it("put you above and the robot below when they share a cell (a catch)", () => {
    const [you, robot] = placeLabels(drawing([agent("hider", 3, 3), agent("seeker", 3, 3)]), px, measure);
    expect(overlap(you, robot)).toBe(false);
    expect(you.y).toBeLessThan(3 * px);
    expect(robot.y).toBeGreaterThan(4 * px);
  });

  it("never overlap when the two are on neighbouring cells, in any direction, nor with the spot's name", () => {
    for (const [dr, dc] of [[-1, -1], [-1, 0], [-1, 1], [0, -1], [0, 1], [1, -1], [1, 0], [1, 1], [0, 0]]) {
      const labels = placeLabels(
        drawing([agent("hider", 3, 3), agent("seeker", 3 + dr, 3 + dc)], { target: [3, 3], targetName: "behind desk" }),
        px,
        measure,
      );
      expect(labels).toHaveLength(3);
      for (let i = 0; i < labels.length; i++)
        for (let j = i + 1; j < labels.length; j++) expect(overlap(labels[i], labels[j]), `${dr},${dc}: ${i} ${j}`).toBe(false);
    }
  });

  it("are above the agent otherwise", () => {
    const [you, robot] = placeLabels(drawing([agent("hider", 2, 1), agent("seeker", 4, 6)]), px, measure);
    expect(you.y).toBeLessThan(2 * px);
    expect(robot.y).toBeLessThan(4 * px);
  });

  it("draw the robot as a disc under a smaller arrow of the hider's at a catch", () => {
    const { canvas, ops } = fakeCanvas(160, 120);
    drawMap(canvas, drawing([{ ...agent("hider", 3, 3), colour: "#0000ff" }, { ...agent("seeker", 3, 3), colour: "#ff0000" }]));
    const disc = ops.findIndex((o) => o.op === "arc" && o.args[0] === 70 && o.args[1] === 70);
    expect(disc).toBeGreaterThan(-1);
    const discFill = ops.slice(disc).find((o) => o.op === "fill")!;
    expect(discFill.fillStyle).toBe("#ff0000");
    const arrowFill = ops.slice(disc).filter((o) => o.op === "fill")[1];
    expect(arrowFill.fillStyle).toBe("#0000ff"); // after the disc: on top
    const arrowTip = ops.slice(disc).find((o) => o.op === "moveTo")!;
    expect(arrowTip.args[0]).toBeLessThan(px * 0.42); // smaller than an arrow on its own
  });
});
