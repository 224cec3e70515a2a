import { afterEach, describe, expect, it } from "vitest";
import { DEFAULT_STROKE, SHIPPED_STYLE, copyStyle, drawShapes, hexToRgb, objectStyle, setStyle, shade, style } from "./style";
import type { Shape } from "./style";
import { soundUrl } from "./sound";
import { colourOf } from "./inspect/panel";
import { fakeCanvas } from "./testing/fake_canvas";

afterEach(() => setStyle(null));

const HEX = /^#[0-9a-f]{6}([0-9a-f]{2})?$/i;
const num = (v: unknown) => typeof v === "number" && Number.isFinite(v);

// Every shape as style.ts's types say, since the JSON import is cast to them.
function checkShape(p: Shape, where: string): void {
  const fields = { rect: ["x", "y", "w", "h"], circle: ["x", "y", "r"], line: ["x0", "y0", "x1", "y1"] }[p.shape];
  expect(fields, `${where}: shape ${p.shape}`).toBeDefined();
  for (const f of fields!) expect(num((p as unknown as Record<string, unknown>)[f]), `${where}.${f}`).toBe(true);
  if (p.colour !== undefined) expect(p.colour, `${where}.colour`).toMatch(HEX);
  if ("r" in p && p.shape === "rect" && p.r !== undefined) expect(num(p.r)).toBe(true);
}

describe("the shipped style (assets/style.json)", () => {
  it("has a colour for every terrain, agent and mark, and the first-person view's numbers", () => {
    const s = SHIPPED_STYLE;
    for (const t of Object.values(s.terrain)) expect(t.colour).toMatch(HEX);
    for (const a of Object.values(s.agents)) expect(a.colour).toMatch(HEX);
    for (const m of Object.values(s.marks)) expect(m).toMatch(HEX);
    for (const c of s.strategies) expect(c).toMatch(HEX);
    const fp = s.first_person;
    for (const c of [fp.ceiling, fp.floor_lit, fp.floor_dim, fp.beyond_range]) expect(c).toMatch(HEX);
    for (const n of [fp.tile_seam.width, fp.tile_seam.shade, fp.wall_seam.width, fp.wall_seam.shade, fp.side_face_shade, fp.object_height])
      expect(num(n) && n > 0 && n <= 1).toBe(true);
    expect(s.agents.seeker.name).toBe("robot"); // the participant's word
  });

  it("draws every icon and the robot with shapes of the three kinds", () => {
    const s = SHIPPED_STYLE;
    for (const [kind, o] of Object.entries(s.objects)) {
      expect(o.colour, kind).toMatch(HEX);
      expect(o.name.length, kind).toBeGreaterThan(0);
      o.icon.forEach((p, i) => checkShape(p, `objects.${kind}.icon[${i}]`));
    }
    s.object_default.icon.forEach((p, i) => checkShape(p, `object_default.icon[${i}]`));
    s.robot.parts.forEach((p, i) => checkShape(p, `robot.parts[${i}]`));
    expect(s.robot.parts.every((p) => p.colour)).toBe(true);
  });

  it("names a sound file that the build bundles for every cue", () => {
    for (const cue of ["robot_seen", "caught", "spot_reached"] as const) expect(soundUrl(cue), cue).toBeTruthy();
  });
});

describe("objectStyle", () => {
  it("finds a kind by the legend's name, with its display name", () => {
    expect(objectStyle("coffee-table")).toEqual(SHIPPED_STYLE.objects["coffee-table"]);
    expect(objectStyle("coffee-table").name).toBe("coffee table");
  });

  it("draws a kind the style does not list as object_default, named as the legend names it", () => {
    expect(objectStyle("filing-cabinet")).toEqual({
      name: "filing-cabinet",
      colour: SHIPPED_STYLE.object_default.colour,
      icon: SHIPPED_STYLE.object_default.icon,
    });
    expect(objectStyle("constructor").colour).toBe(SHIPPED_STYLE.object_default.colour); // not Object's
  });
});

describe("colours", () => {
  it("reads #rrggbb and #rrggbbaa", () => {
    expect(hexToRgb("#7a7f8a")).toEqual([0x7a, 0x7f, 0x8a]);
    expect(hexToRgb("#3cc0ff99")).toEqual([0x3c, 0xc0, 0xff]);
  });

  it("shades: 1 is the colour itself, 0.5 half of it", () => {
    expect(shade("#7a7f8a", 1)).toBe("rgb(122, 127, 138)");
    expect(shade("#7a7f8a", 0.5)).toBe("rgb(61, 64, 69)");
  });

  it("gives the inspector's strategies the style's colours, round again past the last", () => {
    const s = copyStyle();
    s.strategies = ["#111111", "#222222"];
    setStyle(s);
    expect([0, 1, 2].map(colourOf)).toEqual(["#111111", "#222222", "#111111"]);
    setStyle(null);
    expect(colourOf(0)).toBe(style().strategies[0]);
  });
});

describe("drawShapes", () => {
  const box = { x: 10, y: 20, w: 100, h: 50 };

  it("draws each shape into the box, in its own colour or the ink", () => {
    const { canvas, ops } = fakeCanvas(200, 200);
    const shapes: Shape[] = [
      { shape: "rect", x: 0.1, y: 0.2, w: 0.5, h: 0.4 },
      { shape: "circle", x: 0.5, y: 0.5, r: 0.1, colour: "#ff0000", fill: false },
      { shape: "line", x0: 0, y0: 0, x1: 1, y1: 1 },
    ];
    drawShapes(canvas.getContext("2d")!, shapes, box, "#123456");
    const rect = ops.find((o) => o.op === "rect")!;
    expect(rect.args).toEqual([20, 30, 50, 20]);
    expect(ops.find((o) => o.op === "fill")!.fillStyle).toBe("#123456");
    const arc = ops.find((o) => o.op === "arc")!;
    expect(arc.args.slice(0, 3)).toEqual([60, 45, 5]); // the radius in the box's smaller side
    const outline = ops.filter((o) => o.op === "stroke")[0];
    expect(outline.strokeStyle).toBe("#ff0000");
    const line = ops.filter((o) => o.op === "stroke")[1];
    expect(line.strokeStyle).toBe("#123456");
    expect(line.lineWidth).toBeCloseTo(DEFAULT_STROKE * 50);
    expect(ops.filter((o) => o.op === "lineTo").at(-1)!.args).toEqual([110, 70]);
  });

  it("shows the robot's face only when it faces the viewer", () => {
    const parts: Shape[] = [
      { shape: "rect", x: 0, y: 0, w: 1, h: 1, colour: "#000001" },
      { shape: "rect", x: 0.3, y: 0.2, w: 0.4, h: 0.1, colour: "#000002", facing: true },
    ];
    const away = fakeCanvas(200, 200);
    drawShapes(away.canvas.getContext("2d")!, parts, box, "#fff", false);
    expect(away.ops.filter((o) => o.op === "fill").map((o) => o.fillStyle)).toEqual(["#000001"]);
    const towards = fakeCanvas(200, 200);
    drawShapes(towards.canvas.getContext("2d")!, parts, box, "#fff", true);
    expect(towards.ops.filter((o) => o.op === "fill").map((o) => o.fillStyle)).toEqual(["#000001", "#000002"]);
  });
});
