import { describe, expect, it } from "vitest";
import { emptyRoom, isReady, recordInspect, recordWelcome, restartHistory } from "./state";
import { inspect, plan, welcome } from "./fixture";

describe("the inspector's room state", () => {
  it("is ready to draw once welcomed", () => {
    const s = emptyRoom();
    expect(isReady(s)).toBe(false);
    recordWelcome(s, welcome());
    expect(isReady(s)).toBe(true);
    expect(s.grid?.rows).toBe(3);
  });

  it("keeps one belief sample and one timing per step, and no timing for the start", () => {
    const s = emptyRoom();
    recordInspect(s, inspect(0, { mode: "start" }));
    recordInspect(s, inspect(1, { planning_ms: 3 }));
    recordInspect(s, inspect(1, { status: "paused", planning_ms: 3 })); // the pause reports step 1 again
    recordInspect(s, inspect(2, { planning_ms: 9, overrun: true }));
    expect(s.history.map((h) => h.step)).toEqual([0, 1, 2]);
    expect(s.history[0].p).toEqual([0.25, 0.75]);
    expect(s.timings).toEqual([{ step: 1, ms: 3, overrun: false }, { step: 2, ms: 9, overrun: true }]);
    expect(s.latest?.status).toBe("running");
  });

  it("keeps the latest plan and its step while the seeker follows its queue", () => {
    const s = emptyRoom();
    const p = plan();
    recordInspect(s, inspect(4, { plan: p }));
    recordInspect(s, inspect(5, { mode: "queue" }));
    expect(s.lastPlan).toEqual({ step: 4, plan: p });
    expect(s.latest?.step).toBe(5);
  });

  it("starts the histories afresh for another room, and only them", () => {
    const s = emptyRoom();
    recordWelcome(s, welcome());
    recordInspect(s, inspect(1, { plan: plan() }));
    restartHistory(s);
    expect(s.history).toEqual([]);
    expect(s.timings).toEqual([]);
    expect(s.latest?.step).toBe(1);
    expect(s.lastPlan?.step).toBe(1);
  });
});
