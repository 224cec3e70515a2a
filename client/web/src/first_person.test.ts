import { afterEach, describe, expect, it } from "vitest";
import { faceLight, renderFirstPerson, robotClipRects } from "./first_person";
import type { FirstPersonScene } from "./first_person";
import { GridModel } from "./grid";
import { castColumns, focalLength, unhiddenColumns } from "./raycast";
import type { Pose } from "./protocol";
import { SHIPPED_STYLE, copyStyle, hexToRgb, setStyle, shade } from "./style";
import { fakeCanvas } from "./testing/fake_canvas";
import type { Op } from "./testing/fake_canvas";

afterEach(() => setStyle(null));

const W = 400;
const H = 240;
const FOCAL = focalLength(Math.PI / 2, W); // 90 degrees
const ROOM = ["#########", "#.......#", "#.......#", "#.......#", "#.......#", "#.......#", "#########"];

function grid(lines: string[] = ROOM): GridModel {
  return new GridModel({
    name: "t", rows: lines.length, cols: lines[0].length, cell_size: 1, connectivity: 8,
    field_of_view: { angle: 90, range: 8 }, grid: lines, legend: { D: "desk", Q: "filing-cabinet" },
  });
}

function scene(g: GridModel, hider: Pose, extra: Partial<FirstPersonScene> & { seeker?: Pose } = {}): FirstPersonScene {
  const { seeker, ...rest } = extra;
  return {
    grid: g,
    fov: { angle: 90, range: 8 },
    state: { type: "state", step: 3, step_limit: 50, status: "running", hider, view: [[hider.row, hider.col]], ...(seeker ? { seeker } : {}) },
    ...rest,
  };
}

function draw(sc: FirstPersonScene, s = SHIPPED_STYLE): Op[] {
  const { canvas, ops } = fakeCanvas(W, H);
  renderFirstPerson(canvas, sc, s);
  return ops;
}

const columnFills = (ops: Op[], x: number) => ops.filter((o) => o.op === "fillRect" && o.args[0] === x && o.args[2] === 1);
const texts = (ops: Op[]) => ops.filter((o) => o.op === "fillText").map((o) => o.text);

describe("the first-person view's colours are the style's", () => {
  const sc = scene(grid(), { row: 2, col: 1, heading: "E" });

  it("draws a wall at the style's colour, shaded by its face and distance, and full light is the colour", () => {
    expect(faceLight("y", 0)).toBe(1);
    expect(faceLight("x", 0)).toBe(SHIPPED_STYLE.first_person.side_face_shade);
    expect(shade(SHIPPED_STYLE.terrain.wall.colour, faceLight("y", 0))).toBe(`rgb(${hexToRgb(SHIPPED_STYLE.terrain.wall.colour).join(", ")})`);
    // The middle column looks east at the wall's face (an "x" face), mid-cell: no seam.
    const hit = castColumns((r, c) => grid().blocked(r, c), 1.5, 2.5, 0, Math.PI / 2, 8, W)[W / 2]!;
    expect(hit.side).toBe("x");
    const [fill] = columnFills(draw(sc), W / 2);
    expect(fill.fillStyle).toBe(shade(SHIPPED_STYLE.terrain.wall.colour, faceLight("x", hit.distance)));
  });

  it("draws the same scene differently when the style's wall colour changes", () => {
    const other = copyStyle(SHIPPED_STYLE);
    other.terrain.wall.colour = "#ff00ff";
    const a = new Set(draw(sc).filter((o) => o.op === "fillRect").map((o) => o.fillStyle));
    const b = new Set(draw(sc, other).filter((o) => o.op === "fillRect").map((o) => o.fillStyle));
    expect([...a].some((f) => !b.has(f))).toBe(true);
    expect(b.has(shade("#ff00ff", faceLight("x", 6.5)))).toBe(true); // the east wall, 6.5 cells off
    // setStyle changes what the default style is.
    setStyle(other);
    const { canvas, ops } = fakeCanvas(W, H);
    renderFirstPerson(canvas, sc);
    expect(columnFills(ops, W / 2)[0].fillStyle).toBe(shade("#ff00ff", faceLight("x", 6.5)));
  });

  it("draws the floor, the ceiling and beyond the range in the style's colours", () => {
    const { canvas, image } = fakeCanvas(W, H);
    renderFirstPerson(canvas, scene(grid(), { row: 2, col: 1, heading: "E" }));
    const px = (x: number, y: number) => Array.from(image()!.slice((y * W + x) * 4, (y * W + x) * 4 + 3));
    expect(px(0, 0)).toEqual(hexToRgb(SHIPPED_STYLE.first_person.ceiling).map((v) => Math.floor(v))); // the top, k = 1
  });

  it("draws seams on walls where a face meets the next cell's", () => {
    const ops = draw(sc);
    const wall = SHIPPED_STYLE.terrain.wall.colour;
    const seam = shade(wall, faceLight("x", 6.5) * SHIPPED_STYLE.first_person.wall_seam.shade);
    // Where the straight-ahead ray's neighbours cross from row 2's face to row 1's or 3's.
    expect(ops.some((o) => o.op === "fillRect" && o.args[2] === 1 && o.fillStyle === seam)).toBe(true);
  });
});

describe("objects in the first-person view", () => {
  const g = grid(["#########", "#.......#", "#..D....#", "#.......#", "#########"]);
  const sc = scene(g, { row: 2, col: 1, heading: "E" });

  it("stand on the floor at object_height of a wall, in their kind's colour, the wall behind them above", () => {
    const [wall, desk] = columnFills(draw(sc), W / 2);
    const depth = 1.5; // the desk's west face from the hider's cell centre
    const h = FOCAL / depth;
    const [, y, , height] = desk.args;
    expect(desk.fillStyle).toBe(shade(SHIPPED_STYLE.objects.desk.colour, faceLight("x", depth)));
    expect(height).toBeCloseTo(h * SHIPPED_STYLE.first_person.object_height);
    expect(y + height).toBeCloseTo(H / 2 + h / 2); // its bottom where a wall's is at that depth
    expect(wall.fillStyle).toContain("rgb(");
    expect(wall.args[3]).toBeCloseTo(FOCAL / 6.5); // the east wall behind, full height
  });

  it("are named on their faces by the style's name, else the legend's", () => {
    expect(texts(draw(sc))).toContain("desk");
    const q = grid(["#########", "#.......#", "#..Q....#", "#.......#", "#########"]);
    const ops = draw(scene(q, { row: 2, col: 1, heading: "E" }));
    expect(texts(ops)).toContain("filing-cabinet");
    expect(columnFills(ops, W / 2)[1].fillStyle).toBe(shade(SHIPPED_STYLE.object_default.colour, faceLight("x", 1.5)));
  });
});

const robotOps = (ops: Op[]) => {
  const colours = new Set(SHIPPED_STYLE.robot.parts.map((p) => p.colour));
  return ops.filter((o) => (o.op === "fill" || o.op === "stroke") && colours.has(o.op === "fill" ? o.fillStyle : o.strokeStyle));
};
const body = SHIPPED_STYLE.robot.parts[0]; // the first part: the body, a rect
const bodyRect = (ops: Op[]) => {
  const i = ops.findIndex((o) => o.op === "fill" && o.fillStyle === body.colour);
  return ops.slice(0, i).filter((o) => o.op === "moveTo" || o.op === "rect").at(-1)!;
};

describe("the robot in the first-person view", () => {
  const hider: Pose = { row: 3, col: 1, heading: "E" };

  it("is the style's sprite standing on its cell, its face shown when it faces the hider", () => {
    const seeker: Pose = { row: 3, col: 5, heading: "W" };
    const ops = draw(scene(grid(), hider, { seeker }));
    expect(robotOps(ops).length).toBeGreaterThan(0);
    const face = SHIPPED_STYLE.robot.parts.find((p) => p.facing)!;
    expect(ops.some((o) => o.op === "fill" && o.fillStyle === face.colour)).toBe(true);
    const away = draw(scene(grid(), hider, { seeker: { ...seeker, heading: "E" } }));
    const faceOnly = SHIPPED_STYLE.robot.parts.filter((p) => p.colour === face.colour && !p.facing).length;
    expect(away.filter((o) => o.op === "fill" && o.fillStyle === face.colour).length).toBe(faceOnly);
    expect(texts(ops)).toContain("robot");
  });

  it("is clipped to the columns no nearer wall or object hides, one clip rect per run", () => {
    // The desk at (3, 3) hides most of a robot at (2, 5), left of straight ahead.
    const g = grid(["#########", "#.......#", "#.......#", "#..D....#", "#.......#", "#.......#", "#########"]);
    const seeker: Pose = { row: 2, col: 5, heading: "W" };
    const ops = draw(scene(g, hider, { seeker }));
    const clip = ops.findIndex((o) => o.op === "clip");
    expect(clip).toBeGreaterThan(-1);
    const path = ops.slice(0, clip).map((o) => o.op).lastIndexOf("beginPath");
    const rects = ops.slice(path, clip).filter((o) => o.op === "rect");
    const depths = castColumns((r, c) => g.blocked(r, c), 1.5, 3.5, 0, Math.PI / 2, 8, W).map((h) => h && h.depth);
    const depth = 4;
    const size = (FOCAL * SHIPPED_STYLE.robot.height) / depth;
    const centre = (W / 2) * (1 - 1 / 4); // one cell to the left at depth 4
    const shown = unhiddenColumns(centre - size / 2, centre + size / 2, depth, depths);
    expect(shown.length).toBeGreaterThan(0);
    expect(shown.length).toBeLessThan(size - 1); // partly hidden
    expect(rects[0].args).toEqual([shown[0], 0, shown.length, H]);
    // Over the desk (lower than a wall) the robot's top shows: the columns the desk hides, cut at
    // the desk's top.
    const over = rects.slice(1).map((r) => r.args);
    expect(over.length).toBeGreaterThan(0);
    for (const [x, y, w, h] of over) {
      expect(y).toBe(0);
      expect(x + w <= shown[0] || x > shown[shown.length - 1]).toBe(true); // not the same columns again
      expect(h).toBeLessThan(H / 2); // above the desk's top, which is above the horizon
    }
  });

  it("shows over objects, never through walls", () => {
    // Columns 0-9: 0-1 open, 2-3 an object nearer then a wall beyond the robot, 4-5 an object
    // then a wall nearer than the robot, 6-7 a nearer wall, 8-9 farther walls.
    const first = [null, null, 1, 1, 1, 1, 2, 2, 9, 9];
    const wall = [null, null, 9, 9, 3, 3, 2, 2, 9, 9];
    const rects = robotClipRects(0, 10, 5, { first, wall }, (x) => 40 + x, 100);
    expect(rects).toEqual([
      [0, 0, 2, 100],
      [8, 0, 2, 100],
      [2, 0, 2, 42], // above the higher of the object's two tops
    ]);
  });

  it("is drawn whole inside the picture when its cell is at the cone's edge", () => {
    // (0.5 - 3) rows up and 3 columns on: 45 degrees left, the cone's edge.
    const seeker: Pose = { row: 1, col: 3, heading: "S" };
    const p = draw(scene(grid(), { row: 3, col: 1, heading: "E" }, { seeker }));
    const depth = 2;
    const size = (FOCAL * SHIPPED_STYLE.robot.height) / depth;
    const rect = bodyRect(p);
    // The body's rect starts body.x of the box in; the box at the canvas's left edge.
    expect(rect.args[0]).toBeGreaterThanOrEqual(0);
    expect(rect.op === "rect" ? rect.args[0] : rect.args[0] - (body as { r: number }).r * size).toBeCloseTo(
      (body as { x: number }).x * size,
      0,
    );
  });

  it("stands close up in front of the hider at a catch", () => {
    const ops = draw(scene(grid(), hider, { seeker: { row: 3, col: 1, heading: "N" } }));
    expect(ops.some((o) => o.op === "clip")).toBe(false);
    const size = Math.min(H * 0.92, W * 0.9);
    const rect = bodyRect(ops);
    expect(rect.args[1]).toBeCloseTo(H - size + (body as { y: number }).y * size, 0); // standing on the bottom edge
    // The game ended "caught" without the robot's pose: the same picture.
    const ended = draw(scene(grid(), hider, { caught: true }));
    expect(bodyRect(ended).args).toEqual(rect.args);
  });
});

describe("the cues of the first-person view", () => {
  it("names the target spot above its tile when it is in view", () => {
    const label = "your spot: behind desk";
    const ops = draw(scene(grid(), { row: 2, col: 1, heading: "E" }, { target: [2, 4], targetLabel: label }));
    expect(texts(ops)).toContain(label);
    const hiddenBy = grid(["#########", "#.......#", "#..D....#", "#.......#", "#########"]);
    expect(texts(draw(scene(hiddenBy, { row: 2, col: 1, heading: "E" }, { target: [2, 4], targetLabel: label })))).not.toContain(label);
    expect(texts(draw(scene(grid(), { row: 2, col: 1, heading: "W" }, { target: [2, 4], targetLabel: label })))).not.toContain(label);
  });

  it("says what lies left and right when a wall blocks the whole view", () => {
    const ops = draw(scene(grid(), { row: 1, col: 1, heading: "N" }));
    expect(texts(ops)).toContain("\u2190 left: wall");
    expect(texts(ops)).toContain("right: open for 6 cells, then wall \u2192");
    // A desk ahead on the left, open on the right: not blocked.
    const facingDesk = grid(["#########", "#.......#", "#D......#", "#.......#", "#########"]);
    expect(texts(draw(scene(facingDesk, { row: 3, col: 2, heading: "N" }))).some((t) => t?.includes("left:"))).toBe(false);
    expect(texts(draw(scene(grid(), { row: 2, col: 1, heading: "E" }))).some((t) => t?.includes("left:"))).toBe(false);
  });
});
