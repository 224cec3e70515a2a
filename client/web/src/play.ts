// The hider's page (and a spectator's, who sees exactly what the hider sees): the first-person
// view, the step and its timer, the keyboard and gamepad, the top-down plan when the room shows
// it with its key, the end screen, and the cues (the robot in sight, the spot reached, a catch: a
// banner and, unless switched off, a sound). Everything drawn comes from the server's `state`
// messages; this page never learns more than the hider may know. Its look is the style's
// (assets/style.json).

import "./style.css";
import { Connection, param } from "./connection";
import { GridModel, FLOOR } from "./grid";
import { renderFirstPerson } from "./first_person";
import { drawMap, legendEntries, renderLegend } from "./map_view";
import type { Agent } from "./map_view";
import { endCue, momentOf, stateCues } from "./cues";
import type { Cue, Moment } from "./cues";
import { SoundPlayer } from "./sound";
import { style } from "./style";
import { HeldMove, actionForKey, readGamepad } from "./controls";
import { instructionsFor } from "./instructions";
import { playStudyMode } from "./study_flow";
import type { Action, CellRC, End, Outcome, Role, ServerMessage, State, Welcome } from "./protocol";

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const view = $<HTMLCanvasElement>("view");
const plan = $<HTMLCanvasElement>("plan");

const room = (param("room") ?? "").toUpperCase();
const role: Role = param("role") === "spectator" ? "spectator" : "hider";
// A study's trial (?study=1, from the study page's gate): the way out is back to the study page,
// and the lobby, the researcher's page, is not offered.
const study = playStudyMode(new URLSearchParams(location.search));
if (study) {
  $("home-link").hidden = true;
  const back = $<HTMLAnchorElement>("end-link");
  back.href = study.continueUrl;
  back.textContent = "Continue";
}

let welcome: Welcome | null = null;
let grid: GridModel | null = null;
let state: State | null = null;
let target: CellRC | undefined;
let spotName = ""; // the target's place, "behind desk"
let moment: Moment | null = null; // the latest state's cues, to tell what changed
let outcome: Outcome | null = null;
let sentForStep = -1; // lock-step: one action per step
let lastSent: Action | null = null;
let stateArrived = 0; // performance.now() of the latest state, for the step timer
let stateShown = 0; // performance.now() once the latest state was drawn: logged with the input
let ended = false;

const say = (text: string) => ($("message").textContent = text);
// The hider's word for itself on the plan and its key: "you", or "hider" to a spectator.
const hiderName = () => (role === "spectator" ? "hider" : style().agents.hider.name);

// The style's colours for what the stylesheet draws (the end's outcome, the banners).
function applyStyleColours(): void {
  const s = style();
  const root = document.documentElement.style;
  root.setProperty("--hider", s.agents.hider.colour);
  root.setProperty("--seeker", s.agents.seeker.colour);
  root.setProperty("--spot", s.marks.target_spot);
  root.setProperty("--caught", s.marks.caught);
  root.setProperty("--escaped", s.marks.escaped);
}
applyStyleColours();

const sound = new SoundPlayer(storageOrNull());
const soundBox = $<HTMLInputElement>("sound");
soundBox.checked = sound.enabled;
soundBox.addEventListener("change", () => {
  sound.setEnabled(soundBox.checked);
  soundBox.blur(); // the keys are the game's again (Space would tick the box)
});

function storageOrNull(): Storage | null {
  try {
    return window.localStorage;
  } catch {
    return null; // storage blocked: the box still works for this page
  }
}

// A cue as it happens; the page's data attributes list them for whoever drives the page (a test).
function cue(c: Cue): void {
  view.dataset.cues = [view.dataset.cues, c].filter(Boolean).join(" ");
  if (sound.play(c)) view.dataset.soundsPlayed = String(Number(view.dataset.soundsPlayed ?? 0) + 1);
}

const conn = new Connection({
  role,
  room,
  onMessage: handle,
  onClose: (reason) => say(reason),
});

function handle(msg: ServerMessage): void {
  switch (msg.type) {
    case "welcome":
      onWelcome(msg);
      break;
    case "state":
      onState(msg);
      break;
    case "end":
      onEnd(msg);
      break;
    case "error":
      // For whoever drives the page (a test, an accessibility tool): the latest refusal.
      view.dataset.errors = String(Number(view.dataset.errors ?? 0) + 1);
      view.dataset.lastError = msg.code;
      if (msg.code === "illegal_move") sentForStep = -1; // let the participant try another move
      say(msg.code === "illegal_move" ? "You cannot move there." : msg.message);
      if (msg.code === "unknown_room" || msg.code === "role_taken" || msg.code === "game_over") {
        view.dataset.status = msg.code;
        refused(msg.code);
      }
      // In a study the game may be gone (the server restarted, the trial was ended): the way on
      // is the study page, which starts the trial again or goes to the next one.
      if (study && (msg.code === "unknown_room" || msg.code === "game_over")) showGone();
      break;
    default:
      break;
  }
}

// A join the server refused: the page says what happened in its header and message instead of
// staying on "connecting..." over a black view.
function refused(code: "unknown_room" | "role_taken" | "game_over"): void {
  const title = { unknown_room: "No such game", role_taken: "Someone is already playing", game_over: "The game is over" }[code];
  const text = {
    unknown_room: `There is no game with the code ${room}: it may have ended a while ago, or the code is mistyped.`,
    role_taken:
      role === "hider"
        ? "This game already has its hider. If that was you in another tab or window, close this one and go on there."
        : "The game could not be joined.",
    game_over: "This game has ended.",
  }[code];
  $("step-label").textContent = title;
  say(text);
  // Over the view, where the person looks, with the page's way out (the lobby, or the study).
  $("end").hidden = false;
  $("end").className = "refused";
  $("end-title").textContent = title;
  $("end-text").textContent = text;
  $("instructions").hidden = true;
}

function onWelcome(w: Welcome): void {
  welcome = w;
  grid = new GridModel(w.map);
  $("room-label").textContent = `Room ${w.room} · ${w.map.name}${role === "spectator" ? " · watching" : ""}`;
  const spot = w.map.hiding_spots?.find((s) => s.name === w.your_strategy);
  target = spot?.cell;
  // Only the hider is told its spot (a spectator's welcome has no your_strategy): the spot's cues
  // are the hider's.
  spotName = spot ? spot.name.replace(/-/g, " ") : "";
  // A spectator watches the hider's view; the instruction to the hider is not theirs.
  $("instructions").textContent =
    role === "spectator"
      ? "You are watching the hider: you see what the hider sees, and the robot only when the hider does."
      : w.your_strategy
        ? instructionsFor(w.your_strategy, spot)
        : "Stay out of the robot's sight.";
  plan.hidden = !w.show_map;
  $("plan-legend").hidden = !w.show_map;
  if (w.show_map) {
    const names = { hiderName: hiderName(), seekerName: style().agents.seeker.name };
    const spotText = spotName ? `your hiding spot: ${spotName}` : undefined;
    renderLegend($("plan-legend"), legendEntries(grid, { spotName: spotText, ...names }));
  }
  $("timer").hidden = w.step_period_ms <= 0;
  view.dataset.status = w.status;
  say(w.status === "waiting" ? "Waiting for the game to start..." : "");
}

function onState(s: State): void {
  if (!grid || !welcome) return;
  state = s;
  stateArrived = performance.now();
  for (const [r, c] of s.view) grid.learn(r, c, FLOOR);
  for (const [r, c, sym] of s.blocked_in_view ?? []) grid.learn(r, c, sym);
  $("step-label").textContent = `step ${s.step} / ${s.step_limit}`;
  $("heading-label").textContent = role === "spectator" ? `The hider faces ${s.hider.heading}.` : `You face ${s.hider.heading}.`;
  $("seeker-alert").hidden = !s.seeker;
  const now = momentOf(s, target);
  for (const c of stateCues(moment, now)) cue(c);
  moment = now;
  $("spot-banner").hidden = !now.atSpot;
  view.dataset.step = String(s.step);
  view.dataset.seekerVisible = String(Boolean(s.seeker));
  view.dataset.atSpot = String(now.atSpot);
  view.dataset.status = s.status;
  if (s.status === "paused") say("The researcher paused the game.");
  else if (s.status === "hider_away") say("The hider's connection dropped; the game waits for them.");
  else if (s.step === 0 && welcome.step_period_ms > 0)
    say(role === "hider" ? "The clock starts with your first move." : "The game starts with the hider's first move.");
  else say("");
  draw();
  stateShown = performance.now();
}

function onEnd(e: End): void {
  ended = true;
  outcome = e.outcome;
  const c = endCue(e);
  if (c) cue(c);
  const box = $("end");
  box.hidden = false;
  box.className = e.outcome;
  const you = role === "hider" ? "You were" : "The hider was";
  $("end-title").textContent =
    e.outcome === "caught" ? `Caught at step ${e.step}` : e.outcome === "escaped" ? "Escaped!" : "Game abandoned";
  $("end-text").textContent =
    e.outcome === "caught"
      ? `${you} caught by the robot after ${e.step} steps.`
      : e.outcome === "escaped"
        ? `${you} not caught in ${e.step} steps.`
        : "The hider left and did not come back in time.";
  view.dataset.status = "ended";
  view.dataset.outcome = e.outcome;
  $("timer").hidden = true;
  $("spot-banner").hidden = true;
  $("seeker-alert").hidden = true;
  draw(); // a catch: the robot close up under the overlay
}

function showGone(): void {
  ended = true;
  $("end").hidden = false;
  $("end-title").textContent = "This game is no longer running";
  $("end-text").textContent = "Press Continue to go on with the study.";
  $("timer").hidden = true;
}

function draw(): void {
  if (!grid || !welcome || !state) return;
  const t0 = performance.now();
  const targetLabel = spotName ? `your spot: ${spotName}` : undefined;
  const caught = outcome === "caught";
  const drawn = renderFirstPerson(view, { grid, fov: welcome.map.field_of_view, state, target, targetLabel, caught });
  view.dataset.blocked = String(drawn.blocked); // facing a wall: the left and right hints show
  // How long the view took to draw, for the render benchmark (bench/render_bench.mjs).
  view.dataset.renderMs = (performance.now() - t0).toFixed(3);
  if (welcome.show_map) {
    const { hider, seeker } = style().agents;
    const agents: Agent[] = [
      { pose: state.hider, colour: hider.colour, label: hiderName(), role: "hider", coneCells: state.view },
      ...(state.seeker ? [{ pose: state.seeker, colour: seeker.colour, label: seeker.name, role: "seeker" as const }] : []),
    ];
    drawMap(plan, { grid, agents, target, targetName: spotName || undefined, labels: true });
  }
}

// True when the action was sent. `pressedAt` is the key's or stick's time (performance.now()).
function send(action: Action | null, pressedAt: number = performance.now()): boolean {
  if (!action || !state || !welcome || ended || role !== "hider") return false;
  if (state.status !== "running") return false;
  const lockStep = welcome.step_period_ms <= 0;
  // Lock-step: the first action for a step is the one played. Timed: the latest one counts, so a
  // change of mind within the period is sent.
  if (lockStep && sentForStep === state.step) return false;
  if (!lockStep && sentForStep === state.step && lastSent === action) return false;
  // The two times go to the session's log, for the study's reaction times (docs/study.md).
  conn.send({
    type: "action",
    step: state.step,
    action,
    shown_ms: Math.round(stateShown * 10) / 10,
    pressed_ms: Math.round(pressedAt * 10) / 10,
  });
  sentForStep = state.step;
  lastSent = action;
  view.dataset.actionsSent = String(Number(view.dataset.actionsSent ?? 0) + 1);
  return true;
}

const compass = $<HTMLInputElement>("compass");
// The key or stick held, and its repeats (controls.ts: one tap one step).
const held = new HeldMove();
let padDirection: Action | null = null; // the stick's own direction, as if the hider faced north

window.addEventListener("keydown", (ev) => {
  if (!state) return;
  const action = actionForKey(ev.code, state.hider.heading, compass.checked);
  if (!action) return;
  ev.preventDefault();
  if (ev.repeat) return; // the system's key repeat: HeldMove repeats at its own pace
  // ev.timeStamp is on performance.now()'s clock: the moment of the press, not of this handler.
  send(held.press(ev.code, action, performance.now()), ev.timeStamp);
});
window.addEventListener("keyup", (ev) => held.release(ev.code));
window.addEventListener("blur", () => held.release());

// The gamepad is polled once a frame, and a held key's or stick's repeats sent; the step timer is
// drawn there too.
function frame(): void {
  if (state && !ended) {
    const now = performance.now();
    // The stick moving to a new direction is a press, back to its rest a release; a turn of the
    // hider while it is held is not (the move stays the one it meant when pressed).
    const direction = readGamepad("N", compass.checked).action;
    if (direction !== padDirection) {
      padDirection = direction;
      const action = readGamepad(state.hider.heading, compass.checked).action;
      if (action) send(held.press("pad", action, now));
      else held.release("pad");
    }
    const repeat = held.due(now);
    if (repeat && send(repeat)) held.repeated(now);
    // A timed game waits for the hider's first move (docs/protocol.md): no clock runs before it.
    if (welcome && welcome.step_period_ms > 0 && state.status === "running" && state.step > 0) {
      const f = Math.min(1, (performance.now() - stateArrived) / welcome.step_period_ms);
      $("timer-fill").style.width = `${(100 * f).toFixed(1)}%`;
    }
  }
  requestAnimationFrame(frame);
}

// A spectator has no keys to press.
if (role === "spectator") (document.querySelector(".keys") as HTMLElement).hidden = true;

if (!room) {
  say("No room given: make or join one in the lobby.");
  $("step-label").textContent = "No game";
  view.dataset.status = "no_room";
} else {
  conn.open();
  requestAnimationFrame(frame);
}

// The canvases' text is in the page's font (style.css's @font-face): drawn again once it is in.
document.fonts?.ready.then(draw).catch(() => undefined);
for (const weight of ["normal", "bold"])
  document.fonts?.load(`${weight} 16px "DejaVu Sans"`).then(draw).catch(() => undefined);
