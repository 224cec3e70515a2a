import { describe, expect, it } from "vitest";
import { historySpan } from "./belief_panel";

const samples = (last: number) => [{ step: 0, p: [1] }, { step: last, p: [1] }];

describe("the belief history's span", () => {
  it("is the game so far and 5 steps, from 10 steps up to the step limit", () => {
    expect(historySpan([], 100)).toBe(10);
    expect(historySpan(samples(3), 100)).toBe(10);
    expect(historySpan(samples(19), 100)).toBe(24);
    expect(historySpan(samples(98), 100)).toBe(100);
  });
});
