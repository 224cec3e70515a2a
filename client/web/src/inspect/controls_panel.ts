// The header bar: which room this is (and, once welcomed, its map, seeker and the hider's asked
// strategy), the step and status or why the connection is down, the outcome, and the inspector's
// `control` commands: pause after the step in progress, a single step while paused, resume.

import type { End, Inspect, Welcome } from "../protocol";
import { $ } from "./panel";

export type Command = "pause" | "step" | "resume";

const BUTTONS = ["btn-pause", "btn-step", "btn-resume"];

export function bindControls(send: (command: Command) => void): void {
  $("btn-pause").addEventListener("click", () => send("pause"));
  $("btn-step").addEventListener("click", () => send("step"));
  $("btn-resume").addEventListener("click", () => send("resume"));
}

export function showRoomCode(room: string): void {
  $("room-label").textContent = `Inspector · room ${room}`;
}

export function showRoom(w: Welcome): void {
  $("room-label").textContent =
    `Inspector · room ${w.room} · ${w.map.name} · seeker ${w.method ?? "?"} · ` +
    `hider asked to follow "${w.hider_strategy ?? "?"}"`;
}

export function showStatus(text: string): void {
  $("step-label").textContent = text;
}

// Only the commands that apply in the room's status are enabled: the server ignores the others.
export function showStep(m: Inspect): void {
  showStatus(`step ${m.step} / ${m.step_limit} · ${m.status}`);
  $<HTMLButtonElement>("btn-pause").disabled = m.status !== "running";
  $<HTMLButtonElement>("btn-step").disabled = m.status !== "paused";
  $<HTMLButtonElement>("btn-resume").disabled = m.status !== "paused";
}

// The outcome is also on the body, for whoever drives the page (the browser tests).
export function showEnd(e: End): void {
  showStatus(`ended at step ${e.step}: ${e.outcome}`);
  for (const id of BUTTONS) $<HTMLButtonElement>(id).disabled = true;
  document.body.dataset.outcome = e.outcome;
}
