import { describe, expect, it } from "vitest";
import { HeldMove, KEY_REPEAT_DELAY_MS, KEY_REPEAT_INTERVAL_MS, actionForKey, actionForStick } from "./controls";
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

describe("a held key or stick", () => {
  it("plays one step for a tap of any length under the repeat delay", () => {
    const held = new HeldMove();
    expect(held.press("KeyW", "N", 1000)).toBe("N");
    expect(held.due(1020)).toBeNull(); // a 20 ms tap
    expect(held.due(1150)).toBeNull(); // a 150 ms one
    held.release("KeyW");
    expect(held.due(1000 + KEY_REPEAT_DELAY_MS)).toBeNull();
  });
  it("repeats after the delay, then once an interval, at the move of the press", () => {
    const held = new HeldMove();
    held.press("KeyD", "E", 0); // D while facing north: east
    expect(held.due(KEY_REPEAT_DELAY_MS - 1)).toBeNull();
    expect(held.due(KEY_REPEAT_DELAY_MS)).toBe("E"); // still east though the hider now faces east
    held.repeated(KEY_REPEAT_DELAY_MS);
    expect(held.due(KEY_REPEAT_DELAY_MS + KEY_REPEAT_INTERVAL_MS - 1)).toBeNull();
    expect(held.due(KEY_REPEAT_DELAY_MS + KEY_REPEAT_INTERVAL_MS)).toBe("E");
  });
  it("waits while a repeat is not taken (the step has not moved on)", () => {
    const held = new HeldMove();
    held.press("KeyW", "N", 0);
    expect(held.due(400)).toBe("N");
    expect(held.due(900)).toBe("N"); // not sent yet: still due
  });
  it("lets go only of the key that is held; a new press replaces the old", () => {
    const held = new HeldMove();
    held.press("KeyW", "N", 0);
    held.press("KeyA", "W", 100);
    held.release("KeyW");
    expect(held.held()).toBe("KeyA");
    expect(held.due(100 + KEY_REPEAT_DELAY_MS)).toBe("W");
    held.release();
    expect(held.held()).toBeNull();
    expect(held.due(10000)).toBeNull();
  });
});
