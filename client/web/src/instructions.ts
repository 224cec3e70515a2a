// The plain instruction a participant is given: the paper's participants followed a given
// strategy, i.e. went to a given hiding spot. Spot names read like "behind-cabinet"; with the
// layout shown, the spot's object is named too.

import type { HidingSpot } from "./protocol";

export function instructionsFor(strategy: string, spot?: HidingSpot): string {
  const place = strategy.replace(/-/g, " ");
  const by = spot && !place.includes(spot.object.replace(/-/g, " ")) ? ` (by the ${spot.object.replace(/-/g, " ")})` : "";
  return `Reach the hiding spot "${place}"${by} without being caught by the robot. You see only what is in front of you; so does the robot.`;
}
