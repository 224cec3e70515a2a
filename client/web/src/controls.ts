// From keys and gamepad to the game's 9 actions. By default the moves are relative to where the
// hider looks (the first-person view): forward, half left/right, sideways, back. In compass mode
// they are absolute (up is north on the top-down plan). The mover turns to face the way it moves
// (docs/game.md), so "back" turns the hider around.

import { HEADINGS, rotateHeading } from "./protocol";
import type { Action, Heading } from "./protocol";

// Eighths of a turn counter-clockwise from the view direction, per key.
const RELATIVE_KEYS: Record<string, number> = {
  KeyW: 0,
  ArrowUp: 0,
  KeyQ: 1,
  KeyE: -1,
  KeyA: 2,
  ArrowLeft: 2,
  KeyD: -2,
  ArrowRight: -2,
  KeyZ: 3,
  KeyC: -3,
  KeyS: 4,
  ArrowDown: 4,
};

const COMPASS_KEYS: Record<string, Heading> = {
  KeyW: "N",
  ArrowUp: "N",
  KeyQ: "NW",
  KeyE: "NE",
  KeyA: "W",
  ArrowLeft: "W",
  KeyD: "E",
  ArrowRight: "E",
  KeyZ: "SW",
  KeyC: "SE",
  KeyS: "S",
  ArrowDown: "S",
};

const STAY_KEYS = new Set(["Space", "KeyX", "Numpad5"]);

export function actionForKey(code: string, heading: Heading, compass: boolean): Action | null {
  if (STAY_KEYS.has(code)) return "stay";
  if (compass) return COMPASS_KEYS[code] ?? null;
  const turn = RELATIVE_KEYS[code];
  return turn === undefined ? null : rotateHeading(heading, turn);
}

// A stick or d-pad direction (x right, y down, as the Gamepad API gives them) as an action, or
// null while it rests in the dead zone. Up is forward (relative) or north (compass).
export function actionForStick(x: number, y: number, heading: Heading, compass: boolean): Action | null {
  if (Math.hypot(x, y) < 0.6) return null;
  const degrees = (Math.atan2(-y, x) * 180) / Math.PI; // counter-clockwise from the stick's right
  const eighths = Math.round(degrees / 45);
  if (compass) return HEADINGS[((eighths % 8) + 8) % 8];
  return rotateHeading(heading, eighths - 2); // the stick's up (2 eighths) is forward
}

export interface PadReading {
  action: Action | null;
}

// Reads the first connected gamepad in the standard mapping: the left stick or the d-pad for a
// move, the bottom face button (cross / A) for stay.
export function readGamepad(heading: Heading, compass: boolean): PadReading {
  const pads = typeof navigator.getGamepads === "function" ? navigator.getGamepads() : [];
  for (const pad of pads) {
    if (!pad || !pad.connected) continue;
    if (pad.buttons[0]?.pressed) return { action: "stay" };
    const b = (i: number) => (pad.buttons[i]?.pressed ? 1 : 0);
    const dx = b(15) - b(14);
    const dy = b(13) - b(12);
    if (dx !== 0 || dy !== 0) return { action: actionForStick(dx, dy, heading, compass) };
    return { action: actionForStick(pad.axes[0] ?? 0, pad.axes[1] ?? 0, heading, compass) };
  }
  return { action: null };
}

// How a held key or stick repeats. The press plays one step at once; held past the delay it plays
// another, then one each interval: 5 steps a second at most, the pace of the fastest timed room,
// and never more than one a step (the page sends one action per step). A tap of any length under
// the delay is one step. The move is fixed at the press: a relative key held across a turn keeps
// the direction it meant when it went down (holding D walks east, not round a square), and the
// operating system's own key repeat is ignored.
export const KEY_REPEAT_DELAY_MS = 300;
export const KEY_REPEAT_INTERVAL_MS = 200;

export class HeldMove {
  private source: string | null = null;
  private action: Action | null = null;
  private nextAt = 0;

  // A key goes down, or the stick leaves its rest or changes direction: the action to send now.
  press(source: string, action: Action, now: number): Action {
    this.source = source;
    this.action = action;
    this.nextAt = now + KEY_REPEAT_DELAY_MS;
    return action;
  }

  // The key (or, without a source, whatever is held) comes up.
  release(source?: string): void {
    if (source !== undefined && source !== this.source) return;
    this.source = null;
    this.action = null;
  }

  held(): string | null {
    return this.source;
  }

  // The repeat due at `now`, if any; call repeated() once it has been sent.
  due(now: number): Action | null {
    return this.action && now >= this.nextAt ? this.action : null;
  }

  repeated(now: number): void {
    this.nextAt = now + KEY_REPEAT_INTERVAL_MS;
  }
}
