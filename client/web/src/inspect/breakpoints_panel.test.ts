import { describe, expect, it } from "vitest";
import { DEFAULT_FORM, breakText, breakpointText, breakpointsText, buildBreakpoints, formFromSet } from "./breakpoints_panel";
import * as F from "./debugger_fixture";

const all = { ...DEFAULT_FORM, cdp_changed_action: true, entropy_below: true, sees_hider_on_cdp: true, over_budget: true, catch_missed: true };

describe("the breakpoints' message", () => {
  it("is empty with nothing ticked: the room's set cleared", () => {
    expect(buildBreakpoints(DEFAULT_FORM)).toEqual([]);
  });

  it("holds every ticked condition in the protocol's order, with its threshold", () => {
    expect(buildBreakpoints(all)).toEqual(F.breakpointsEcho().set);
    expect(buildBreakpoints({ ...DEFAULT_FORM, over_budget: true, ms: "7.5" })).toEqual([{ when: "over_budget", ms: 7.5 }]);
  });

  it("refuses a threshold that is not a number above 0, only when its condition is ticked", () => {
    expect(buildBreakpoints({ ...DEFAULT_FORM, entropy_below: true, nats: "" })).toBe('the entropy\'s threshold (nats) must be a number above 0, not ""');
    expect(buildBreakpoints({ ...DEFAULT_FORM, over_budget: true, ms: "-3" })).toBe('the decision\'s budget (ms) must be a number above 0, not "-3"');
    expect(buildBreakpoints({ ...DEFAULT_FORM, nats: "nonsense", catch_missed: true })).toEqual([{ when: "catch_missed" }]);
  });

  it("fills the form from the server's set, and back to the same set", () => {
    const set = [{ when: "entropy_below" as const, nats: 0.25 }];
    const form = formFromSet(set);
    expect(form).toEqual({ ...DEFAULT_FORM, entropy_below: true, nats: "0.25" });
    expect(buildBreakpoints(form)).toEqual(set);
    expect(buildBreakpoints(formFromSet(F.breakpointsEcho().set))).toEqual(F.breakpointsEcho().set);
    expect(formFromSet([], { ...all, ms: "9" })).toEqual({ ...DEFAULT_FORM, ms: "9" });
  });
});

describe("the breakpoints' words", () => {
  it("says the room's set", () => {
    expect(breakpointsText(null)).toMatch(/not known yet/);
    expect(breakpointsText([])).toBe("the room's breakpoints: none");
    expect(breakpointsText([{ when: "entropy_below", nats: 0.5 }, { when: "over_budget", ms: 20 }])).toBe(
      "the room pauses when the belief's entropy falls below 0.5 nats; or a decision takes over 20 ms",
    );
    expect(F.breakpointsEcho().set.map(breakpointText)).toHaveLength(5);
  });

  it("says why the room paused", () => {
    expect(breakText(F.breakMessage())).toBe("Paused by a breakpoint after step 14: the belief's entropy fell to 0.41 nats, below 0.5");
  });
});
