#pragma once
// The wire protocol between cdp-server and its clients (the web client, the desktop client, the
// tests): JSON text messages over one WebSocket, each an object with a "type". This header is
// the one definition; docs/protocol.md shows every message with an example, and the web client
// mirrors it in TypeScript.
//
// The first exchange carries the version: the client's `hello` names kProtocolVersion, the
// server answers `welcome` (or `error` "unsupported_version" and closes).
//
// Client -> server:   hello, action, control, ping
// Server -> client:   welcome, state (hider, spectators), inspect and cdp_map (inspector),
//                     end, error, pong
//
// The parsers never throw on bad input: they return the typed message or a ProtocolError with a
// code (a stable word a client can switch on) and a readable text that names the field.
//
// What each role is sent is the server's anti-cheat rule: the hider and the spectators get
// StateMessage, which holds the seeker's pose only while it is in the hider's cone; the belief,
// the plan and the CDP map go to the inspector alone (InspectMessage, cdp_map_message).

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "cdp/game/match.hpp"
#include "cdp/planning/plan.hpp"
#include "cdp/planning/seeker_settings.hpp"
#include "cdp/world/map.hpp"

namespace cdp {
class PolicyBank;
class CdpMap;
class World;
}  // namespace cdp

namespace cdp::session {

inline constexpr int kProtocolVersion = 1;

enum class Role { Hider, Inspector, Spectator };
std::string_view role_name(Role r);
std::optional<Role> parse_role(std::string_view name);

// Every error a client can be sent; error_code_name() is the word on the wire.
enum class ErrorCode {
  BadJson,             // "bad_json": not JSON, not a JSON object, or a binary frame
  UnknownType,         // "unknown_type": a "type" this server does not know
  BadField,            // "bad_field": a field missing, of the wrong kind or out of range
  UnsupportedVersion,  // "unsupported_version": hello with another protocol version (then closed)
  UnknownRoom,         // "unknown_room": no room with that code
  UnknownMap,          // "unknown_map": room creation with a map the server does not have
  Unauthorized,        // "unauthorized": inspector without the right token (then closed)
  RoleTaken,           // "role_taken": the room already has its hider (or a simulated one)
  BadResume,           // "bad_resume": a resume token that is not this room's hider's
  NotJoined,           // "not_joined": action or control before a welcome
  AlreadyJoined,       // "already_joined": a second hello on one connection
  OutOfTurn,           // "out_of_turn": an action with the wrong step number, or not from the hider
  IllegalMove,         // "illegal_move": the move is not legal from the hider's cell
  Forbidden,           // "forbidden": control from anyone but an inspector
  RateLimited,         // "rate_limited": too many messages per second; the message was dropped
  GameOver,            // "game_over": the game has ended
  NoDecision,          // "no_decision": a debugger question about a step the seeker did not plan
  Internal,            // "internal": the server failed (e.g. the session log could not be written)
  NotFound,            // "not_found": HTTP only: no such endpoint or file
  BadRequest,  // "bad_request": HTTP only: a method the endpoint does not take, a body too large
  ServerBusy,  // "server_busy": HTTP only: the server has as many connections open as it takes
};
std::string_view error_code_name(ErrorCode c);
// The errors after which the server closes the WebSocket (close code 1008, policy): the client
// does not speak this protocol (unsupported_version) or failed the inspector's token
// (unauthorized). After every other error the connection carries on.
bool error_closes_connection(ErrorCode c);

struct ProtocolError {
  ErrorCode code = ErrorCode::BadJson;
  std::string message;
};

// Either a value or the error that stopped parsing.
template <typename T>
class Parsed {
 public:
  Parsed(T value) : v_(std::move(value)) {}              // NOLINT: implicit on purpose
  Parsed(ProtocolError error) : v_(std::move(error)) {}  // NOLINT
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  const T& value() const { return std::get<0>(v_); }
  T& value() { return std::get<0>(v_); }
  const ProtocolError& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, ProtocolError> v_;
};

// ---- client -> server ------------------------------------------------------------------------

// {"type":"hello","version":1,"role":"hider","room":"KQWZ","token":"...","resume":"..."}
struct Hello {
  int version = kProtocolVersion;
  Role role = Role::Spectator;
  std::string room;
  std::optional<std::string> token;   // the inspector token
  std::optional<std::string> resume;  // a resume token from an earlier welcome
};

// {"type":"action","step":12,"action":"NE"}: the hider's move answering the state of that step
// (the state's "step", the number of steps played so far).
struct ActionInput {
  int step = 0;
  Action action = Action::Stay;
  // When the client drew the state of this step and when the key was pressed, in milliseconds
  // of the page's clock (performance.now()); optional, logged for the study's reaction times.
  std::optional<double> shown_ms;
  std::optional<double> pressed_ms;
};

enum class ControlCommand { Pause, Resume, Step };
std::string_view control_name(ControlCommand c);

// {"type":"control","command":"pause"}: inspector only.
struct Control {
  ControlCommand command = ControlCommand::Pause;
};

// {"type":"ping"}: answered with {"type":"pong"}.
struct Ping {};

// The planner debugger's questions about a decision (docs/protocol.md, "The planner
// debugger"): inspector only, each answered by a message of its own, none touching the game.
enum class QuestionKind { Decision, Open, WhatIf, Case };
std::string_view question_name(QuestionKind k);  // "decision", "open", "what_if", "case"

inline constexpr int kMaxSubtreeNodes = 5000;

// {"type":"open","id":4,"step":12,"path":["N","NW"],"depth":2,"max_nodes":500}, and the others
// with their fields: {"type":"decision"|"case","id","step"};
// {"type":"what_if","id","step","method","seeker":{...}}.
struct Question {
  QuestionKind kind = QuestionKind::Decision;
  int id = 0;
  int step = 0;
  SubtreeQuery open;                  // Open: the node's path, the depth and the node count
  std::optional<std::string> method;  // WhatIf: a planning method; none: the room's
  std::map<std::string, SettingValue> seeker;  // WhatIf: settings by room name
};

// When a room pauses itself for the inspector.
enum class BreakWhen { CdpChangedAction, EntropyBelow, SeesHiderOnCdp, OverBudget, CatchMissed };
// "cdp_changed_action", "entropy_below", "sees_hider_on_cdp", "over_budget", "catch_missed"
std::string_view break_when_name(BreakWhen w);
struct Breakpoint {
  BreakWhen when = BreakWhen::CdpChangedAction;
  double value = 0;  // entropy_below: nats; over_budget: ms; unused otherwise
  friend bool operator==(const Breakpoint&, const Breakpoint&) = default;
};
// {"type":"breakpoints","set":[{"when":"entropy_below","nats":0.5}, ...]}: the room's whole set.
struct Breakpoints {
  std::vector<Breakpoint> set;
  friend bool operator==(const Breakpoints&, const Breakpoints&) = default;
};

using ClientMessage = std::variant<Hello, ActionInput, Control, Ping, Question, Breakpoints>;

// Strict, as is parse_room_request (docs/protocol.md, "Strictness"): the text must be one JSON
// object with no key given twice (bad_json, bad_field); an unknown field is bad_field naming it;
// an integer field takes an integer written as one (1.0, 1e0 and -0 are bad_field). A hello's
// version is read first: missing, not an integer or not kProtocolVersion is unsupported_version;
// an inspector's token that is not a string is unauthorized. A parsed Hello's version is
// kProtocolVersion.
Parsed<ClientMessage> parse_client_message(std::string_view text) noexcept;

// The client's messages as a client sends them (the desktop client, the tests);
// parse_client_message() reads them back to the same fields.
nlohmann::json to_json(const Hello& m);
nlohmann::json to_json(const ActionInput& m);
nlohmann::json to_json(const Control& m);
nlohmann::json to_json(const Question& m);
nlohmann::json to_json(const Breakpoints& m);
nlohmann::json ping_message();

// ---- room creation (POST /api/rooms) ---------------------------------------------------------

enum class HiderKind { Person, Simulated };
std::string_view hider_kind_name(HiderKind k);

// The seeker's settings for one room (POST /api/rooms, "seeker"): the settings of
// cdp/planning/seeker_settings.hpp that have a room name, each optional: an absent one keeps the
// server's (the paper's values unless the server was started otherwise). Read by the settings'
// codec, so a room takes the names and ranges a log and cdp-sim take. Eq. 1's theta is not among
// them: a map's CDP map is built once and shared by all its rooms.
struct SeekerSettings {
  std::map<std::string, SettingValue> given;  // by room name
  friend bool operator==(const SeekerSettings&, const SeekerSettings&) = default;
};
nlohmann::json to_json(const SeekerSettings& s);  // only the fields given
// Sets the given settings in `config`.
void apply_seeker_settings(const SeekerSettings& settings, SeekerConfig& config);
// Every setting a room can set, as `config` has it: what a room reports it plays with.
SeekerSettings seeker_settings_of(const SeekerConfig& config);

// The body of POST /api/rooms. Unknown fields are refused, so that a misspelt field does not
// silently fall back to its default.
struct RoomRequest {
  std::string map;                      // required: a map's name
  std::string method = "cdp";           // cdp, distance, random
  HiderKind hider = HiderKind::Person;  // "person" or "simulated"
  std::string strategy;     // required for a simulated hider; what a person is asked to follow
  std::string participant;  // the participant id
  int step_period_ms = -1;  // 0: lock-step; -1 (absent): 0 for a person, 200 for a simulated hider
  int step_limit = -1;      // -1 (absent): the map's (its file's step_limit, else the paper's 100)
  std::optional<std::uint64_t> seed;  // absent: drawn from std::random_device (and logged)
  bool show_map = true;               // may the hider see the static top-down layout?
  SeekerSettings seeker;              // the seeker's settings for this room

  int period_ms() const {
    return step_period_ms >= 0 ? step_period_ms : (hider == HiderKind::Person ? 0 : 200);
  }
};

inline constexpr int kMaxStepPeriodMs = 60'000;
using cdp::kMaxStepLimit;  // map.hpp

// Parses and checks the fields (not whether the map or the strategy exist: the server does that),
// by the rules of parse_client_message: no key twice, no unknown field, integers as integers.
Parsed<RoomRequest> parse_room_request(std::string_view body) noexcept;
// A request as the body parse_room_request reads back to the same request (the period as given
// or its default filled in).
nlohmann::json to_json(const RoomRequest& r);

// ---- the REST answers (GET /api/maps, POST /api/rooms, GET /api/rooms) -----------------------
//
// Written here rather than in the server so that they are held to golden files beside the
// WebSocket messages, which the web client's mirror of them is held to as well.

// One entry of GET /api/maps: {"name","description","rows","cols","strategies"}, the strategies
// being the hiding spots' names in the map file's order.
nlohmann::json map_summary_json(const Map& map);

// The answer to POST /api/rooms: the room as made, with what the request left to the server
// filled in.
struct RoomInfo {
  std::string code;
  RoomRequest request;     // its period_ms() is the answer's "step_period_ms"
  std::string strategy;    // the asked strategy's name, "" when none was asked
  std::uint64_t seed = 0;  // the seed used (drawn when the request had none)
  SeekerSettings seeker;   // every setting the room's seeker runs with
};
nlohmann::json to_json(const RoomInfo& r);

// One entry of GET /api/rooms: nothing that helps a hider (no strategy, no participant).
struct RoomListing {
  std::string code;
  std::string map;
  std::string method;
  std::string hider;   // person, simulated
  std::string status;  // waiting, running, paused, hider_away, ended
  int step = 0;
  int step_limit = 0;
  int step_period_ms = 0;
  bool hider_connected = false;
  int spectators = 0;
  int inspectors = 0;
  std::optional<std::string> outcome;   // once the game has ended
  std::optional<std::int64_t> session;  // the session log's id, once the session has started
};
nlohmann::json to_json(const RoomListing& r);

// ---- server -> client ------------------------------------------------------------------------

// {"row":3,"col":7,"heading":"NE"}
nlohmann::json pose_json(const Pose& p);
// [3,7]
nlohmann::json cell_json(const Cell& c);

// A welcome's "map": the size and field of view always; the layout (grid, legend, objects,
// hiding spots) only when the receiver may see it (has_layout()). The static layout is what the
// hider may know before it plays (when show_map is set): grid is one string a row in the map
// file's symbols ('.' floor, '#' wall, each object's symbol), legend maps symbol -> "floor",
// "wall" or the object's name.
struct MapLayout {
  struct Object {
    std::string name;
    char symbol = 'O';
    std::vector<Cell> cells;
    friend bool operator==(const Object&, const Object&) = default;
  };
  struct Spot {
    std::string name;
    Cell cell;
    std::string object;
    friend bool operator==(const Spot&, const Spot&) = default;
  };
  std::string name;
  int rows = 0;
  int cols = 0;
  double cell_size = 0;
  int connectivity = 8;
  FieldOfView field_of_view;
  std::vector<std::string> grid;  // rows x cols symbols; empty without the layout
  std::vector<std::pair<char, std::string>> legend;
  std::vector<Object> objects;
  std::vector<Spot> hiding_spots;

  bool has_layout() const { return !grid.empty(); }
  friend bool operator==(const MapLayout&, const MapLayout&) = default;
};
// The map as a welcome carries it: with the layout, or only the size and the field of view (for a
// hider that may not see the layout).
MapLayout map_layout(const Map& map, bool with_layout = true);
nlohmann::json to_json(const MapLayout& m);
// A cell's symbol in the map file's terms: '.' floor, '#' wall, or the object's symbol.
char map_symbol(const Map& map, Cell c);

// A plan as the inspector is sent it (plan_view): the planner's Plan with strategies named as in
// the bank and CDP nodes as cells.
struct PlanStrategyView {
  std::string strategy;
  double cost = 0;
  CostParts parts;
  std::vector<Action> actions;
  friend bool operator==(const PlanStrategyView&, const PlanStrategyView&) = default;
};
struct PlanNodeView {
  int parent = -1;  // an earlier node's index, -1 for the root (node 0)
  int depth = 0;
  Action action = Action::Stay;
  Pose seeker;
  std::vector<Pose> hider;  // predicted under each strategy, in the bank's order
  CostParts parts;
  double cost = 0;
  bool chosen = false;
  // cdp-watch's predicted observation here (PlanNode); false and 0 in logs from before it.
  bool watched = false;      // the seeker sees the hider while the hider does not see it
  double entropy_after = 0;  // the belief's entropy in nats after that observation
  friend bool operator==(const PlanNodeView&, const PlanNodeView&) = default;
};
struct PlanView {
  Action action = Action::Stay;
  std::string strategy;
  double cost = 0;
  std::vector<Action> queue;
  std::vector<PlanStrategyView> strategies;
  std::vector<PlanNodeView> tree;
  std::vector<Cell> critical_in_radius;
  long long expanded = 0;
  friend bool operator==(const PlanView&, const PlanView&) = default;
};
// The planner's output for the inspector: the chosen action and strategy, each strategy's cost,
// and the bounded tree (Plan::tree: the chosen path and the best alternatives to full depth).
PlanView plan_view(const Plan& plan, const PolicyBank& bank);
nlohmann::json to_json(const PlanView& p);

// One step of the game as the inspector saw it: for an inspector who joins late or reloads, the
// belief's history and the decisions' times it would have drawn had it watched from the start.
struct HistoryEntry {
  int step = 0;
  std::vector<double> belief;  // in the bank's order
  double planning_ms = 0;
  std::string mode;  // as an inspect message's: "start" for step 0
  bool overrun = false;
  friend bool operator==(const HistoryEntry&, const HistoryEntry&) = default;
};

struct WelcomeMessage {
  Role role = Role::Spectator;
  std::string room;
  std::optional<std::string> resume_token;  // the hider's, to rejoin after a disconnect
  MapLayout map;                            // map_layout(map, show_map)
  bool show_map = true;
  std::optional<std::string> your_strategy;   // the hider's: the strategy it is asked to follow
  std::optional<std::string> hider_strategy;  // the inspector's: the strategy asked of the hider
  std::optional<std::string> method;          // the inspector's: the seeker's method
  std::vector<std::string> strategies;  // the inspector's: the bank's strategy names, in order
  std::vector<HistoryEntry> history;    // the inspector's: every step so far (none before any)
  int step_limit = kPaperStepLimit;
  int step_period_ms = 0;
  std::string status;  // "waiting", "running", "paused", "ended"
};
nlohmann::json to_json(const WelcomeMessage& m);

// What the hider (and every spectator) is sent after each step, and once at the start.
struct StateMessage {
  int step = 0;  // steps played so far; the hider's next action carries it
  int step_limit = kPaperStepLimit;
  Pose hider;
  std::vector<Cell> view;  // the playable cells in the hider's cone (its own included)
  // When the hider may not see the layout: the wall and object cells in its cone that it has in
  // line of sight, each with its grid symbol, so that a client can draw what the hider sees.
  std::optional<std::vector<std::pair<Cell, char>>> blocked_in_view;
  std::optional<Pose> seeker;  // ONLY when the seeker's cell is in the hider's cone
  std::string status;          // "running", "paused", "ended"
};
nlohmann::json to_json(const StateMessage& m);

// What the inspector is sent after each step, and once at the start (no actions then).
struct InspectMessage {
  int step = 0;
  int step_limit = kPaperStepLimit;
  Pose hider;
  Pose seeker;
  bool hider_sees_seeker = false;
  bool seeker_sees_hider = false;
  std::optional<Action> hider_action;  // the step's actions, absent before the first step
  std::optional<Action> seeker_action;
  std::optional<std::string> hider_input;  // what the person sent for this step, if anything
  std::vector<std::pair<std::string, double>> belief;  // strategy name, probability
  std::string mode;  // how the seeker decided: plan, queue, explore, random
  double planning_ms = 0;
  bool overrun = false;          // planning took longer than the step period
  std::optional<PlanView> plan;  // null on the wire when the seeker did not plan
  std::string status;
};
nlohmann::json to_json(const InspectMessage& m);

// The Critical Decision Points of a map (Eq. 1), sent to an inspector once per room: every
// playable cell's strategy divergence, the CDPs (divergence >= theta), and the radius around the
// hider in which the planner counts them.
nlohmann::json cdp_map_message(const CdpMap& cdp, const World& world, int radius);

// outcome: "caught", "escaped" or "abandoned"; step: the steps played.
nlohmann::json end_message(std::string_view outcome, int step);

// The planner debugger's answers (docs/protocol.md, "The planner debugger"), each repeating its
// question's id and step.
nlohmann::json decision_message(const Question& q, const Pose& seeker, const Pose& hider,
                                const std::vector<double>& belief, double planning_ms,
                                const PlanView& plan);
nlohmann::json subtree_message(const Question& q, const Subtree& tree, double ms);
// One first action scored under the room's settings and the what-if's: its best branch under the
// strategy each one's plan chose.
struct WhatIfSide {
  std::string strategy;
  double cost = 0;
  CostParts parts;
};
struct WhatIfRow {
  Action action = Action::Stay;
  WhatIfSide room, what_if;
};
nlohmann::json what_if_message(const Question& q, const std::string& method,
                               const std::string& config_json, const PlanView& plan,
                               const std::vector<WhatIfRow>& compare);
nlohmann::json case_message(const Question& q, const nlohmann::json& decision_case);
// The room's breakpoints go to its inspectors as to_json(Breakpoints): one message both ways.
nlohmann::json break_message(int step, BreakWhen when, const std::string& message);
nlohmann::json error_message(const ProtocolError& e);
nlohmann::json error_message(ErrorCode code, std::string message);
nlohmann::json pong_message();

// ---- server -> client, as a client reads it --------------------------------------------------
//
// The desktop client (and the tests) read the server's messages back into the structs above
// (WelcomeMessage, StateMessage, InspectMessage) and the ones below, so that one definition
// serves both ends: to_json() then parse_server_message() gives the same fields. Like the
// client-side parsers these never throw; a message that does not have the documented shape is a
// ProtocolError naming the field (code bad_json, bad_field or unknown_type).

// {"type":"cdp_map","theta":4,"radius":8,"divergence":[[r,c,div],...],"critical":[[r,c],...]}
struct CdpMapMessage {
  int theta = 0;
  int radius = 0;
  std::vector<std::pair<Cell, int>> divergence;  // every playable cell's strategy_div (Eq. 1)
  std::vector<Cell> critical;                    // the cells with strategy_div >= theta
};

// {"type":"end","outcome":"caught","step":37}
struct EndMessage {
  std::string outcome;  // caught, escaped, abandoned
  int step = 0;
};

// {"type":"error","code":"out_of_turn","message":"..."}: the error the server reported.
struct ErrorNotice {
  ProtocolError error;
  std::optional<int> id;  // the debugger question it answers, if it answers one
};

// {"type":"pong"}
struct Pong {};

// The planner debugger's answers as an inspector reads them (docs/protocol.md, "The planner
// debugger"); each repeats its question's id and step.
struct DecisionReply {  // {"type":"decision",...}
  int id = 0;
  int step = 0;
  Pose seeker;
  Pose hider;
  std::vector<double> belief;  // in the order of the welcome's strategies
  double planning_ms = 0;
  PlanView plan;
};
struct SubtreeReply {  // {"type":"subtree",...}
  int id = 0;
  int step = 0;
  std::vector<Action> path;  // the opened node's
  Subtree tree;              // horizon, nodes (the opened one first), truncated, expanded
  double ms = 0;
};
struct WhatIfReply {  // {"type":"what_if",...}
  int id = 0;
  int step = 0;
  std::string method;
  std::string config_json;  // every setting of the what-if, as the session log keeps them
  PlanView plan;
  std::vector<WhatIfRow> compare;
};
struct CaseReply {  // {"type":"case",...}
  int id = 0;
  int step = 0;
  nlohmann::json decision_case;  // the file cdp-sim plan --case reads
};
struct BreakNotice {  // {"type":"break","step","when","message"}
  int step = 0;
  BreakWhen when = BreakWhen::CdpChangedAction;
  std::string message;
};

// {"type":"breakpoints","set":[...]} from the server is the room's whole set: Breakpoints.
using ServerMessage = std::variant<WelcomeMessage, StateMessage, InspectMessage, CdpMapMessage,
                                   EndMessage, ErrorNotice, Pong, DecisionReply, SubtreeReply,
                                   WhatIfReply, CaseReply, Breakpoints, BreakNotice>;

// One server message, with a welcome's map read by parse_map_layout and an inspect's plan by
// parse_plan.
Parsed<ServerMessage> parse_server_message(std::string_view text) noexcept;

std::optional<ErrorCode> parse_error_code(std::string_view name);

// A welcome's "map" read back. Checks that the grid has rows x cols symbols, each in the legend,
// and every cell on the map.
Parsed<MapLayout> parse_map_layout(const nlohmann::json& map) noexcept;

// An inspect's "plan" read back. Checks the tree's shape too: node 0 the only root, every parent an
// earlier node, a child one deeper than its parent, every node predicting the hider under each
// strategy.
Parsed<PlanView> parse_plan(const nlohmann::json& plan) noexcept;

}  // namespace cdp::session
