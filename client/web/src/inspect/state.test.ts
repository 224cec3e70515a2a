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

  it("seeds the belief's history and the timings from a late inspector's welcome", () => {
    const s = emptyRoom();
    recordWelcome(s, welcome({ history: [
      { step: 0, belief: [0.5, 0.5], planning_ms: 0, mode: "start", overrun: false },
      { step: 1, belief: [0.4, 0.6], planning_ms: 3, mode: "plan", overrun: false },
      { step: 2, belief: [0.25, 0.75], planning_ms: 9, mode: "queue", overrun: true },
    ] }));
    expect(s.history).toEqual([{ step: 0, p: [0.5, 0.5] }, { step: 1, p: [0.4, 0.6] }, { step: 2, p: [0.25, 0.75] }]);
    expect(s.timings).toEqual([{ step: 1, ms: 3, overrun: false }, { step: 2, ms: 9, overrun: true }]);
    expect(s.latest).toBeNull(); // the bars wait for the inspect that follows
  });

  it("does not record again a step the welcome's history has, and goes on after it", () => {
    const s = emptyRoom();
    recordWelcome(s, welcome({ history: [
      { step: 0, belief: [0.5, 0.5], planning_ms: 0, mode: "start", overrun: false },
      { step: 1, belief: [0.25, 0.75], planning_ms: 3, mode: "plan", overrun: false },
    ] }));
    recordInspect(s, inspect(1, { planning_ms: 3 })); // the current step, sent on joining
    recordInspect(s, inspect(0, { mode: "start" })); // never sent, and still not recorded twice
    recordInspect(s, inspect(2, { planning_ms: 4 }));
    expect(s.history.map((h) => h.step)).toEqual([0, 1, 2]);
    expect(s.timings.map((t) => t.step)).toEqual([1, 2]);
    expect(s.latest?.step).toBe(2);
  });

  it("takes a reconnect's history over what the page had, and keeps it without one", () => {
    const s = emptyRoom();
    recordWelcome(s, welcome());
    recordInspect(s, inspect(0, { mode: "start" }));
    recordInspect(s, inspect(1)); // then the connection dropped during steps 2 and 3
    const step = (n: number) => ({ step: n, belief: [0.25, 0.75], planning_ms: n, mode: n ? "plan" : "start", overrun: false });
    recordWelcome(s, welcome({ history: [0, 1, 2, 3].map(step) }));
    expect(s.history.map((h) => h.step)).toEqual([0, 1, 2, 3]);
    expect(s.timings.map((t) => t.ms)).toEqual([1, 2, 3]);
    recordWelcome(s, welcome()); // without one (as before the start), nothing is replaced
    expect(s.history.map((h) => h.step)).toEqual([0, 1, 2, 3]);
  });

  it("keeps one timeline mark per step, the start among them, from the history and the inspects", () => {
    const s = emptyRoom();
    recordWelcome(s, welcome({ history: [
      { step: 0, belief: [0.5, 0.5], planning_ms: 0, mode: "start", overrun: false },
      { step: 1, belief: [0.4, 0.6], planning_ms: 3, mode: "plan", overrun: true },
    ] }));
    recordInspect(s, inspect(1, { planning_ms: 3 }));
    recordInspect(s, inspect(2, { mode: "queue", planning_ms: 0.1 }));
    expect(s.steps).toEqual([
      { step: 0, mode: "start", ms: 0, overrun: false }, { step: 1, mode: "plan", ms: 3, overrun: true },
      { step: 2, mode: "queue", ms: 0.1, overrun: false },
    ]);
    restartHistory(s);
    expect(s.steps).toEqual([]);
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
