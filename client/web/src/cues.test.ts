import { describe, expect, it } from "vitest";
import { endCue, momentOf, stateCues } from "./cues";
import type { Moment } from "./cues";
import type { Pose, State } from "./protocol";

const state = (hider: Pose, seeker?: Pose): State => ({
  type: "state", step: 1, step_limit: 50, status: "running", hider, view: [], ...(seeker ? { seeker } : {}),
});
const at = (row: number, col: number): Pose => ({ row, col, heading: "N" });
const m = (seen: boolean, atSpot = false, caught = false): Moment => ({ seen, atSpot, caught });

describe("the play page's cues", () => {
  it("reads the moment from a state: the robot in view, the hider on its spot, the two on one cell", () => {
    expect(momentOf(state(at(2, 2)), [2, 2])).toEqual(m(false, true));
    expect(momentOf(state(at(2, 2), at(4, 4)), [1, 1])).toEqual(m(true, false));
    expect(momentOf(state(at(2, 2), at(2, 2)))).toEqual(m(true, false, true));
  });

  it("sounds robot_seen when the robot comes into view, not while it stays", () => {
    expect(stateCues(m(false), m(true))).toEqual(["robot_seen"]);
    expect(stateCues(m(true), m(true))).toEqual([]);
    expect(stateCues(m(true), m(false))).toEqual([]);
    expect(stateCues(null, m(true))).toEqual(["robot_seen"]); // in view on the first frame
  });

  it("sounds spot_reached on arriving at the spot, not on joining there", () => {
    expect(stateCues(m(false), m(false, true))).toEqual(["spot_reached"]);
    expect(stateCues(m(false, true), m(false, true))).toEqual([]);
    expect(stateCues(null, m(false, true))).toEqual([]);
  });

  it("leaves a catch to the end's caught cue, not robot_seen as well", () => {
    expect(stateCues(m(false), m(true, false, true))).toEqual([]);
    expect(endCue({ type: "end", outcome: "caught", step: 9 })).toBe("caught");
    expect(endCue({ type: "end", outcome: "escaped", step: 50 })).toBeNull();
  });
});
