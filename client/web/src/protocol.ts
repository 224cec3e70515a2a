// The cdp-server protocol, mirrored from session/include/cdp/session/protocol.hpp (the one
// definition; docs/protocol.md shows every message). Only the shapes the web client reads or
// writes are typed here; a field the server adds later is ignored, not an error.

export const PROTOCOL_VERSION = 1;

export type Heading = "E" | "NE" | "N" | "NW" | "W" | "SW" | "S" | "SE";
export type Action = "stay" | Heading;
export type Role = "hider" | "inspector" | "spectator";

// The seeker's actions in the planner's order (stay first, then counter-clockwise from east): the
// order of a tree's children and of the levels of a `subtree` answer.
export const ACTIONS: readonly Action[] = ["stay", "E", "NE", "N", "NW", "W", "SW", "S", "SE"];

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
  // Not sent today: an answer to a debugger question that names it would let the page tell which
  // question failed; without it the page takes the oldest one waiting (debugger.ts).
  id?: number;
}

export type ServerMessage =
  | Welcome
  | State
  | Inspect
  | CdpMapMessage
  | End
  | ErrorMessage
  | DebuggerReply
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
  | DebuggerQuestion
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
  lambda_watch?: number; // cdp-watch's lambda3
  intercept_belief?: number; // cdp-watch's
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

// ---------------------------------------------------------------------------------------------
// The planner debugger (docs/protocol.md, "The planner debugger"): the inspector's questions about
// one decision of the game, each with an `id` its answer repeats, and the room's breakpoints.

export type WhatIfMethod = "cdp" | "distance" | "cdp-watch";
export const WHAT_IF_METHODS: readonly WhatIfMethod[] = ["cdp", "distance", "cdp-watch"];

export type BreakpointKind = "cdp_changed_action" | "entropy_below" | "sees_hider_on_cdp" | "over_budget" | "catch_missed";
export const BREAKPOINT_KINDS: readonly BreakpointKind[] = [
  "cdp_changed_action", "entropy_below", "sees_hider_on_cdp", "over_budget", "catch_missed",
];

export type Breakpoint =
  | { when: "cdp_changed_action" }
  | { when: "entropy_below"; nats: number }
  | { when: "sees_hider_on_cdp" }
  | { when: "over_budget"; ms: number }
  | { when: "catch_missed" };

export type DebuggerQuestion =
  | { type: "decision"; id: number; step: number }
  | { type: "open"; id: number; step: number; path: Action[]; depth?: number; max_nodes?: number }
  | { type: "what_if"; id: number; step: number; method?: WhatIfMethod; seeker?: SeekerSettings }
  | { type: "case"; id: number; step: number }
  | BreakpointsMessage;

// The room's breakpoints: a `set` the inspector sends, and the set the server sends every
// inspector back (the same shape both ways).
export interface BreakpointsMessage {
  type: "breakpoints";
  set: Breakpoint[];
}

// `decision`: the decision as its inspect showed it; the belief (after the step's update) is in
// the order of `strategies`.
export interface DecisionReply {
  type: "decision";
  id: number;
  step: number;
  seeker: Pose;
  hider: Pose;
  belief: number[];
  planning_ms: number;
  plan: Plan;
}

// One strategy at a node of the literal tree: the hider's predicted pose, whether the step into
// the node catches it, and its best branch through the node (the parts and Eq. 2's C_pi), with
// that branch's next action (null at a leaf or a catch).
export interface NodeStrategy {
  hider: Pose;
  caught: boolean;
  next: Action | null;
  cost: number;
  best: CostParts;
}

// The branch ended in a catch above this node under this strategy.
export interface EndedStrategy {
  ended: true;
}

export interface SubtreeNode {
  path: Action[]; // the seeker's actions from the decision's state, [] for the root
  parent: number; // into the answer's nodes, -1 for the opened node
  depth: number;
  action: Action | null; // the last of `path`; the root's is the tree's "stay", or null
  seeker: Pose;
  chosen: boolean; // on the plan's chosen branch
  children: number; // legal seeker actions below (0 at the horizon, or where every branch ended)
  strategies: (NodeStrategy | EndedStrategy)[]; // in the order of `strategies`
}

export interface SubtreeReply {
  type: "subtree";
  id: number;
  step: number;
  horizon: number;
  path: Action[];
  truncated: boolean;
  expanded: number;
  ms: number;
  nodes: SubtreeNode[]; // breadth first, the opened node first
}

// A first action scored under one settings: its best branch under the strategy that settings'
// plan chose.
export interface ChoiceScore {
  strategy: string;
  cost: number;
  parts: CostParts;
}

export interface CompareRow {
  action: Action;
  room: ChoiceScore;
  what_if: ChoiceScore;
}

export interface WhatIfReply {
  type: "what_if";
  id: number;
  step: number;
  method: WhatIfMethod;
  // Every setting the what-if planned with, as the session log's config has them: by dotted name
  // ({"rhp.horizon": 8}) or nested ({"rhp": {"horizon": 8}}); the page only shows them.
  config: { [key: string]: JsonValue };
  plan: Plan;
  compare: CompareRow[]; // the room's first action, then the what-if's (one entry when the same)
}

export type JsonValue = null | boolean | number | string | JsonValue[] | { [key: string]: JsonValue };

// A decision as a file (docs/method.md, "A decision as a test case"): passed through whole.
export interface DecisionCase {
  format: "cdp-decision-case";
  version: number;
  [key: string]: JsonValue;
}

export interface CaseReply {
  type: "case";
  id: number;
  step: number;
  case: DecisionCase;
}

export interface BreakMessage {
  type: "break";
  step: number;
  when: BreakpointKind;
  message: string;
}

export type DebuggerReply = DecisionReply | SubtreeReply | WhatIfReply | CaseReply | BreakpointsMessage | BreakMessage;
export const DEBUGGER_REPLY_TYPES: readonly DebuggerReply["type"][] = ["decision", "subtree", "what_if", "case", "breakpoints", "break"];

export function isDebuggerReply(msg: { type: string }): boolean {
  return (DEBUGGER_REPLY_TYPES as readonly string[]).includes(msg.type);
}

// ---------------------------------------------------------------------------------------------
// Reading the debugger's answers. The page acts on them (grafts nodes under paths, names files
// after them), so each is read strictly, as the server reads a client's messages: every field the
// page uses is there and of its kind, integers are integers (not 1.5, not -0), the actions and
// methods are known ones, and a subtree's nodes hang together. What is wrong is named by its path
// ("$.nodes[3].seeker.heading"). A field the page does not know is passed over, as elsewhere in
// this file: the server may add one.

export class WireError extends Error {}

type Obj = Record<string, unknown>;

function describe(v: unknown): string {
  if (v === undefined) return "nothing";
  if (v === null) return "null";
  if (Array.isArray(v)) return "an array";
  return typeof v === "object" ? "an object" : `${typeof v} ${JSON.stringify(v)}`;
}

function expected(path: string, what: string, v: unknown): never {
  throw new WireError(`${path}: expected ${what}, got ${describe(v)}`);
}

function readObject(v: unknown, path: string): Obj {
  return typeof v === "object" && v !== null && !Array.isArray(v) ? (v as Obj) : expected(path, "an object", v);
}

function readArray<T>(v: unknown, path: string, item: (x: unknown, path: string) => T): T[] {
  if (!Array.isArray(v)) return expected(path, "an array", v);
  return v.map((x, i) => item(x, `${path}[${i}]`));
}

function readInt(v: unknown, path: string, lo = 0, hi = 2 ** 31 - 1): number {
  if (typeof v !== "number" || !Number.isInteger(v) || Object.is(v, -0)) return expected(path, "an integer", v);
  if (v < lo || v > hi) throw new WireError(`${path}: must be between ${lo} and ${hi}, not ${v}`);
  return v;
}

function readNumber(v: unknown, path: string): number {
  return typeof v === "number" && Number.isFinite(v) ? v : expected(path, "a number", v);
}

function readBool(v: unknown, path: string): boolean {
  return typeof v === "boolean" ? v : expected(path, "true or false", v);
}

function readString(v: unknown, path: string): string {
  return typeof v === "string" ? v : expected(path, "a string", v);
}

function readOneOf<T extends string>(v: unknown, path: string, values: readonly T[]): T {
  return typeof v === "string" && (values as readonly string[]).includes(v) ? (v as T) : expected(path, values.join(" | "), v);
}

const readAction = (v: unknown, path: string): Action => readOneOf(v, path, ACTIONS);

function readPose(v: unknown, path: string): Pose {
  const o = readObject(v, path);
  return { row: readInt(o.row, `${path}.row`), col: readInt(o.col, `${path}.col`), heading: readOneOf(o.heading, `${path}.heading`, HEADINGS) };
}

function readCell(v: unknown, path: string): CellRC {
  if (!Array.isArray(v) || v.length !== 2) return expected(path, "[row, col]", v);
  const [row, col] = readArray(v, path, readInt);
  return [row, col];
}

// A plan's cost parts. cdp-watch's parts may be missing (plans from before it), and so may
// `caught`, which a node's `best` carries beside its strategy's own `caught`; either is read as
// its default, as docs/protocol.md says a reader does.
function readParts(v: unknown, path: string): CostParts {
  const o = readObject(v, path);
  const int = (k: string) => readInt(o[k], `${path}.${k}`, -(2 ** 31), 2 ** 31 - 1);
  const parts: CostParts = {
    cdp_distance: int("cdp_distance"), task: int("task"), cone_steps: int("cone_steps"), end_depth: int("end_depth"),
    caught: o.caught === undefined ? false : readBool(o.caught, `${path}.caught`), value: readNumber(o.value, `${path}.value`),
  };
  if (o.watch_steps !== undefined) parts.watch_steps = int("watch_steps");
  if (o.entropy !== undefined) parts.entropy = readNumber(o.entropy, `${path}.entropy`);
  if (o.intercept !== undefined) parts.intercept = readBool(o.intercept, `${path}.intercept`);
  return parts;
}

function readTreeNode(v: unknown, path: string): TreeNode {
  const o = readObject(v, path);
  const node: TreeNode = {
    parent: readInt(o.parent, `${path}.parent`, -1), depth: readInt(o.depth, `${path}.depth`),
    action: readAction(o.action, `${path}.action`), seeker: readPose(o.seeker, `${path}.seeker`),
    hider: readArray(o.hider, `${path}.hider`, readPose), cost: readNumber(o.cost, `${path}.cost`),
    chosen: readBool(o.chosen, `${path}.chosen`),
  };
  if (o.parts !== undefined) node.parts = readParts(o.parts, `${path}.parts`);
  if (o.watched !== undefined) node.watched = readBool(o.watched, `${path}.watched`);
  if (o.entropy_after !== undefined) node.entropy_after = readNumber(o.entropy_after, `${path}.entropy_after`);
  return node;
}

function readStrategyPlan(v: unknown, path: string): StrategyPlan {
  const o = readObject(v, path);
  return {
    strategy: readString(o.strategy, `${path}.strategy`), cost: readNumber(o.cost, `${path}.cost`),
    actions: readArray(o.actions, `${path}.actions`, readAction), parts: readParts(o.parts, `${path}.parts`),
  };
}

// A plan "as in inspect". Its tree's parents must come before their children, as the tree panel
// reads them.
function readPlan(v: unknown, path: string): Plan {
  const o = readObject(v, path);
  const tree = readArray(o.tree, `${path}.tree`, readTreeNode);
  tree.forEach((n, i) => {
    if ((i === 0) !== (n.parent === -1) || n.parent >= i) throw new WireError(`${path}.tree[${i}].parent: ${n.parent} is not an earlier node`);
  });
  return {
    action: readAction(o.action, `${path}.action`), strategy: readString(o.strategy, `${path}.strategy`),
    cost: readNumber(o.cost, `${path}.cost`), queue: readArray(o.queue, `${path}.queue`, readAction),
    expanded: readInt(o.expanded, `${path}.expanded`, 0, Number.MAX_SAFE_INTEGER),
    critical_in_radius: readArray(o.critical_in_radius, `${path}.critical_in_radius`, readCell),
    strategies: readArray(o.strategies, `${path}.strategies`, readStrategyPlan), tree,
  };
}

// The id and step every answer repeats.
function readHead(o: Obj): { id: number; step: number } {
  return { id: readInt(o.id, "$.id"), step: readInt(o.step, "$.step") };
}

function readDecision(o: Obj): DecisionReply {
  const belief = readArray(o.belief, "$.belief", readNumber);
  return {
    type: "decision", ...readHead(o), seeker: readPose(o.seeker, "$.seeker"), hider: readPose(o.hider, "$.hider"),
    belief, planning_ms: readNumber(o.planning_ms, "$.planning_ms"), plan: readPlan(o.plan, "$.plan"),
  };
}

function readNodeStrategy(v: unknown, path: string): NodeStrategy | EndedStrategy {
  const o = readObject(v, path);
  if (o.ended !== undefined) {
    if (o.ended !== true) return expected(`${path}.ended`, "true", o.ended);
    return { ended: true };
  }
  return {
    hider: readPose(o.hider, `${path}.hider`), caught: readBool(o.caught, `${path}.caught`),
    next: o.next === null ? null : readAction(o.next, `${path}.next`), cost: readNumber(o.cost, `${path}.cost`),
    best: readParts(o.best, `${path}.best`),
  };
}

function readSubtreeNode(v: unknown, path: string): SubtreeNode {
  const o = readObject(v, path);
  return {
    path: readArray(o.path, `${path}.path`, readAction), parent: readInt(o.parent, `${path}.parent`, -1),
    depth: readInt(o.depth, `${path}.depth`), action: o.action === null ? null : readAction(o.action, `${path}.action`),
    seeker: readPose(o.seeker, `${path}.seeker`), chosen: readBool(o.chosen, `${path}.chosen`),
    children: readInt(o.children, `${path}.children`, 0, ACTIONS.length),
    strategies: readArray(o.strategies, `${path}.strategies`, readNodeStrategy),
  };
}

const samePath = (a: readonly Action[], b: readonly Action[]) => a.length === b.length && a.every((x, i) => x === b[i]);

// The nodes are grafted by their paths, so the paths must be what the parents say: the opened
// node first, at the answer's path, and every other node one action below an earlier one.
function checkSubtreeShape(path: Action[], nodes: SubtreeNode[]): void {
  nodes.forEach((n, i) => {
    const at = `$.nodes[${i}]`;
    if (n.depth !== n.path.length) throw new WireError(`${at}.depth: ${n.depth} is not its path's length ${n.path.length}`);
    if (i === 0) {
      if (n.parent !== -1 || !samePath(n.path, path)) throw new WireError(`${at}: the first node must be the opened one, at $.path`);
      return;
    }
    if (n.parent < 0 || n.parent >= i) throw new WireError(`${at}.parent: ${n.parent} is not an earlier node`);
    const up = nodes[n.parent].path;
    if (n.path.length !== up.length + 1 || !samePath(n.path.slice(0, -1), up) || n.action !== n.path[n.path.length - 1])
      throw new WireError(`${at}.path: not one action below its parent's`);
  });
}

function readSubtree(o: Obj): SubtreeReply {
  const path = readArray(o.path, "$.path", readAction);
  const nodes = readArray(o.nodes, "$.nodes", readSubtreeNode);
  if (nodes.length === 0) throw new WireError("$.nodes: expected the opened node at least");
  checkSubtreeShape(path, nodes);
  return {
    type: "subtree", ...readHead(o), horizon: readInt(o.horizon, "$.horizon", 1, 12), path,
    truncated: readBool(o.truncated, "$.truncated"), expanded: readInt(o.expanded, "$.expanded", 0, Number.MAX_SAFE_INTEGER),
    ms: readNumber(o.ms, "$.ms"), nodes,
  };
}

function readChoiceScore(v: unknown, path: string): ChoiceScore {
  const o = readObject(v, path);
  return { strategy: readString(o.strategy, `${path}.strategy`), cost: readNumber(o.cost, `${path}.cost`), parts: readParts(o.parts, `${path}.parts`) };
}

function readCompareRow(v: unknown, path: string): CompareRow {
  const o = readObject(v, path);
  return { action: readAction(o.action, `${path}.action`), room: readChoiceScore(o.room, `${path}.room`), what_if: readChoiceScore(o.what_if, `${path}.what_if`) };
}

// Whatever JSON.parse made of an object is JSON: only its being an object is checked.
const readConfig = (v: unknown, path: string) => readObject(v, path) as { [key: string]: JsonValue };

function readWhatIf(o: Obj): WhatIfReply {
  const compare = readArray(o.compare, "$.compare", readCompareRow);
  if (compare.length < 1 || compare.length > 2) throw new WireError(`$.compare: expected one or two first actions, got ${compare.length}`);
  const plan = readPlan(o.plan, "$.plan");
  if (!compare.some((c) => c.action === plan.action)) throw new WireError(`$.compare: the what-if's action ${plan.action} is not compared`);
  return {
    type: "what_if", ...readHead(o), method: readOneOf(o.method, "$.method", WHAT_IF_METHODS),
    config: readConfig(o.config, "$.config"), plan, compare,
  };
}

function readCase(o: Obj): CaseReply {
  const c = readObject(o.case, "$.case");
  if (c.format !== "cdp-decision-case") return expected("$.case.format", '"cdp-decision-case"', c.format);
  readInt(c.version, "$.case.version", 1);
  return { type: "case", ...readHead(o), case: c as DecisionCase };
}

function readBreakpoint(v: unknown, path: string): Breakpoint {
  const o = readObject(v, path);
  const when = readOneOf(o.when, `${path}.when`, BREAKPOINT_KINDS);
  if (when === "entropy_below") return { when, nats: readNumber(o.nats, `${path}.nats`) };
  if (when === "over_budget") return { when, ms: readNumber(o.ms, `${path}.ms`) };
  return { when };
}

function readBreak(o: Obj): BreakMessage {
  return {
    type: "break", step: readInt(o.step, "$.step"), when: readOneOf(o.when, "$.when", BREAKPOINT_KINDS),
    message: readString(o.message, "$.message"),
  };
}

// One of the debugger's answers from the server, read strictly; throws WireError naming what is
// wrong.
export function readDebuggerReply(value: unknown): DebuggerReply {
  const o = readObject(value, "$");
  switch (o.type) {
    case "decision":
      return readDecision(o);
    case "subtree":
      return readSubtree(o);
    case "what_if":
      return readWhatIf(o);
    case "case":
      return readCase(o);
    case "breakpoints":
      return { type: "breakpoints", set: readArray(o.set, "$.set", readBreakpoint) };
    case "break":
      return readBreak(o);
    default:
      return expected("$.type", DEBUGGER_REPLY_TYPES.join(" | "), o.type);
  }
}
