import { describe, expect, it } from "vitest";
import { timingRows } from "./timings_panel";
import { inspect, plan } from "./fixture";

describe("the planner's rows", () => {
  it("tells the decision against the game's mean and maximum, and marks overruns", () => {
    const timings = [{ step: 1, ms: 1, overrun: false }, { step: 2, ms: 5, overrun: true }];
    const rows = timingRows(inspect(2, { planning_ms: 5, seeker_action: "E", plan: plan() }), timings);
    expect(rows).toEqual([
      ["mode", "plan"],
      ["decision", "5.00 ms"],
      ["mean / max", "3.00 / 5.00 ms"],
      ["nodes expanded", "12"],
      ["overruns", "1", "overrun"],
      ["action", "E"],
      ["plan", 'E for "b", cost 1.50'],
      ["queue", "E"],
    ]);
  });

  it("shows dashes where there is no decision or plan yet", () => {
    const rows = timingRows(inspect(0, { mode: "start", planning_ms: 0 }), []);
    expect(rows.filter(([, v]) => v === "-").map(([k]) => k)).toEqual(["mean / max", "nodes expanded", "action", "plan", "queue"]);
    expect(rows[4]).toEqual(["overruns", "0", undefined]);
  });
});
