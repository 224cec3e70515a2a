// The inspector: everything the seeker knows and thinks, live. The map with both agents, their
// cones and the CDP heatmap; the belief over the strategies and its history; the RHP tree with
// the chosen path and each node's costs; the planner's timing; pause and single-step. And the
// planner debugger: a timeline of the game's decisions, any decision's tree opened node by node,
// what-ifs, breakpoints and a decision exported as a case.
// Needs the server's inspector token (?token=, or the form).
//
// This file only wires the connection to the panels (one file each, beside it): each message is
// recorded into the page's RoomState (the game) or DebuggerState (the debugger's questions and
// answers), then the panels are drawn from them.

import "../style.css";
import { Connection, param } from "../connection";
import { isDebuggerReply, readDebuggerReply, WireError } from "../protocol";
import type { Breakpoint, ErrorMessage, ServerMessage } from "../protocol";
import { drawBeliefPanel } from "./belief_panel";
import { bindBreakpoints, drawBreakpointsPanel } from "./breakpoints_panel";
import { bindControls, showEnd, showRoom, showRoomCode, showStatus, showStep } from "./controls_panel";
import {
  acceptError, acceptReply, ask, decisionStep, emptyDebugger, forgetPending, isAsked, isOpenAsked, needsDecision, noteStatus,
  pin, rejectReply, shownTree, startSearch, treeAt,
} from "./debugger";
import type { DebuggerState, Question } from "./debugger";
import { bindDebugger, downloadCase, drawDebuggerPanel } from "./debugger_panel";
import { clickNode, keyPath, parseActionPath } from "./explored_tree";
import { bindLogin, forgetToken, loginFromAddress, showLogin, showPanels } from "./login_panel";
import type { Login } from "./login_panel";
import { bindMapToggles, drawMapPanel } from "./map_panel";
import { emptyRoom, isReady, recordInspect, recordWelcome, restartHistory } from "./state";
import type { Room, RoomState } from "./state";
import { bindTimeline, drawTimelinePanel, indexAtOrBefore } from "./timeline_panel";
import { drawTimingsPanel } from "./timings_panel";
import { bindTreeTools, drawTreePanel, emptyTree, openDepth } from "./tree_panel";
import type { TreeState, TreeView } from "./tree_panel";
import { bindWhatIf, drawWhatIfPanel, seekerLabel } from "./what_if_panel";
import type { WhatIfAsk } from "./what_if_panel";

interface Page {
  room: RoomState;
  tree: TreeState;
  dbg: DebuggerState;
  conn: Connection | null;
  decisionTimer: number | undefined;
}

// While the timeline is scrubbed (dragged, or an arrow key held) the decision is asked for only
// once the selection rests this long: the server takes 20 messages a second from a connection.
const SETTLE_MS = 120;

// What the tree panel shows: the selected decision, or live the latest plan.
function treeView(room: Room, d: DebuggerState): TreeView {
  const step = decisionStep(d, room.steps, room.lastPlan);
  const decision = step === null ? null : (d.decisions.get(step) ?? null);
  const selectedMark = d.selected === null ? null : room.steps[indexAtOrBefore(room.steps, d.selected)];
  return {
    live: d.selected === null, selected: d.selected, selectedMode: selectedMark?.mode ?? null, step,
    tree: step === null ? null : shownTree(d, step, room.lastPlan),
    plan: decision?.plan ?? (room.lastPlan && room.lastPlan.step === step ? room.lastPlan.plan : null),
    decision, asking: step !== null && isAsked(d, (q) => q.type === "decision" && q.step === step), searchStatus: d.searchStatus,
  };
}

function drawDebugger(page: Page, room: Room): void {
  const d = page.dbg;
  drawTimelinePanel(room.steps, room.welcome.step_limit, d.selected);
  const view = treeView(room, d);
  drawTreePanel(room, view, page.tree, { onNode: (key) => onNode(page, key) });
  const step = view.step;
  const asked = (type: Question["type"]) => step !== null && isAsked(d, (q) => q.type === type && "step" in q && q.step === step);
  drawDebuggerPanel(step, view.live, d.error, asked("case"));
  const method = room.welcome.method ?? "cdp";
  drawWhatIfPanel(step === null ? null : (d.whatIf.get(step) ?? null), asked("what_if"), method, step);
  drawBreakpointsPanel(d.breakpoints, d.lastBreak, d.breakShown);
}

// Nothing is drawn before the welcome: the panels need the room's map and strategies.
function draw(page: Page): void {
  const room = page.room;
  if (!isReady(room)) return;
  drawMapPanel(room);
  drawBeliefPanel(room);
  drawTimingsPanel(room);
  drawDebugger(page, room);
}

function send(page: Page, q: Question): void {
  page.conn?.send(ask(page.dbg, q));
}

// The selected decision's tree and belief, asked for once the selection rests.
function askForDecision(page: Page): void {
  window.clearTimeout(page.decisionTimer);
  page.decisionTimer = window.setTimeout(() => {
    const room = page.room;
    if (!isReady(room)) return;
    const step = decisionStep(page.dbg, room.steps, room.lastPlan);
    if (!needsDecision(page.dbg, step)) return;
    send(page, { type: "decision", step });
    draw(page);
  }, SETTLE_MS);
}

function onSelect(page: Page, step: number | null): void {
  page.dbg.selected = step;
  page.dbg.error = null;
  askForDecision(page);
  draw(page);
}

// The decision a debugger action is about: acting on the live view holds its decision.
function actOnDecision(page: Page): number | null {
  const room = page.room;
  if (!isReady(room)) return null;
  pin(page.dbg, room.lastPlan);
  askForDecision(page);
  return decisionStep(page.dbg, room.steps, room.lastPlan);
}

function onNode(page: Page, key: string): void {
  const step = actOnDecision(page);
  if (step === null) return;
  const tree = treeAt(page.dbg, step, page.room.lastPlan);
  if (clickNode(tree, key) === "open" && !isOpenAsked(page.dbg, step, keyPath(key)))
    send(page, { type: "open", step, path: keyPath(key), depth: openDepth() });
  draw(page);
}

function onSearch(page: Page, text: string): void {
  const path = parseActionPath(text);
  const step = typeof path === "string" ? null : actOnDecision(page);
  if (typeof path === "string") page.dbg.searchStatus = path;
  else if (step === null) page.dbg.searchStatus = "no decision to search yet";
  else for (const q of startSearch(page.dbg, treeAt(page.dbg, step, page.room.lastPlan), path)) send(page, q);
  draw(page);
}

function onWhatIf(page: Page, what: WhatIfAsk): void {
  const step = actOnDecision(page);
  if (step === null || !page.room.welcome) return;
  const label = seekerLabel(what, page.room.welcome.method ?? "cdp");
  send(page, { type: "what_if", step, method: what.method, seeker: what.seeker, label });
  draw(page);
}

function onExport(page: Page): void {
  const step = actOnDecision(page);
  if (step !== null) send(page, { type: "case", step });
  draw(page);
}

function onBreakpoints(page: Page, set: Breakpoint[]): void {
  send(page, { type: "breakpoints", set });
  draw(page);
}

function showDebuggerError(page: Page, why: string): void {
  page.dbg.error = why;
  draw(page);
}

function onDebuggerMessage(page: Page, raw: unknown): void {
  try {
    const reply = readDebuggerReply(raw);
    const out = acceptReply(page.dbg, reply, page.room.lastPlan);
    for (const q of out.ask) send(page, q);
    if (out.download) downloadCase(page.room.welcome?.room ?? "room", out.download);
  } catch (e) {
    if (!(e instanceof WireError)) throw e;
    rejectReply(page.dbg, raw, e.message);
  }
  draw(page);
}

// A refused token or an unknown room goes back to the form; an error about a debugger question
// is the debugger's to show; any other error is only shown.
function onError(page: Page, msg: ErrorMessage): void {
  if (acceptError(page.dbg, msg)) {
    draw(page);
  } else if (msg.code === "unauthorized") {
    forgetToken();
    showLogin(param("room") ?? "", "The token is not the server's inspector token.");
  } else if (msg.code === "unknown_room") {
    showLogin("", msg.message);
  } else {
    showStatus(msg.message);
  }
}

function handle(page: Page, msg: ServerMessage): void {
  if (isDebuggerReply(msg)) return onDebuggerMessage(page, msg);
  switch (msg.type) {
    case "welcome":
      recordWelcome(page.room, msg);
      forgetPending(page.dbg);
      showRoom(msg);
      break;
    case "cdp_map":
      page.room.cdp = msg;
      draw(page);
      break;
    case "inspect":
      recordInspect(page.room, msg);
      noteStatus(page.dbg, msg.status);
      showStep(msg);
      draw(page);
      break;
    case "end":
      showEnd(msg);
      break;
    case "error":
      onError(page, msg);
      break;
    default:
      break;
  }
}

function start(page: Page, { room, token }: Login): void {
  showPanels();
  showRoomCode(room);
  page.conn = new Connection({ role: "inspector", room, token, onMessage: (m) => handle(page, m), onClose: showStatus });
  page.conn.open();
}

function bindDebuggerPanels(page: Page): void {
  bindTimeline((step) => onSelect(page, step));
  bindTreeTools((text) => onSearch(page, text), () => (page.tree.hoverKey = null));
  bindWhatIf((what) => onWhatIf(page, what), (why) => showDebuggerError(page, why));
  bindBreakpoints(
    (set) => onBreakpoints(page, set),
    (why) => showDebuggerError(page, why),
    () => page.dbg.lastBreak && onSelect(page, page.dbg.lastBreak.step),
  );
  bindDebugger(() => onExport(page));
}

function main(): void {
  const page: Page = { room: emptyRoom(), tree: emptyTree(), dbg: emptyDebugger(), conn: null, decisionTimer: undefined };
  bindMapToggles(() => draw(page));
  bindControls((command) => page.conn?.send({ type: "control", command }));
  bindDebuggerPanels(page);
  bindLogin((login) => {
    restartHistory(page.room);
    page.dbg = emptyDebugger(); // another room: its decisions are not this one's
    page.tree = emptyTree();
    page.conn?.close();
    start(page, login);
  });
  const login = loginFromAddress();
  if (login.room && login.token) start(page, login);
  else showLogin(login.room, "");
}

main();
