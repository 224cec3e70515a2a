import { describe, expect, it } from "vitest";
import {
  decisionStepFor, decisionSteps, indexAtOrBefore, markKind, moveForKey, moveSelection, nearestStep, readoutText,
  stepAtFraction, timelineSpan,
} from "./timeline_panel";
import type { StepMark } from "./state";

const mark = (step: number, mode: string, ms = 1, overrun = false): StepMark => ({ step, mode, ms, overrun });
// start, two steps exploring, a decision, its queue, another decision.
const steps = [mark(0, "start"), mark(1, "explore"), mark(2, "explore"), mark(3, "plan", 1.8), mark(4, "queue"), mark(5, "plan", 25, true)];

// A long game: a decision every third step, 1000 steps.
const long = Array.from({ length: 1000 }, (_, s) => mark(s, s === 0 ? "start" : s % 3 === 0 ? "plan" : "queue"));

describe("the timeline's steps", () => {
  it("finds the mark at or before a step", () => {
    expect(indexAtOrBefore(steps, 3)).toBe(3);
    expect(indexAtOrBefore(steps, 99)).toBe(5);
    expect(indexAtOrBefore(steps.slice(2), 1)).toBe(-1);
    expect(indexAtOrBefore(long, 731)).toBe(731);
  });

  it("tells the decision a step plays: its own, or the latest before it", () => {
    expect(decisionStepFor(steps, 3)).toBe(3);
    expect(decisionStepFor(steps, 4)).toBe(3);
    expect(decisionStepFor(steps, 2)).toBeNull();
    expect(decisionStepFor(long, 998)).toBe(996);
    expect(decisionSteps(steps)).toEqual([3, 5]);
  });

  it("snaps to a recorded step", () => {
    const gap = [mark(0, "start"), mark(1, "plan"), mark(7, "plan")]; // a reconnect lost 2 to 6
    expect(nearestStep(gap, 3)).toBe(1);
    expect(nearestStep(gap, 5)).toBe(7);
    expect(nearestStep(gap, -4)).toBe(0);
    expect(nearestStep([], 3)).toBeNull();
  });

  it("spans the game so far with room to spare, within the step limit", () => {
    expect(timelineSpan([], 100)).toBe(10);
    expect(timelineSpan(steps, 100)).toBe(10);
    expect(timelineSpan(long, 1000)).toBe(1001);
    expect(timelineSpan(long.slice(0, 40), 100)).toBe(44);
  });

  it("finds the step under the pointer", () => {
    expect(stepAtFraction(steps, 0.35, 10)).toBe(3);
    expect(stepAtFraction(steps, 0.99, 10)).toBe(5); // past the last step played: the last
    expect(stepAtFraction(steps, -1, 10)).toBe(0);
    expect(stepAtFraction(long, 0.5, 1001)).toBe(500);
  });
});

describe("moving the selection", () => {
  it("steps back and forth from the selected step, or from the latest when live", () => {
    expect(moveSelection(steps, null, "back")).toBe(4);
    expect(moveSelection(steps, 3, "forward")).toBe(4);
    expect(moveSelection(steps, 5, "forward")).toBe(5);
    expect(moveSelection(steps, 0, "back")).toBe(0);
    expect(moveSelection(steps, 2, "first")).toBe(0);
    expect(moveSelection(steps, 2, "last")).toBe(5);
  });

  it("jumps from decision to decision, and stays with none that way", () => {
    expect(moveSelection(steps, null, "previous_decision")).toBe(3);
    expect(moveSelection(steps, 1, "next_decision")).toBe(3);
    expect(moveSelection(steps, 3, "next_decision")).toBe(5);
    expect(moveSelection(steps, 5, "next_decision")).toBe(5);
    expect(moveSelection(steps, 2, "previous_decision")).toBe(2);
    expect(moveSelection(long, 500, "next_decision")).toBe(501);
    expect(moveSelection(long, 501, "previous_decision")).toBe(498);
  });

  it("keeps the selection with no steps", () => {
    expect(moveSelection([], 4, "back")).toBe(4);
  });

  it("reads the keys", () => {
    expect(moveForKey("ArrowLeft", false)).toBe("back");
    expect(moveForKey("ArrowRight", true)).toBe("next_decision");
    expect(moveForKey("ArrowLeft", true)).toBe("previous_decision");
    expect(moveForKey("Home", false)).toBe("first");
    expect(moveForKey("End", false)).toBe("last");
    expect(moveForKey("Escape", false)).toBe("live");
    expect(moveForKey("a", false)).toBeNull();
  });
});

describe("the timeline's words", () => {
  it("marks decisions apart from the other modes", () => {
    expect(["plan", "queue", "explore", "random", "start", "other"].map(markKind)).toEqual(["plan", "queue", "explore", "random", "start", "start"]);
  });

  it("says which step is shown and the decision behind it", () => {
    expect(readoutText(steps, null)).toBe("live · step 5 · plan · decided in 25.00 ms (overrun)");
    expect(readoutText(steps, 3)).toBe("step 3 · plan · decided in 1.80 ms");
    expect(readoutText(steps, 4)).toBe("step 4 · queue · playing the decision of step 3");
    expect(readoutText(steps, 1)).toBe("step 1 · explore · no decision yet");
    expect(readoutText([], null)).toBe("no steps yet");
  });
});
