// Small messages for the inspector's unit tests: a 3x3 room with two strategies, "a" and "b",
// and a plan whose chosen path goes east twice.

import type { Inspect, Plan, Pose, TreeNode, Welcome } from "../protocol";
import { emptyRoom, isReady, recordInspect, recordWelcome } from "./state";
import type { Room } from "./state";

export const pose = (row: number, col: number): Pose => ({ row, col, heading: "E" });

export const welcome = (extra: Partial<Welcome> = {}): Welcome => ({
  type: "welcome", version: 1, role: "inspector", room: "ROOM", status: "running", step_limit: 50,
  step_period_ms: 500, show_map: true, method: "cdp", hider_strategy: "b", strategies: ["a", "b"],
  map: { name: "m", rows: 3, cols: 3, cell_size: 1, connectivity: 8, field_of_view: { angle: 90, range: 4 },
         grid: ["...", "...", "..."] },
  ...extra,
});

const node = (parent: number, depth: number, col: number, cost: number, chosen: boolean): TreeNode => ({
  parent, depth, action: "E", seeker: pose(0, col), hider: [pose(2, col), pose(1, col)], cost, chosen,
});

// now -> E (chosen) -> E (chosen); now -> stay
export const plan = (extra: Partial<Plan> = {}): Plan => ({
  action: "E", strategy: "b", cost: 1.5, queue: ["E"], expanded: 12, critical_in_radius: [], strategies: [],
  tree: [node(-1, 0, 0, 1.5, true), node(0, 1, 1, 1.5, true), node(1, 2, 2, 1.5, true), node(0, 1, 0, 3, false)],
  ...extra,
});

export const inspect = (step: number, extra: Partial<Inspect> = {}): Inspect => ({
  type: "inspect", step, step_limit: 50, status: "running", hider: pose(2, 2), seeker: pose(0, 0),
  hider_sees_seeker: false, seeker_sees_hider: true, belief: [{ strategy: "a", p: 0.25 }, { strategy: "b", p: 0.75 }],
  mode: "plan", planning_ms: 2, overrun: false, plan: null, ...extra,
});

// A room welcomed and then sent these inspect messages, in order.
export function roomAfter(...messages: Inspect[]): Room {
  const s = emptyRoom();
  recordWelcome(s, welcome());
  for (const m of messages) recordInspect(s, m);
  if (!isReady(s)) throw new Error("not welcomed");
  return s;
}
