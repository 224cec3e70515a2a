// The cdp-server protocol, mirrored from session/include/cdp/session/protocol.hpp (the one
// definition; docs/protocol.md shows every message). Only the shapes the web client reads or
// writes are typed here; a field the server adds later is ignored, not an error.

export const PROTOCOL_VERSION = 1;

export type Heading = "E" | "NE" | "N" | "NW" | "W" | "SW" | "S" | "SE";
export type Action = "stay" | Heading;
export type Role = "hider" | "inspector" | "spectator";

// Headings in the engine's order: 45 degrees each, counter-clockwise from east (rows grow
// downwards, so N is row - 1).
export const HEADINGS: readonly Heading[] = ["E", "NE", "N", "NW", "W", "SW", "S", "SE"];

export function headingDegrees(h: Heading): number {
  return 45 * HEADINGS.indexOf(h);
}

// The cell offset [drow, dcol] of one move towards h.
export function headingOffset(h: Heading): [number, number] {
  const rad = (headingDegrees(h) * Math.PI) / 180;
  return [0 - Math.round(Math.sin(rad)), Math.round(Math.cos(rad))]; // 0 - x: never -0
}

// The heading `steps` eighths of a turn counter-clockwise from h (negative: clockwise).
export function rotateHeading(h: Heading, steps: number): Heading {
  const i = HEADINGS.indexOf(h);
  return HEADINGS[(((i + steps) % 8) + 8) % 8];
}

export interface Pose {
  row: number;
  col: number;
  heading: Heading;
}

export type CellRC = [number, number];

export interface FieldOfView {
  angle: number; // degrees, the whole cone
  range: number; // cells, Euclidean
}

export interface MapObject {
  name: string;
  symbol: string;
  cells: CellRC[];
}

export interface HidingSpot {
  name: string;
  cell: CellRC;
  object: string;
}

// The map as the server sends it: with the layout (grid, legend, objects, spots) unless the room
// hides the map from the hider, then only its size and the cone.
export interface MapInfo {
  name: string;
  rows: number;
  cols: number;
  cell_size: number;
  connectivity: number;
  field_of_view: FieldOfView;
  grid?: string[];
  legend?: Record<string, string>;
  objects?: MapObject[];
  hiding_spots?: HidingSpot[];
}

export type RoomStatus = "waiting" | "running" | "paused" | "hider_away" | "ended";
export type Outcome = "caught" | "escaped" | "abandoned";

export interface Welcome {
  type: "welcome";
  version: number;
  role: Role;
  room: string;
  status: RoomStatus;
  step_limit: number;
  step_period_ms: number;
  show_map: boolean;
  map: MapInfo;
  your_strategy?: string; // the hider's only: the strategy it is asked to follow
  resume_token?: string; // the hider's only
  method?: string; // the inspector's only, as are the two below
  hider_strategy?: string;
  strategies?: string[];
  // The inspector's only, once the game has played its start: every step so far, in order, so
  // that an inspector who joins late or reloads draws the belief's history and the decision
  // times from step 0. `belief` is in the order of `strategies`; `mode` is inspect's ("start"
  // for step 0, which has no decision behind it).
  history?: { step: number; belief: number[]; planning_ms: number; mode: string; overrun: boolean }[];
}

export interface State {
  type: "state";
  step: number;
  step_limit: number;
  status: RoomStatus;
  hider: Pose;
  view: CellRC[];
  seeker?: Pose; // only while the seeker is in the hider's cone
  blocked_in_view?: [number, number, string][]; // only when the map is hidden
}

export interface CostParts {
  cdp_distance: number;
  task: number;
  cone_steps: number;
  end_depth: number;
  caught: boolean;
  value: number;
  // cdp-watch's parts; absent from plans logged before it, and 0/false for the other methods.
  watch_steps?: number; // predicted steps on which the seeker sees the hider unseen
  entropy?: number; // the belief's entropy after each step's predicted observation, summed, milli-nats
  intercept?: boolean; // the end distance is the time to intercept the strategy's predicted path
}

export interface TreeNode {
  parent: number; // index into the tree, -1 for the root
  depth: number;
  action: Action;
  seeker: Pose;
  hider: Pose[]; // the predicted hider pose under each strategy, in the belief's order
  cost: number;
  chosen: boolean;
  parts?: CostParts;
  // cdp-watch: this step's predicted observation under the chosen strategy.
  watched?: boolean; // the seeker sees the hider here while the hider does not see it
  entropy_after?: number; // the belief's entropy (nats) after that observation alone
}

export interface StrategyPlan {
  strategy: string;
  cost: number;
  actions: Action[];
  parts: CostParts;
}

export interface Plan {
  action: Action;
  strategy: string;
  cost: number;
  queue: Action[];
  expanded: number;
  critical_in_radius: CellRC[];
  strategies: StrategyPlan[];
  tree: TreeNode[];
}

export interface BeliefEntry {
  strategy: string;
  p: number;
}

export interface Inspect {
  type: "inspect";
  step: number;
  step_limit: number;
  status: RoomStatus;
  hider: Pose;
  seeker: Pose;
  hider_sees_seeker: boolean;
  seeker_sees_hider: boolean;
  hider_action?: Action;
  seeker_action?: Action;
  hider_input?: Action;
  belief: BeliefEntry[];
  mode: "start" | "plan" | "queue" | "explore" | "random" | string;
  planning_ms: number;
  overrun: boolean;
  plan: Plan | null;
}

export interface CdpMapMessage {
  type: "cdp_map";
  theta: number;
  radius: number;
  divergence: [number, number, number][];
  critical: CellRC[];
}

export interface End {
  type: "end";
  outcome: Outcome;
  step: number;
}

export interface ErrorMessage {
  type: "error";
  code: string;
  message: string;
}

export type ServerMessage =
  | Welcome
  | State
  | Inspect
  | CdpMapMessage
  | End
  | ErrorMessage
  | { type: "pong" };

export interface Hello {
  type: "hello";
  version: number;
  role: Role;
  room: string;
  token?: string;
  resume?: string;
}

export type ClientMessage =
  | Hello
  // shown_ms, pressed_ms: when this step's state was drawn and the key pressed (performance.now()).
  | { type: "action"; step: number; action: Action; shown_ms?: number; pressed_ms?: number }
  | { type: "control"; command: "pause" | "resume" | "step" }
  | { type: "ping" };

// The seekers a room can have (seeker_methods() on the server): the paper's method, its two
// baselines, and cdp with the watch terms.
export type SeekerMethod = "cdp" | "distance" | "random" | "cdp-watch";

// POST /api/rooms and GET /api/maps, GET /api/rooms.
export interface RoomRequest {
  map: string;
  method?: SeekerMethod;
  hider?: "person" | "simulated";
  strategy?: string;
  participant?: string;
  step_period_ms?: number;
  step_limit?: number;
  seed?: number;
  show_map?: boolean;
  seeker?: SeekerSettings;
}

// A room's seeker settings (docs/protocol.md); what is absent keeps the server's.
export interface SeekerSettings {
  horizon?: number;
  lambda_cdp?: number;
  lambda_task?: number;
  cdp_radius?: number;
  approach?: number;
  cone_penalty?: number;
  likelihood?: "state" | "action";
  switching?: number;
  belief_floor?: number;
}

export interface RoomInfo extends Required<Omit<RoomRequest, "participant" | "seed">> {
  code: string;
  participant: string;
  seed: number;
  websocket: string;
}

export interface MapSummary {
  name: string;
  description: string;
  rows: number;
  cols: number;
  strategies: string[];
}

export interface RoomListing {
  code: string;
  map: string;
  method: string;
  hider: "person" | "simulated";
  status: RoomStatus;
  step: number;
  step_limit: number;
  step_period_ms: number;
  hider_connected: boolean;
  spectators: number;
  inspectors: number;
  session?: number; // the session log's id, once the session has started
  outcome?: Outcome; // once the game has ended
}
