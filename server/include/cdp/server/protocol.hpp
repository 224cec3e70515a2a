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
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "cdp/game/match.hpp"
#include "cdp/world/map.hpp"

namespace cdp {
class PolicyBank;
class CdpMap;
struct Plan;
}  // namespace cdp

namespace cdp::server {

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
  Internal,            // "internal": the server failed (e.g. the session log could not be written)
  NotFound,            // "not_found": HTTP only: no such endpoint or file
  BadRequest,  // "bad_request": HTTP only: a method the endpoint does not take, a body too large
};
std::string_view error_code_name(ErrorCode c);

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
};

enum class ControlCommand { Pause, Resume, Step };
std::string_view control_name(ControlCommand c);

// {"type":"control","command":"pause"}: inspector only.
struct Control {
  ControlCommand command = ControlCommand::Pause;
};

// {"type":"ping"}: answered with {"type":"pong"}.
struct Ping {};

using ClientMessage = std::variant<Hello, ActionInput, Control, Ping>;

Parsed<ClientMessage> parse_client_message(std::string_view text) noexcept;

// ---- room creation (POST /api/rooms) ---------------------------------------------------------

enum class HiderKind { Person, Simulated };
std::string_view hider_kind_name(HiderKind k);

// The body of POST /api/rooms. Unknown fields are refused, so that a misspelt field does not
// silently fall back to its default.
struct RoomRequest {
  std::string map;                      // required: a map's name
  std::string method = "cdp";           // cdp, distance, random
  HiderKind hider = HiderKind::Person;  // "person" or "simulated"
  std::string strategy;     // required for a simulated hider; what a person is asked to follow
  std::string participant;  // the participant id
  int step_period_ms = -1;  // 0: lock-step; -1 (absent): 0 for a person, 200 for a simulated hider
  int step_limit = kPaperStepLimit;
  std::optional<std::uint64_t> seed;  // absent: drawn from std::random_device (and logged)
  bool show_map = true;               // may the hider see the static top-down layout?

  int period_ms() const {
    return step_period_ms >= 0 ? step_period_ms : (hider == HiderKind::Person ? 0 : 200);
  }
};

inline constexpr int kMaxStepPeriodMs = 60'000;
inline constexpr int kMaxStepLimit = 10'000;

// Parses and checks the fields (not whether the map or the strategy exist: the server does that).
Parsed<RoomRequest> parse_room_request(std::string_view body) noexcept;

// ---- server -> client ------------------------------------------------------------------------

// {"row":3,"col":7,"heading":"NE"}
nlohmann::json pose_json(const Pose& p);
// [3,7]
nlohmann::json cell_json(const Cell& c);

// The static layout of a map: what the hider may know before it plays (when show_map is set).
// grid: one string a row in the file's symbols ('.' floor, '#' wall, each object's symbol);
// legend: symbol -> "floor", "wall" or the object's name.
nlohmann::json map_layout_json(const Map& map);
// Only the size and the field of view, for a hider that may not see the layout.
nlohmann::json map_size_json(const Map& map);
// A cell's symbol in the map file's terms: '.' floor, '#' wall, or the object's symbol.
char map_symbol(const Map& map, Cell c);

struct WelcomeMessage {
  Role role = Role::Spectator;
  std::string room;
  std::optional<std::string> resume_token;  // the hider's, to rejoin after a disconnect
  nlohmann::json map;                       // map_layout_json or map_size_json
  bool show_map = true;
  std::optional<std::string> your_strategy;   // the hider's: the strategy it is asked to follow
  std::optional<std::string> hider_strategy;  // the inspector's: the strategy asked of the hider
  std::optional<std::string> method;          // the inspector's: the seeker's method
  std::vector<std::string> strategies;  // the inspector's: the bank's strategy names, in order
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
  bool overrun = false;  // planning took longer than the step period
  nlohmann::json plan;   // plan_json, or null when the seeker did not plan
  std::string status;
};
nlohmann::json to_json(const InspectMessage& m);

// The planner's output for the inspector: the chosen action and strategy, each strategy's cost,
// and the bounded tree (Plan::tree: the chosen path and the best alternatives to full depth).
nlohmann::json plan_json(const Plan& plan, const PolicyBank& bank);

// The Critical Decision Points of a map (Eq. 1), sent to an inspector once per room: every
// playable cell's strategy divergence, the CDPs (divergence >= theta), and the radius around the
// hider in which the planner counts them.
nlohmann::json cdp_map_message(const CdpMap& cdp, const World& world, int radius);

// outcome: "caught", "escaped" or "abandoned"; step: the steps played.
nlohmann::json end_message(std::string_view outcome, int step);
nlohmann::json error_message(const ProtocolError& e);
nlohmann::json error_message(ErrorCode code, std::string message);
nlohmann::json pong_message();

}  // namespace cdp::server
