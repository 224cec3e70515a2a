// The inspector: everything the seeker knows and thinks, live. The map with both agents, their
// cones and the CDP heatmap; the belief over the strategies and its history; the RHP tree with
// the chosen path and each node's costs; the planner's timing; pause and single-step.
// Needs the server's inspector token (?token=, or the form).
//
// This file only wires the connection to the panels (one file each, beside it): each message is
// recorded into the page's RoomState, then the panels are drawn from it.

import "../style.css";
import { Connection, param } from "../connection";
import type { ErrorMessage, ServerMessage } from "../protocol";
import { drawBeliefPanel } from "./belief_panel";
import { bindControls, showEnd, showRoom, showRoomCode, showStatus, showStep } from "./controls_panel";
import { bindLogin, forgetToken, loginFromAddress, showLogin, showPanels } from "./login_panel";
import type { Login } from "./login_panel";
import { bindMapToggles, drawMapPanel } from "./map_panel";
import { emptyRoom, isReady, recordInspect, recordWelcome, restartHistory } from "./state";
import type { RoomState } from "./state";
import { drawTimingsPanel } from "./timings_panel";
import { drawTreePanel, emptyTree } from "./tree_panel";
import type { TreeState } from "./tree_panel";

interface Page {
  room: RoomState;
  tree: TreeState;
  conn: Connection | null;
}

// Nothing is drawn before the welcome: the panels need the room's map and strategies.
function draw(page: Page): void {
  const room = page.room;
  if (!isReady(room)) return;
  drawMapPanel(room);
  drawBeliefPanel(room);
  drawTimingsPanel(room);
  drawTreePanel(room, page.tree);
}

// A refused token or an unknown room goes back to the form; any other error is only shown.
function onError(msg: ErrorMessage): void {
  if (msg.code === "unauthorized") {
    forgetToken();
    showLogin(param("room") ?? "", "The token is not the server's inspector token.");
  } else if (msg.code === "unknown_room") {
    showLogin("", msg.message);
  } else {
    showStatus(msg.message);
  }
}

function handle(page: Page, msg: ServerMessage): void {
  switch (msg.type) {
    case "welcome":
      recordWelcome(page.room, msg);
      showRoom(msg);
      break;
    case "cdp_map":
      page.room.cdp = msg;
      draw(page);
      break;
    case "inspect":
      recordInspect(page.room, msg);
      showStep(msg);
      draw(page);
      break;
    case "end":
      showEnd(msg);
      break;
    case "error":
      onError(msg);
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

function main(): void {
  const page: Page = { room: emptyRoom(), tree: emptyTree(), conn: null };
  bindMapToggles(() => draw(page));
  bindControls((command) => page.conn?.send({ type: "control", command }));
  bindLogin((login) => {
    restartHistory(page.room);
    page.conn?.close();
    start(page, login);
  });
  const login = loginFromAddress();
  if (login.room && login.token) start(page, login);
  else showLogin(login.room, "");
}

main();
