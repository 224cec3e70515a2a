// The operator's study dashboard (/dashboard/): the study's participants, their stage, trial,
// condition and game, the alerts, a card per live room, aborting a participant's game and the
// downloads of the study's data. It polls GET /api/study/status (docs/study.md) and draws it with
// dashboard_view.ts; everything it asks for needs the operator token (?token=, the lobby's, or the
// form), so the page shows nothing of the study without it.

import "./style.css";
import {
  type Alert,
  type ExportFormat,
  type ExportTable,
  type LiveRoom,
  type ParticipantRow,
  type StudyStatus,
  NO_PARTICIPANTS,
  POLL_MS,
  abortPath,
  allAlerts,
  conditionRows,
  downloadName,
  exportPath,
  isStudyStatus,
  liveRooms,
  participantRows,
  summaryText,
} from "./dashboard_view";
import { forgetToken, storeToken, tokenFromAddress } from "./operator_token";

const WRONG_TOKEN = "The operator token is wrong or missing: it is the one cdp-server printed at its start.";

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

// An element with its attributes and children; text children are text, never markup.
function el<K extends keyof HTMLElementTagNameMap>(
  tag: K,
  attrs: Record<string, string> = {},
  ...children: (Node | string)[]
): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  e.append(...children);
  return e;
}

let token = "";
let active = false; // polling: false while the form is shown
let polling = false;
let pollAgain = false;
let pollTimer: number | undefined;
let status: StudyStatus | null = null;
let drawn = "";

const authorized = (): HeadersInit => ({ Authorization: `Bearer ${token}` });
const showError = (text: string) => ($("dashboard-error").textContent = text);
const showPollStatus = (text: string) => ($("poll-status").textContent = text);

// An answer's body, read whatever the status: one left unread keeps the request open in the
// browser. Null when it is not JSON.
const bodyOf = (res: Response): Promise<unknown> => res.json().catch(() => null);

// The server's error message (`{"type": "error", "message"}`), else the status.
function errorMessage(res: Response, body: unknown): string {
  const message = (body as { message?: unknown } | null)?.message;
  return typeof message === "string" ? message : `the server answered ${res.status}`;
}

function showLogin(error: string): void {
  active = false;
  window.clearTimeout(pollTimer);
  $("board").hidden = true;
  $("login").hidden = false;
  $("refresh").hidden = true;
  $("login-error").textContent = error;
  showPollStatus("");
}

function refused(): void {
  forgetToken();
  token = "";
  showLogin(WRONG_TOKEN);
}

function open(t: string): void {
  token = t;
  active = true;
  drawn = "";
  $("login").hidden = true;
  $("board").hidden = false;
  $("refresh").hidden = false;
  void poll();
}

// One request at a time: a Refresh during a poll asks for one more right after it.
async function poll(): Promise<void> {
  if (polling) {
    pollAgain = true;
    return;
  }
  polling = true;
  window.clearTimeout(pollTimer);
  try {
    await pollOnce();
  } finally {
    polling = false;
  }
  if (!active) return;
  if (pollAgain) {
    pollAgain = false;
    void poll();
    return;
  }
  pollTimer = window.setTimeout(() => void poll(), POLL_MS);
}

async function pollOnce(): Promise<void> {
  let res: Response;
  try {
    res = await fetch("/api/study/status", { headers: authorized(), cache: "no-store" });
  } catch {
    showPollStatus("the server does not answer; trying again");
    return;
  }
  const body = await bodyOf(res);
  if (res.status === 401) return refused();
  if (res.status === 404) {
    showPollStatus("");
    showError("This server runs no study: start cdp-server with --study FILE.");
    return;
  }
  if (!res.ok) {
    showPollStatus(`the status failed: ${errorMessage(res, body)}; trying again`);
    return;
  }
  if (!isStudyStatus(body)) {
    showPollStatus("the server's status was not understood; trying again");
    return;
  }
  status = body;
  draw(body);
  showPollStatus(`updated ${new Date().toLocaleTimeString()}`);
}

// The page is drawn again only when what it shows changed, so that a button is not replaced
// under the operator's pointer every two seconds.
function draw(s: StudyStatus): void {
  const now = Date.now();
  const view = {
    study: s.study,
    conditions: conditionRows(s),
    summary: summaryText(s),
    alerts: allAlerts(s, now),
    rows: participantRows(s, now),
    live: liveRooms(s, now),
  };
  const key = JSON.stringify(view);
  if (key === drawn) return;
  drawn = key;
  $("study-name").textContent = `Study dashboard · ${view.study}`;
  document.title = `Study dashboard: ${view.study}`;
  document.querySelector("#conditions tbody")!.replaceChildren(
    ...view.conditions.map((c) =>
      el(
        "tr",
        { "data-condition": c.name },
        el("td", {}, c.name),
        el("td", {}, String(c.first)),
        el("td", {}, String(c.trialsDone)),
      ),
    ),
  );
  $("summary").textContent = view.summary;
  drawAlerts(view.alerts);
  const none = el("td", { colspan: "11", class: "hint" }, NO_PARTICIPANTS);
  document
    .querySelector("#participants tbody")!
    .replaceChildren(...(view.rows.length > 0 ? view.rows.map(participantRow) : [el("tr", {}, none)]));
  const live = $("live-rooms");
  live.replaceChildren(
    ...(view.live.length > 0 ? view.live.map(roomCard) : [el("p", { class: "hint" }, "No game is on.")]),
  );
}

function drawAlerts(alerts: Alert[]): void {
  $("alerts").hidden = alerts.length === 0;
  $("alert-list").replaceChildren(
    ...alerts.map((a) => el("li", { "data-kind": a.kind, "data-participant": a.participant }, a.text)),
  );
}

function alertList(alerts: Alert[]): HTMLElement {
  return el("ul", { class: "row-alerts" }, ...alerts.map((a) => el("li", { "data-kind": a.kind }, a.text)));
}

// The inspector opens in a new tab. target=_blank implies noopener, and Chromium copies the
// session storage, where the token is, only into a tab that keeps its opener: rel=opener keeps it
// (the inspector is this server's own page).
function watchLink(href: string, room: string): HTMLAnchorElement {
  const a = el("a", { href, target: "_blank", rel: "opener", class: "watch", "data-room": room });
  a.textContent = "Watch";
  return a;
}

function participantRow(r: ParticipantRow): HTMLTableRowElement {
  const tr = el("tr", { "data-participant": r.id, "data-game-status": r.gameStatus });
  if (r.alerts.length > 0) tr.classList.add("has-alert");
  const actions = el("td", { class: "actions" });
  if (r.watch && r.room) actions.append(watchLink(r.watch, r.room));
  if (r.canAbort) {
    const abort = el("button", { type: "button", class: "secondary abort", "data-participant": r.id });
    abort.textContent = "Abort trial";
    abort.addEventListener("click", () => void abortTrial(r.id, r.room ?? "", abort));
    actions.append(abort);
  }
  const updated = el("td", { title: r.updatedAt }, r.updated);
  tr.append(
    el("td", {}, el("strong", {}, r.id)),
    el("td", {}, String(r.number)),
    el("td", { class: "stage" }, r.stage),
    el("td", { class: "trial" }, r.trial),
    el("td", {}, r.done),
    el("td", { class: "condition" }, r.condition),
    el("td", { class: "order" }, r.order),
    el("td", { class: "game" }, r.game),
    updated,
    el("td", { class: "alerts" }, alertList(r.alerts)),
    actions,
  );
  return tr;
}

function roomCard(r: LiveRoom): HTMLElement {
  const fill = el("div", { class: "step-fill", style: `width: ${(r.progress * 100).toFixed(1)}%` });
  // A practice trial's condition is "practice": said once.
  const where = [...new Set([r.trial, r.condition])].filter(Boolean).map((t) => ` · ${t}`);
  const card = el(
    "article",
    { class: "room-card", "data-room": r.room, "data-status": r.status },
    el("h3", {}, `Room ${r.room}`, " ", watchLink(r.watch, r.room)),
    el("p", {}, el("strong", {}, r.participant), ...where),
    el("p", { class: "room-status" }, r.text),
    el("div", { class: "step-bar" }, fill),
    el("p", { class: "hint" }, r.planning),
  );
  if (r.alerts.length > 0) {
    card.classList.add("has-alert");
    card.append(alertList(r.alerts));
  }
  return card;
}

// Ends the participant's running game as abandoned; the trial stays to be played, and their
// Ready starts a new attempt (docs/study.md).
async function abortTrial(pid: string, room: string, button: HTMLButtonElement): Promise<void> {
  const ok = window.confirm(
    `End ${pid}'s game in room ${room}?\n\nThe game ends as abandoned. The trial is not lost: ` +
      "their Ready starts it again, in a new room.",
  );
  if (!ok) return;
  button.disabled = true;
  showError("");
  try {
    const res = await fetch(abortPath(pid), { method: "POST", headers: authorized() });
    const body = await bodyOf(res);
    if (res.status === 401) return refused();
    if (!res.ok) showError(`${pid}'s game could not be ended: ${errorMessage(res, body)}`);
  } catch {
    showError(`${pid}'s game could not be ended: the server does not answer`);
  }
  button.disabled = false;
  void poll();
}

// The export needs the token in a header, which a plain link cannot send: the file is fetched
// and handed to the browser as a Blob under the server's file name.
async function download(table: ExportTable, format: ExportFormat, button: HTMLButtonElement): Promise<void> {
  button.disabled = true;
  showError("");
  try {
    const res = await fetch(exportPath(table, format), { headers: authorized(), cache: "no-store" });
    if (!res.ok) {
      const body = await bodyOf(res);
      if (res.status === 401) return refused();
      showError(`The ${table} table could not be downloaded: ${errorMessage(res, body)}`);
      return;
    }
    const blob = await res.blob();
    const name = downloadName(res.headers.get("Content-Disposition"), status?.study ?? "", table, format);
    const url = URL.createObjectURL(blob);
    const a = el("a", { href: url, download: name, hidden: "" });
    document.body.append(a);
    a.click();
    a.remove();
    // The browser has the file once the click is handled; the URL is let go a little later.
    window.setTimeout(() => URL.revokeObjectURL(url), 10000);
  } catch {
    showError(`The ${table} table could not be downloaded: the server does not answer`);
  } finally {
    button.disabled = false;
  }
}

function main(): void {
  $<HTMLFormElement>("login-form").addEventListener("submit", (ev) => {
    ev.preventDefault();
    const t = String(new FormData(ev.target as HTMLFormElement).get("token") ?? "").trim();
    if (!t) return;
    storeToken(t);
    open(t);
  });
  $("refresh").addEventListener("click", () => void poll());
  for (const b of document.querySelectorAll<HTMLButtonElement>("#downloads button[data-table]"))
    b.addEventListener("click", () => {
      void download(b.dataset.table as ExportTable, b.dataset.format as ExportFormat, b);
    });
  const t = tokenFromAddress("");
  if (t) open(t);
  else showLogin("");
}

main();
