// The lobby: make a room (map, seeker, hider, the strategy a participant is asked to follow,
// participant id, step period, step limit, whether the plan is shown) or join one by its code.

import "./style.css";
import type { MapSummary, RoomInfo, RoomListing, RoomRequest, SeekerSettings } from "./protocol";
import { instructionsFor } from "./instructions";
import { storeToken, storedToken, tokenFromAddress } from "./operator_token";

// The map the lobby offers first: the paper's small dense room, which the real-world
// demonstration resembles.
const DEFAULT_MAP = "small-dense-room";

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

let maps: MapSummary[] = [];

async function loadMaps(): Promise<void> {
  const res = await fetch("/api/maps");
  maps = (await res.json()) as MapSummary[];
  const select = $<HTMLSelectElement>("map");
  select.replaceChildren(
    ...maps.map((m) => new Option(`${m.name} (${m.rows}x${m.cols}, ${m.strategies.length} spots)`, m.name)),
  );
  select.value = maps.some((m) => m.name === DEFAULT_MAP) ? DEFAULT_MAP : (maps[0]?.name ?? "");
  onMapChange();
}

function onMapChange(): void {
  const m = maps.find((x) => x.name === $<HTMLSelectElement>("map").value);
  $("map-description").textContent = m?.description ?? "";
  const strategy = $<HTMLSelectElement>("strategy");
  strategy.replaceChildren(...(m?.strategies ?? []).map((s) => new Option(s, s)));
}

function onHiderChange(): void {
  // A simulated hider plays on a clock by default, so that a watcher can follow it.
  const simulated = $<HTMLSelectElement>("hider").value === "simulated";
  const period = $<HTMLSelectElement>("period");
  if (simulated && period.value === "0") period.value = "500";
  if (!simulated && period.value === "500") period.value = "0";
}

async function createRoom(ev: SubmitEvent): Promise<void> {
  ev.preventDefault();
  const form = new FormData(ev.target as HTMLFormElement);
  const req: RoomRequest = {
    map: String(form.get("map")),
    method: String(form.get("method")) as RoomRequest["method"],
    hider: String(form.get("hider")) as RoomRequest["hider"],
    strategy: String(form.get("strategy")),
    participant: String(form.get("participant") ?? "").trim(),
    step_period_ms: Number(form.get("step_period_ms")),
    show_map: form.get("show_map") === "on",
  };
  // Empty: the map's own step limit (an imported building's fits its size; 100 on the paper's).
  const limit = String(form.get("step_limit") ?? "").trim();
  if (limit !== "") req.step_limit = Number(limit);
  const seed = String(form.get("seed") ?? "").trim();
  if (seed !== "") req.seed = Number(seed);
  const seeker: SeekerSettings = {};
  for (const key of ["horizon", "lambda_cdp", "lambda_task", "cdp_radius", "cone_penalty"] as const) {
    const v = String(form.get(key) ?? "").trim();
    if (v !== "") seeker[key] = Number(v);
  }
  const likelihood = String(form.get("likelihood") ?? "");
  if (likelihood === "state" || likelihood === "action") seeker.likelihood = likelihood;
  if (Object.keys(seeker).length > 0) req.seeker = seeker;
  $("form-error").textContent = "";
  const token = String(form.get("token") ?? "").trim();
  storeToken(token);
  const res = await fetch("/api/rooms", {
    method: "POST",
    headers: { "Content-Type": "application/json", Authorization: `Bearer ${token}` },
    body: JSON.stringify(req),
  });
  const body = await res.json();
  if (!res.ok) {
    $("form-error").textContent =
      res.status === 401
        ? "The server refused the operator token: it is the one cdp-server printed at its start."
        : (body.message ?? `the server answered ${res.status}`);
    return;
  }
  const room = body as RoomInfo;
  $("created").hidden = false;
  $("created-code").textContent = room.code;
  $("created-seeker").textContent = `Seeker ${room.method}: ${Object.entries(room.seeker)
    .map(([k, v]) => `${k} ${v}`)
    .join(", ")}`;
  $("created-instructions").textContent =
    room.hider === "person"
      ? instructionsFor(room.strategy)
      : `A simulated hider follows the strategy "${room.strategy}". Watch it, or open the inspector.`;
  const play = $<HTMLAnchorElement>("link-play");
  play.href = `/play/?room=${room.code}`;
  play.hidden = room.hider !== "person";
  $<HTMLAnchorElement>("link-watch").href = `/play/?room=${room.code}&role=spectator`;
  $<HTMLAnchorElement>("link-inspect").href = `/inspect/?room=${room.code}`;
  void refreshRooms();
}

function joinRoom(ev: SubmitEvent): void {
  ev.preventDefault();
  const form = new FormData(ev.target as HTMLFormElement);
  const code = String(form.get("code")).trim().toUpperCase();
  const role = String(form.get("role"));
  location.href = role === "inspector" ? `/inspect/?room=${code}` : `/play/?room=${code}&role=${role}`;
}

// The server lists a room's method only to the operator (a study's participant must not learn
// which seeker they face), so the list is asked for with the token when there is one, and a row
// without a method leaves its column blank.
type ListedRoom = Omit<RoomListing, "method"> & { method?: string };

async function refreshRooms(): Promise<void> {
  try {
    const token = storedToken();
    let res = await fetch("/api/rooms", token ? { headers: { Authorization: `Bearer ${token}` } } : {});
    // A stale token (the server restarted with a new one) still gets the list, without methods.
    if (!res.ok && token) res = await fetch("/api/rooms");
    const rooms = (await res.json()) as ListedRoom[];
    const body = document.querySelector("#rooms tbody")!;
    body.replaceChildren(
      ...rooms
        .slice()
        .reverse()
        .map((r) => {
          const tr = document.createElement("tr");
          const status = r.status === "ended" ? `ended (${r.outcome ?? ""})` : r.status;
          for (const text of [r.code, r.map, r.method ?? "", r.hider, status, `${r.step}/${r.step_limit}`]) {
            const td = document.createElement("td");
            td.textContent = text;
            tr.append(td);
          }
          const links = document.createElement("td");
          const watch = document.createElement("a");
          watch.href = `/play/?room=${r.code}&role=spectator`;
          watch.textContent = "watch";
          const inspect = document.createElement("a");
          inspect.href = `/inspect/?room=${r.code}`;
          inspect.textContent = "inspect";
          links.append(watch, " ", inspect);
          tr.append(links);
          return tr;
        }),
    );
  } catch {
    // The list is a convenience; a failed refresh is retried on the next tick.
  }
}

// When the server runs a study (GET /api/study answers 200; 404 without one), a link to its
// dashboard, where the operator follows the participants. The dashboard finds the token this
// tab stored; the study's participants never see the lobby.
async function showStudyLink(): Promise<void> {
  try {
    const res = await fetch("/api/study", { cache: "no-store" });
    // The body is read either way: one left unread keeps the request open in the browser.
    const study = (await res.json()) as { name?: unknown };
    if (res.status !== 200) return;
    $("study-running").textContent = typeof study.name === "string" ? `This server runs the study ${study.name}.` : "";
    $("study-links").hidden = false;
  } catch {
    // No study, or no answer: the lobby works the same without the link.
  }
}

$<HTMLInputElement>("token").value = tokenFromAddress("");
$<HTMLSelectElement>("map").addEventListener("change", onMapChange);
$<HTMLSelectElement>("hider").addEventListener("change", onHiderChange);
$<HTMLFormElement>("room-form").addEventListener("submit", (ev) => void createRoom(ev));
$<HTMLFormElement>("join-form").addEventListener("submit", joinRoom);
// A token typed into the form, not yet used for a room, goes along to the dashboard too.
$("link-dashboard").addEventListener("click", () => {
  const typed = $<HTMLInputElement>("token").value.trim();
  if (typed) storeToken(typed);
});
void loadMaps().catch((e) => ($("form-error").textContent = `could not load the maps: ${e}`));
void refreshRooms();
void showStudyLink();
window.setInterval(() => void refreshRooms(), 3000);
