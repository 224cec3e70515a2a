// The play page's cues: the moments a participant is told of by a sound (assets/sounds/, named by
// style.json's "sounds") and by the page's banners. Decided here without a page, so that a test
// can say which state changes make which sound.

import type { CellRC, End, State } from "./protocol";

export type Cue = "robot_seen" | "caught" | "spot_reached";

export interface Moment {
  seen: boolean; // the robot is in the hider's view
  atSpot: boolean; // the hider is on the hiding spot it was asked to reach
  caught: boolean; // the robot is on the hider's cell
}

export function momentOf(s: State, target?: CellRC): Moment {
  const { hider, seeker } = s;
  return {
    seen: Boolean(seeker),
    atSpot: Boolean(target && target[0] === hider.row && target[1] === hider.col),
    caught: Boolean(seeker && seeker.row === hider.row && seeker.col === hider.col),
  };
}

// The cues of a new state after `prev` (null: the page's first state). The robot coming into
// view is the robot_seen cue; a robot that comes into view by landing on the hider is the catch,
// whose sound comes with the end message (endCue), not two sounds at once. Arriving at the spot
// is spot_reached; a page that joins with the hider already there was not there to arrive.
export function stateCues(prev: Moment | null, next: Moment): Cue[] {
  const cues: Cue[] = [];
  if (next.seen && !next.caught && !prev?.seen) cues.push("robot_seen");
  if (prev && next.atSpot && !prev.atSpot) cues.push("spot_reached");
  return cues;
}

export function endCue(e: End): Cue | null {
  return e.outcome === "caught" ? "caught" : null;
}
