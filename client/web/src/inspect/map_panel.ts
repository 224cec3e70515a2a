// The map: both agents and their cones, the CDP heatmap, the seeker's chosen path of the latest
// plan, the hider's predicted path under the strategy that plan was made for, and its predicted
// pose at the horizon under every strategy. The three toggles above the map pick the layers.

import { drawMap } from "../map_view";
import type { Agent } from "../map_view";
import { chosenPath } from "../tree_layout";
import type { CellRC, Plan } from "../protocol";
import { $, colourOf } from "./panel";
import type { Room } from "./state";

export interface Layers {
  heat: boolean;
  cones: boolean;
  plan: boolean;
}

export interface Scene {
  agents: Agent[];
  paths: { cells: CellRC[]; colour: string }[];
}

const TOGGLES = ["t-heat", "t-cones", "t-plan"];

// The toggles are read when the map is drawn, so the checkboxes are the only copy of them.
function readLayers(): Layers {
  const on = (id: string) => $<HTMLInputElement>(id).checked;
  return { heat: on("t-heat"), cones: on("t-cones"), plan: on("t-plan") };
}

export function bindMapToggles(onChange: () => void): void {
  for (const id of TOGGLES) $(id).addEventListener("change", onChange);
}

// Added before the agents: the map draws them in order, so the real poses end up on top.
function addPlan(scene: Scene, plan: Plan, strategies: string[]): void {
  const chosen = chosenPath(plan.tree);
  scene.paths.push({ cells: chosen.map((n) => [n.seeker.row, n.seeker.col]), colour: "#f0a030" });
  // The hider's predicted path under the strategy the plan was made for.
  const k = strategies.indexOf(plan.strategy);
  if (k >= 0) scene.paths.push({ cells: chosen.map((n) => [n.hider[k].row, n.hider[k].col]), colour: "#3cc0ff99" });
  const last = chosen[chosen.length - 1];
  last?.hider.forEach((pose, i) =>
    scene.agents.push({ pose, colour: colourOf(i), label: strategies[i] ?? "", ghost: true }),
  );
}

export function mapScene(room: Room, layers: Layers): Scene {
  const scene: Scene = { agents: [], paths: [] };
  const m = room.latest;
  if (!m) return scene;
  const strategies = room.welcome.strategies ?? m.belief.map((b) => b.strategy);
  const plan = room.lastPlan?.plan;
  if (layers.plan && plan) addPlan(scene, plan, strategies);
  const cone = layers.cones ? room.welcome.map.field_of_view : undefined;
  scene.agents.push({ pose: m.hider, colour: "#3cc0ff", label: "hider", cone });
  scene.agents.push({ pose: m.seeker, colour: "#ff5a4e", label: "seeker", cone });
  return scene;
}

export function mapLegend(room: Room, layers: Layers): string {
  const { cdp, latest: m, lastPlan } = room;
  const legend = [
    cdp ? `${cdp.critical.length} CDPs (strategy_div >= ${cdp.theta}, outlined); radius ${cdp.radius}` : "",
    m ? `hider sees seeker: ${m.hider_sees_seeker ? "yes" : "no"} · seeker sees hider: ${m.seeker_sees_hider ? "yes" : "no"}` : "",
    layers.plan && lastPlan
      ? `orange: the seeker's chosen path (planned at step ${lastPlan.step}); outlines: the hider's predicted pose at the horizon per strategy`
      : "",
  ];
  return legend.filter(Boolean).join(" · ");
}

export function drawMapPanel(room: Room): void {
  const layers = readLayers();
  const scene = mapScene(room, layers);
  drawMap($<HTMLCanvasElement>("map"), {
    grid: room.grid,
    heat: layers.heat && room.cdp ? room.cdp : undefined,
    path: scene.paths,
    agents: scene.agents,
    labels: true,
  });
  $("map-legend").textContent = mapLegend(room, layers);
}
