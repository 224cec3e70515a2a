import { describe, expect, it } from "vitest";
import { actionForKey, actionForStick } from "./controls";
import { headingOffset, rotateHeading } from "./protocol";

describe("keys relative to the view", () => {
  it("W is forward, S turns around, A and D step sideways, Q and E half-turn", () => {
    expect(actionForKey("KeyW", "N", false)).toBe("N");
    expect(actionForKey("ArrowUp", "SE", false)).toBe("SE");
    expect(actionForKey("KeyS", "N", false)).toBe("S");
    expect(actionForKey("KeyA", "N", false)).toBe("W");
    expect(actionForKey("KeyD", "N", false)).toBe("E");
    expect(actionForKey("KeyQ", "E", false)).toBe("NE");
    expect(actionForKey("KeyE", "E", false)).toBe("SE");
    expect(actionForKey("KeyZ", "E", false)).toBe("NW");
    expect(actionForKey("KeyC", "E", false)).toBe("SW");
  });
  it("space stays, other keys do nothing", () => {
    expect(actionForKey("Space", "W", false)).toBe("stay");
    expect(actionForKey("KeyP", "W", false)).toBeNull();
  });
});

describe("compass keys", () => {
  it("are the same whatever the heading", () => {
    for (const h of ["E", "N", "SW"] as const) {
      expect(actionForKey("KeyW", h, true)).toBe("N");
      expect(actionForKey("KeyD", h, true)).toBe("E");
      expect(actionForKey("KeyZ", h, true)).toBe("SW");
    }
  });
});

describe("the stick", () => {
  it("rests in the dead zone", () => {
    expect(actionForStick(0.2, -0.3, "N", false)).toBeNull();
  });
  it("up is forward, right is a step to the right", () => {
    expect(actionForStick(0, -1, "W", false)).toBe("W");
    expect(actionForStick(1, 0, "W", false)).toBe("N");
    expect(actionForStick(0.7, -0.7, "N", true)).toBe("NE");
  });
});

describe("headings", () => {
  it("turn counter-clockwise and map to grid offsets with rows growing downwards", () => {
    expect(rotateHeading("E", 2)).toBe("N");
    expect(rotateHeading("E", -1)).toBe("SE");
    expect(rotateHeading("SE", 1)).toBe("E");
    expect(headingOffset("N")).toEqual([-1, 0]);
    expect(headingOffset("SW")).toEqual([1, -1]);
    expect(headingOffset("E")).toEqual([0, 1]);
  });
});
