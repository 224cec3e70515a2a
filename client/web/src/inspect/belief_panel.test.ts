import { describe, expect, it } from "vitest";
import { historyLegend, historySpan, stepTicks } from "./belief_panel";
import { inspect, roomAfter } from "./fixture";
import { colourOf } from "./panel";

const samples = (last: number) => [{ step: 0, p: [1] }, { step: last, p: [1] }];

describe("the belief history's span", () => {
  it("is the game so far and 5 steps, from 10 steps up to the step limit", () => {
    expect(historySpan([], 100)).toBe(10);
    expect(historySpan(samples(3), 100)).toBe(10);
    expect(historySpan(samples(19), 100)).toBe(24);
    expect(historySpan(samples(98), 100)).toBe(100);
  });
});

describe("the belief history's step axis", () => {
  it("marks round steps from 0, at most 10 intervals to the span", () => {
    expect(stepTicks(10)).toEqual([0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]);
    expect(stepTicks(24)).toEqual([0, 5, 10, 15, 20]);
    expect(stepTicks(100)).toEqual([0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100]);
    expect(stepTicks(240)).toEqual([0, 25, 50, 75, 100, 125, 150, 175, 200, 225]);
    expect(stepTicks(20000).length).toBeLessThanOrEqual(11);
  });
});

describe("the belief history's key", () => {
  it("names each line in its bar's colour and marks the strategy the hider was asked to follow", () => {
    expect(historyLegend(roomAfter(inspect(1)))).toEqual([
      { strategy: "a", colour: colourOf(0), asked: false },
      { strategy: "b", colour: colourOf(1), asked: true },
    ]);
  });
});
