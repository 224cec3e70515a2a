// The inspector: everything the seeker knows and thinks, live. The map with both agents, their
// cones and the CDP heatmap; the belief over the strategies and its history; the RHP tree with
// the chosen path and each node's costs; the planner's timing; pause and single-step.
// Needs the server's inspector token (?token=, or the form).

import "./style.css";
import { Connection, param } from "./connection";
import { GridModel } from "./grid";
import { drawMap, heatColour } from "./map_view";
import type { Agent } from "./map_view";
import { nodeLabel, nodeText, showsWatch } from "./plan_text";
import { chosenPath, layoutTree } from "./tree_layout";
import type { CdpMapMessage, End, Inspect, Plan, ServerMessage, Welcome } from "./protocol";

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const SVG = "http://www.w3.org/2000/svg";
const TOKEN_KEY = "cdp-inspector-token";

// A colour per strategy, in the belief's order (distinct on the dark background).
const PALETTE = ["#3cc0ff", "#f0a030", "#38d070", "#e36bd8", "#ffd84a", "#8f7dff", "#ff7b6b", "#5fe0c8", "#c0c0c0"];
const colourOf = (i: number) => PALETTE[i % PALETTE.length];

let welcome: Welcome | null = null;
let grid: GridModel | null = null;
let cdp: CdpMapMessage | null = null;
let latest: Inspect | null = null;
// The latest plan and the step it was made at: while the seeker plays its queue or explores,
// the map and the tree keep showing the plan it follows.
let lastPlan: { step: number; plan: Plan } | null = null;
let conn: Connection | null = null;
const history: { step: number; p: number[] }[] = [];
const timings: { step: number; ms: number; overrun: boolean }[] = [];
// The tree node under the mouse, by its index in the plan's tree: the tree is redrawn every step,
// and the tooltip follows the node at the same place of the new tree.
let hoverIndex: number | null = null;

function start(room: string, token: string): void {
  $("login").hidden = true;
  $("panels").hidden = false;
  $("room-label").textContent = `Inspector · room ${room}`;
  conn = new Connection({ role: "inspector", room, token, onMessage: handle, onClose: (r) => status(r) });
  conn.open();
}

function status(text: string): void {
  $("step-label").textContent = text;
}

function showLogin(room: string, error: string): void {
  $("panels").hidden = true;
  $("login").hidden = false;
  const form = $<HTMLFormElement>("login-form");
  (form.elements.namedItem("room") as HTMLInputElement).value = room;
  $("login-error").textContent = error;
}

function handle(msg: ServerMessage): void {
  switch (msg.type) {
    case "welcome":
      welcome = msg;
      grid = new GridModel(msg.map);
      $("room-label").textContent =
        `Inspector · room ${msg.room} · ${msg.map.name} · seeker ${msg.method ?? "?"} · ` +
        `hider asked to follow "${msg.hider_strategy ?? "?"}"`;
      break;
    case "cdp_map":
      cdp = msg;
      draw();
      break;
    case "inspect":
      onInspect(msg);
      break;
    case "end":
      onEnd(msg);
      break;
    case "error":
      if (msg.code === "unauthorized") {
        sessionStorage.removeItem(TOKEN_KEY);
        showLogin(param("room") ?? "", "The token is not the server's inspector token.");
      } else if (msg.code === "unknown_room") {
        showLogin("", msg.message);
      } else {
        status(msg.message);
      }
      break;
    default:
      break;
  }
}

function onInspect(m: Inspect): void {
  latest = m;
  if (m.plan) lastPlan = { step: m.step, plan: m.plan };
  if (history.length === 0 || history[history.length - 1].step !== m.step)
    history.push({ step: m.step, p: m.belief.map((b) => b.p) });
  if (m.mode !== "start" && (timings.length === 0 || timings[timings.length - 1].step !== m.step))
    timings.push({ step: m.step, ms: m.planning_ms, overrun: m.overrun });
  status(`step ${m.step} / ${m.step_limit} · ${m.status}`);
  $<HTMLButtonElement>("btn-pause").disabled = m.status !== "running";
  $<HTMLButtonElement>("btn-step").disabled = m.status !== "paused";
  $<HTMLButtonElement>("btn-resume").disabled = m.status !== "paused";
  draw();
}

function onEnd(e: End): void {
  status(`ended at step ${e.step}: ${e.outcome}`);
  for (const id of ["btn-pause", "btn-step", "btn-resume"]) $<HTMLButtonElement>(id).disabled = true;
  document.body.dataset.outcome = e.outcome;
}

function draw(): void {
  if (!grid || !welcome) return;
  drawMapPanel();
  drawBelief();
  drawBeliefHistory();
  drawTiming();
  drawTree();
}

function drawMapPanel(): void {
  const m = latest;
  const showHeat = $<HTMLInputElement>("t-heat").checked;
  const showCones = $<HTMLInputElement>("t-cones").checked;
  const showPlan = $<HTMLInputElement>("t-plan").checked;
  const fov = welcome!.map.field_of_view;
  const agents: Agent[] = [];
  const paths: { cells: [number, number][]; colour: string }[] = [];
  if (m) {
    const strategies = welcome!.strategies ?? m.belief.map((b) => b.strategy);
    const plan = lastPlan?.plan;
    if (showPlan && plan) {
      const chosen = chosenPath(plan.tree);
      paths.push({ cells: chosen.map((n) => [n.seeker.row, n.seeker.col]), colour: "#f0a030" });
      // The hider's predicted path under the strategy the plan was made for.
      const k = strategies.indexOf(plan.strategy);
      if (k >= 0) paths.push({ cells: chosen.map((n) => [n.hider[k].row, n.hider[k].col]), colour: "#3cc0ff99" });
      const last = chosen[chosen.length - 1];
      last?.hider.forEach((pose, i) =>
        agents.push({ pose, colour: colourOf(i), label: strategies[i] ?? "", ghost: true }),
      );
    }
    agents.push({ pose: m.hider, colour: "#3cc0ff", label: "hider", cone: showCones ? fov : undefined });
    agents.push({ pose: m.seeker, colour: "#ff5a4e", label: "seeker", cone: showCones ? fov : undefined });
  }
  drawMap($<HTMLCanvasElement>("map"), {
    grid: grid!,
    heat: showHeat && cdp ? cdp : undefined,
    path: paths,
    agents,
    labels: true,
  });
  const legend = [
    cdp ? `${cdp.critical.length} CDPs (strategy_div >= ${cdp.theta}, outlined); radius ${cdp.radius}` : "",
    m ? `hider sees seeker: ${m.hider_sees_seeker ? "yes" : "no"} · seeker sees hider: ${m.seeker_sees_hider ? "yes" : "no"}` : "",
    showPlan && lastPlan
      ? `orange: the seeker's chosen path (planned at step ${lastPlan.step}); outlines: the hider's predicted pose at the horizon per strategy`
      : "",
  ];
  $("map-legend").textContent = legend.filter(Boolean).join(" · ");
}

function drawBelief(): void {
  const m = latest;
  if (!m) return;
  const box = $("belief");
  if (box.children.length !== m.belief.length) {
    box.replaceChildren(
      ...m.belief.map((b, i) => {
        const row = document.createElement("div");
        row.className = "belief-row";
        if (b.strategy === welcome?.hider_strategy) row.classList.add("truth");
        row.innerHTML = `<span class="name"></span><div class="track"><div class="fill"></div></div><span class="p"></span>`;
        (row.querySelector(".name") as HTMLElement).textContent = b.strategy;
        (row.querySelector(".fill") as HTMLElement).style.background = colourOf(i);
        return row;
      }),
    );
  }
  m.belief.forEach((b, i) => {
    const row = box.children[i] as HTMLElement;
    row.dataset.p = b.p.toFixed(4);
    (row.querySelector(".fill") as HTMLElement).style.width = `${(100 * b.p).toFixed(1)}%`;
    (row.querySelector(".p") as HTMLElement).textContent = b.p.toFixed(3);
  });
}

function drawBeliefHistory(): void {
  const canvas = $<HTMLCanvasElement>("belief-history");
  const ctx = canvas.getContext("2d")!;
  const W = canvas.width;
  const H = canvas.height;
  ctx.clearRect(0, 0, W, H);
  ctx.fillStyle = "#0d0f13";
  ctx.fillRect(0, 0, W, H);
  const limit = latest?.step_limit ?? 100;
  const lastStep = history.length ? history[history.length - 1].step : 0;
  const span = Math.max(10, Math.min(limit, lastStep + 5));
  const x = (step: number) => 30 + ((W - 40) * step) / span;
  const y = (p: number) => H - 18 - (H - 28) * p;
  ctx.strokeStyle = "#2c313c";
  ctx.fillStyle = "#9aa1ae";
  ctx.font = "10px system-ui, sans-serif";
  for (const p of [0, 0.5, 1]) {
    ctx.beginPath();
    ctx.moveTo(30, y(p));
    ctx.lineTo(W - 10, y(p));
    ctx.stroke();
    ctx.fillText(p.toFixed(1), 4, y(p) + 3);
  }
  ctx.fillText(`step ${span}`, W - 50, H - 4);
  const n = history[0]?.p.length ?? 0;
  for (let k = 0; k < n; k++) {
    ctx.strokeStyle = colourOf(k);
    ctx.lineWidth = welcome?.strategies?.[k] === welcome?.hider_strategy ? 2.5 : 1.3;
    ctx.beginPath();
    history.forEach((h, i) => (i === 0 ? ctx.moveTo(x(h.step), y(h.p[k])) : ctx.lineTo(x(h.step), y(h.p[k]))));
    ctx.stroke();
  }
}

function drawTiming(): void {
  const m = latest;
  if (!m) return;
  const overruns = timings.filter((t) => t.overrun).length;
  const ms = timings.map((t) => t.ms);
  const mean = ms.length ? ms.reduce((a, b) => a + b, 0) / ms.length : 0;
  const rows: [string, string, string?][] = [
    ["mode", m.mode],
    ["decision", `${m.planning_ms.toFixed(2)} ms`],
    ["mean / max", ms.length ? `${mean.toFixed(2)} / ${Math.max(...ms).toFixed(2)} ms` : "-"],
    ["nodes expanded", m.plan ? String(m.plan.expanded) : "-"],
    ["overruns", String(overruns), overruns ? "overrun" : undefined],
    ["action", m.seeker_action ?? "-"],
    ["plan", m.plan ? `${m.plan.action} for "${m.plan.strategy}", cost ${m.plan.cost.toFixed(2)}` : "-"],
    ["queue", m.plan?.queue.length ? m.plan.queue.join(" ") : "-"],
  ];
  const dl = $("timing");
  dl.replaceChildren(
    ...rows.flatMap(([k, v, cls]) => {
      const dt = document.createElement("dt");
      dt.textContent = k;
      const dd = document.createElement("dd");
      dd.textContent = v;
      if (cls) dd.className = cls;
      return [dt, dd];
    }),
  );
  const canvas = $<HTMLCanvasElement>("timing-history");
  const ctx = canvas.getContext("2d")!;
  ctx.fillStyle = "#0d0f13";
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  const max = Math.max(1, ...ms);
  const bw = Math.max(1, Math.min(6, (canvas.width - 10) / Math.max(1, timings.length)));
  timings.slice(-Math.floor((canvas.width - 10) / bw)).forEach((t, i) => {
    const h = ((canvas.height - 14) * t.ms) / max;
    ctx.fillStyle = t.overrun ? "#ff6b6b" : "#f0a030";
    ctx.fillRect(5 + i * bw, canvas.height - 2 - h, Math.max(1, bw - 1), h);
  });
  ctx.fillStyle = "#9aa1ae";
  ctx.font = "10px system-ui, sans-serif";
  ctx.fillText(`max ${max.toFixed(2)} ms`, 6, 10);
}

// Around a node where the seeker sees the hider while unseen (cdp-watch's predicted observation).
// A square, not a ring: the node's one circle is what the pointer and the browser tests find.
function watchMark(): SVGRectElement {
  const mark = document.createElementNS(SVG, "rect");
  for (const [k, v] of [["x", "-10"], ["y", "-10"], ["width", "20"], ["height", "20"], ["rx", "4"]]) mark.setAttribute(k, v);
  mark.setAttribute("class", "watch-mark");
  return mark;
}

function drawTree(): void {
  const svg = $("tree") as unknown as SVGSVGElement;
  const caption = $("tree-caption");
  if (!lastPlan) {
    caption.textContent = latest ? `no plan yet (mode: ${latest.mode})` : "";
    return;
  }
  const plan = lastPlan.plan;
  const age = latest && latest.step !== lastPlan.step ? ` · planned at step ${lastPlan.step}, now ${latest.mode}` : "";
  const layout = layoutTree(plan.tree);
  const watch = showsWatch(plan, welcome?.method);
  caption.textContent =
    `${plan.tree.length} nodes shown of ${plan.expanded} expanded · chosen: ${plan.action} ` +
    `for "${plan.strategy}" (cost ${plan.cost.toFixed(2)})${age} · hover a node for its costs` +
    (watch ? " · boxed: the seeker sees the hider unseen; H: the belief's entropy after (nats)" : "");
  svg.setAttribute("width", String(Math.max(600, layout.width)));
  svg.setAttribute("height", String(Math.max(120, layout.height)));
  svg.dataset.nodes = String(layout.nodes.length);
  const costs = layout.nodes.map((n) => n.node.cost).filter(Number.isFinite);
  const lo = Math.min(...costs);
  const hi = Math.max(...costs);
  const parts: SVGElement[] = [];
  for (const l of layout.links) {
    const path = document.createElementNS(SVG, "path");
    const mx = (l.from.x + l.to.x) / 2;
    path.setAttribute("d", `M${l.from.x},${l.from.y} C${mx},${l.from.y} ${mx},${l.to.y} ${l.to.x},${l.to.y}`);
    path.setAttribute("class", l.chosen ? "link chosen" : "link");
    parts.push(path);
  }
  const tip = $("tooltip");
  let reshow: (() => void) | null = null;
  for (const n of layout.nodes) {
    const g = document.createElementNS(SVG, "g");
    const classes = ["node"];
    if (n.node.chosen) classes.push("chosen");
    if (watch && n.node.watched) classes.push("watched");
    g.setAttribute("class", classes.join(" "));
    g.setAttribute("transform", `translate(${n.x},${n.y})`);
    const circle = document.createElementNS(SVG, "circle");
    circle.setAttribute("r", n.node.parent < 0 ? "7" : "6");
    const t = hi > lo ? (n.node.cost - lo) / (hi - lo) : 0;
    const [R, G, B] = heatColour(1 - t); // cheap is bright
    circle.setAttribute("fill", `rgb(${R | 0},${G | 0},${B | 0})`);
    const label = document.createElementNS(SVG, "text");
    label.setAttribute("x", "10");
    label.setAttribute("y", "4");
    label.textContent = nodeLabel(n.node, watch);
    g.append(circle, label);
    if (watch && n.node.watched) g.prepend(watchMark());
    const show = () => {
      tip.hidden = false;
      tip.textContent = nodeText(n.node, welcome?.strategies ?? [], watch);
      // Fixed to the window, next to the node, on the side with room: the tree scrolls sideways.
      const box = circle.getBoundingClientRect();
      const right = box.right + 12 + tip.offsetWidth < window.innerWidth;
      tip.style.left = `${right ? box.right + 12 : box.left - 12 - tip.offsetWidth}px`;
      tip.style.top = `${Math.max(4, Math.min(window.innerHeight - tip.offsetHeight - 4, box.top - 8))}px`;
    };
    g.addEventListener("mouseenter", () => {
      hoverIndex = n.index;
      show();
    });
    g.addEventListener("mouseleave", () => {
      hoverIndex = null;
      tip.hidden = true;
    });
    if (hoverIndex === n.index) reshow = show;
    parts.push(g);
  }
  svg.replaceChildren(...parts);
  if (reshow) reshow(); // placed once the new node is on the page
  else if (hoverIndex !== null) tip.hidden = true;
}

for (const id of ["t-heat", "t-cones", "t-plan"]) $(id).addEventListener("change", draw);
$("btn-pause").addEventListener("click", () => conn?.send({ type: "control", command: "pause" }));
$("btn-step").addEventListener("click", () => conn?.send({ type: "control", command: "step" }));
$("btn-resume").addEventListener("click", () => conn?.send({ type: "control", command: "resume" }));
$<HTMLFormElement>("login-form").addEventListener("submit", (ev) => {
  ev.preventDefault();
  const form = new FormData(ev.target as HTMLFormElement);
  const room = String(form.get("room")).trim().toUpperCase();
  const token = String(form.get("token")).trim();
  sessionStorage.setItem(TOKEN_KEY, token);
  history.length = 0;
  timings.length = 0;
  conn?.close();
  window.history.replaceState(null, "", `?room=${room}`);
  start(room, token);
});

{
  const room = (param("room") ?? "").toUpperCase();
  const token = param("token") ?? sessionStorage.getItem(TOKEN_KEY) ?? "";
  if (param("token")) {
    // Keep the token out of the address bar (and of screenshots and browser history).
    sessionStorage.setItem(TOKEN_KEY, token);
    window.history.replaceState(null, "", room ? `?room=${room}` : location.pathname);
  }
  if (room && token) start(room, token);
  else showLogin(room, "");
}
