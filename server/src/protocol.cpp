#include "cdp/server/protocol.hpp"

#include <array>
#include <limits>

#include "cdp/inference/cdp_map.hpp"
#include "cdp/inference/policy_bank.hpp"
#include "cdp/planning/rhp_planner.hpp"
#include "cdp/planning/seekers.hpp"

namespace cdp::server {

using nlohmann::json;

std::string_view role_name(Role r) {
  switch (r) {
    case Role::Hider:
      return "hider";
    case Role::Inspector:
      return "inspector";
    case Role::Spectator:
      return "spectator";
  }
  return "spectator";
}

std::optional<Role> parse_role(std::string_view name) {
  for (Role r : {Role::Hider, Role::Inspector, Role::Spectator}) {
    if (role_name(r) == name) return r;
  }
  return std::nullopt;
}

std::string_view error_code_name(ErrorCode c) {
  switch (c) {
    case ErrorCode::BadJson:
      return "bad_json";
    case ErrorCode::UnknownType:
      return "unknown_type";
    case ErrorCode::BadField:
      return "bad_field";
    case ErrorCode::UnsupportedVersion:
      return "unsupported_version";
    case ErrorCode::UnknownRoom:
      return "unknown_room";
    case ErrorCode::UnknownMap:
      return "unknown_map";
    case ErrorCode::Unauthorized:
      return "unauthorized";
    case ErrorCode::RoleTaken:
      return "role_taken";
    case ErrorCode::BadResume:
      return "bad_resume";
    case ErrorCode::NotJoined:
      return "not_joined";
    case ErrorCode::AlreadyJoined:
      return "already_joined";
    case ErrorCode::OutOfTurn:
      return "out_of_turn";
    case ErrorCode::IllegalMove:
      return "illegal_move";
    case ErrorCode::Forbidden:
      return "forbidden";
    case ErrorCode::RateLimited:
      return "rate_limited";
    case ErrorCode::GameOver:
      return "game_over";
    case ErrorCode::Internal:
      return "internal";
    case ErrorCode::NotFound:
      return "not_found";
    case ErrorCode::BadRequest:
      return "bad_request";
  }
  return "internal";
}

std::string_view control_name(ControlCommand c) {
  switch (c) {
    case ControlCommand::Pause:
      return "pause";
    case ControlCommand::Resume:
      return "resume";
    case ControlCommand::Step:
      return "step";
  }
  return "pause";
}

std::string_view hider_kind_name(HiderKind k) {
  return k == HiderKind::Person ? "person" : "simulated";
}

namespace {

ProtocolError bad_field(std::string message) { return {ErrorCode::BadField, std::move(message)}; }

// The field readers: each returns an error naming the field, or nothing when the value was
// stored (or the field was absent and optional).
std::optional<ProtocolError> read_string(const json& obj, const char* key, std::string& out,
                                         bool required, std::size_t max_length = 256) {
  const auto it = obj.find(key);
  if (it == obj.end()) {
    if (required) return bad_field(std::string("missing field \"") + key + "\"");
    return std::nullopt;
  }
  if (!it->is_string()) return bad_field(std::string("field \"") + key + "\" must be a string");
  const auto& s = it->get_ref<const std::string&>();
  if (s.size() > max_length) {
    return bad_field(std::string("field \"") + key + "\" is longer than " +
                     std::to_string(max_length) + " characters");
  }
  out = s;
  return std::nullopt;
}

std::optional<ProtocolError> read_int(const json& obj, const char* key, int& out, bool required,
                                      long long lo, long long hi) {
  const auto it = obj.find(key);
  if (it == obj.end()) {
    if (required) return bad_field(std::string("missing field \"") + key + "\"");
    return std::nullopt;
  }
  long long v = 0;
  if (it->is_number_unsigned()) {
    const auto u = it->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<long long>::max())) {
      return bad_field(std::string("field \"") + key + "\" is out of range");
    }
    v = static_cast<long long>(u);
  } else if (it->is_number_integer()) {
    v = it->get<std::int64_t>();
  } else {
    return bad_field(std::string("field \"") + key + "\" must be an integer");
  }
  if (v < lo || v > hi) {
    return bad_field(std::string("field \"") + key + "\" must be between " + std::to_string(lo) +
                     " and " + std::to_string(hi) + ", not " + std::to_string(v));
  }
  out = static_cast<int>(v);
  return std::nullopt;
}

std::optional<ProtocolError> check_known_fields(const json& obj,
                                                std::initializer_list<std::string_view> known,
                                                std::string_view what) {
  for (const auto& [key, value] : obj.items()) {
    bool found = false;
    for (auto k : known) found = found || k == key;
    if (!found) return bad_field("unknown field \"" + key + "\" in " + std::string(what));
  }
  return std::nullopt;
}

Parsed<ClientMessage> parse_hello(const json& obj) {
  Hello h;
  if (auto e = read_int(obj, "version", h.version, true, 0, std::numeric_limits<int>::max()))
    return *e;
  std::string role;
  if (auto e = read_string(obj, "role", role, true)) return *e;
  const auto r = parse_role(role);
  if (!r)
    return bad_field("field \"role\" must be hider, inspector or spectator, not \"" + role + "\"");
  h.role = *r;
  if (auto e = read_string(obj, "room", h.room, true, 64)) return *e;
  std::string s;
  if (obj.contains("token")) {
    if (auto e = read_string(obj, "token", s, true)) return *e;
    h.token = s;
  }
  if (obj.contains("resume")) {
    if (auto e = read_string(obj, "resume", s, true)) return *e;
    h.resume = s;
  }
  return ClientMessage{std::move(h)};
}

Parsed<ClientMessage> parse_action_input(const json& obj) {
  ActionInput a;
  if (auto e = read_int(obj, "step", a.step, true, 0, std::numeric_limits<int>::max())) return *e;
  std::string name;
  if (auto e = read_string(obj, "action", name, true, 16)) return *e;
  const auto action = parse_action(name);
  if (!action)
    return bad_field("field \"action\" must be one of stay, E, NE, N, NW, W, SW, S, SE, not \"" +
                     name + "\"");
  a.action = *action;
  return ClientMessage{a};
}

Parsed<ClientMessage> parse_control(const json& obj) {
  std::string name;
  if (auto e = read_string(obj, "command", name, true, 16)) return *e;
  for (ControlCommand c : {ControlCommand::Pause, ControlCommand::Resume, ControlCommand::Step}) {
    if (control_name(c) == name) return ClientMessage{Control{c}};
  }
  return bad_field("field \"command\" must be pause, resume or step, not \"" + name + "\"");
}

}  // namespace

Parsed<ClientMessage> parse_client_message(std::string_view text) noexcept {
  try {
    const json obj = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (obj.is_discarded())
      return ProtocolError{ErrorCode::BadJson, "the message is not valid JSON"};
    if (!obj.is_object())
      return ProtocolError{ErrorCode::BadJson, "the message must be a JSON object"};
    const auto type = obj.find("type");
    if (type == obj.end()) return bad_field("missing field \"type\"");
    if (!type->is_string()) return bad_field("field \"type\" must be a string");
    const auto& t = type->get_ref<const std::string&>();
    if (t == "hello") return parse_hello(obj);
    if (t == "action") return parse_action_input(obj);
    if (t == "control") return parse_control(obj);
    if (t == "ping") return ClientMessage{Ping{}};
    std::string shown = t.substr(0, 64);
    return ProtocolError{
        ErrorCode::UnknownType,
        "unknown message type \"" + shown + "\" (expected hello, action, control or ping)"};
  } catch (const std::exception& e) {
    // Only allocation failures can get here; the message is refused like any bad input.
    return ProtocolError{ErrorCode::BadJson,
                         std::string("the message could not be read: ") + e.what()};
  }
}

Parsed<RoomRequest> parse_room_request(std::string_view body) noexcept {
  try {
    const json obj = json::parse(body, nullptr, false);
    if (obj.is_discarded())
      return ProtocolError{ErrorCode::BadJson, "the request body is not valid JSON"};
    if (!obj.is_object())
      return ProtocolError{ErrorCode::BadJson, "the request body must be a JSON object"};
    if (auto e = check_known_fields(obj,
                                    {"map", "method", "hider", "strategy", "participant",
                                     "step_period_ms", "step_limit", "seed", "show_map"},
                                    "the room request")) {
      return *e;
    }
    RoomRequest r;
    if (auto e = read_string(obj, "map", r.map, true, 128)) return *e;
    if (auto e = read_string(obj, "method", r.method, false, 32)) return *e;
    bool known_method = false;
    for (const auto& m : seeker_methods()) known_method = known_method || m == r.method;
    if (!known_method)
      return bad_field("field \"method\" must be cdp, distance or random, not \"" + r.method +
                       "\"");
    std::string hider = "person";
    if (auto e = read_string(obj, "hider", hider, false, 32)) return *e;
    if (hider == "person") {
      r.hider = HiderKind::Person;
    } else if (hider == "simulated") {
      r.hider = HiderKind::Simulated;
    } else {
      return bad_field("field \"hider\" must be person or simulated, not \"" + hider + "\"");
    }
    if (auto e = read_string(obj, "strategy", r.strategy, r.hider == HiderKind::Simulated, 128)) {
      if (!obj.contains("strategy"))
        return bad_field("missing field \"strategy\": a simulated hider needs one");
      return *e;
    }
    if (auto e = read_string(obj, "participant", r.participant, false, 128)) return *e;
    if (auto e = read_int(obj, "step_period_ms", r.step_period_ms, false, 0, kMaxStepPeriodMs))
      return *e;
    if (auto e = read_int(obj, "step_limit", r.step_limit, false, 1, kMaxStepLimit)) return *e;
    if (const auto it = obj.find("seed"); it != obj.end()) {
      if (!it->is_number_unsigned() && !(it->is_number_integer() && it->get<std::int64_t>() >= 0)) {
        return bad_field("field \"seed\" must be a non-negative integer");
      }
      r.seed = it->get<std::uint64_t>();
    }
    if (const auto it = obj.find("show_map"); it != obj.end()) {
      if (!it->is_boolean()) return bad_field("field \"show_map\" must be true or false");
      r.show_map = it->get<bool>();
    }
    return r;
  } catch (const std::exception& e) {
    return ProtocolError{ErrorCode::BadJson,
                         std::string("the request could not be read: ") + e.what()};
  }
}

json pose_json(const Pose& p) {
  return {
      {"row", p.cell.row}, {"col", p.cell.col}, {"heading", std::string(heading_name(p.heading))}};
}

json cell_json(const Cell& c) { return json::array({c.row, c.col}); }

char map_symbol(const Map& map, Cell c) {
  switch (map.grid.kind(c)) {
    case CellKind::Floor:
      return '.';
    case CellKind::Wall:
      return '#';
    case CellKind::Object:
      break;
  }
  const auto name = map.grid.object_at(c);
  const auto& names = map.grid.object_names();
  for (std::size_t i = 0; name && i < names.size(); ++i) {
    if (names[i] == *name && i < map.object_symbols.size()) return map.object_symbols[i];
  }
  return 'O';
}

namespace {

json fov_json(const FieldOfView& f) {
  return {{"angle", f.angle_degrees}, {"range", f.range_cells}};
}

}  // namespace

json map_size_json(const Map& map) {
  return {{"name", map.name},
          {"rows", map.grid.rows()},
          {"cols", map.grid.cols()},
          {"cell_size", map.cell_size_m},
          {"connectivity", static_cast<int>(map.grid.connectivity())},
          {"field_of_view", fov_json(map.field_of_view)}};
}

json map_layout_json(const Map& map) {
  json j = map_size_json(map);
  json rows = json::array();
  for (int r = 0; r < map.grid.rows(); ++r) {
    std::string line;
    for (int c = 0; c < map.grid.cols(); ++c) line += map_symbol(map, {r, c});
    rows.push_back(line);
  }
  j["grid"] = std::move(rows);
  json legend = {{".", "floor"}, {"#", "wall"}};
  json objects = json::array();
  const auto& names = map.grid.object_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string symbol(1, i < map.object_symbols.size() ? map.object_symbols[i] : 'O');
    legend[symbol] = names[i];
    json cells = json::array();
    for (const Cell& c : map.grid.object_cells(names[i])) cells.push_back(cell_json(c));
    objects.push_back({{"name", names[i]}, {"symbol", symbol}, {"cells", std::move(cells)}});
  }
  j["legend"] = std::move(legend);
  j["objects"] = std::move(objects);
  json spots = json::array();
  for (const auto& s : map.hiding_spots) {
    spots.push_back({{"name", s.name}, {"cell", cell_json(s.cell)}, {"object", s.object}});
  }
  j["hiding_spots"] = std::move(spots);
  return j;
}

json to_json(const WelcomeMessage& m) {
  json j = {{"type", "welcome"},
            {"version", kProtocolVersion},
            {"role", std::string(role_name(m.role))},
            {"room", m.room},
            {"map", m.map},
            {"show_map", m.show_map},
            {"step_limit", m.step_limit},
            {"step_period_ms", m.step_period_ms},
            {"status", m.status}};
  if (m.resume_token) j["resume_token"] = *m.resume_token;
  if (m.your_strategy) j["your_strategy"] = *m.your_strategy;
  if (m.hider_strategy) j["hider_strategy"] = *m.hider_strategy;
  if (m.method) j["method"] = *m.method;
  if (!m.strategies.empty()) j["strategies"] = m.strategies;
  return j;
}

json to_json(const StateMessage& m) {
  json view = json::array();
  for (const Cell& c : m.view) view.push_back(cell_json(c));
  json j = {{"type", "state"},
            {"step", m.step},
            {"step_limit", m.step_limit},
            {"hider", pose_json(m.hider)},
            {"view", std::move(view)},
            {"status", m.status}};
  if (m.blocked_in_view) {
    json blocked = json::array();
    for (const auto& [c, symbol] : *m.blocked_in_view)
      blocked.push_back(json::array({c.row, c.col, std::string(1, symbol)}));
    j["blocked_in_view"] = std::move(blocked);
  }
  if (m.seeker) j["seeker"] = pose_json(*m.seeker);
  return j;
}

json to_json(const InspectMessage& m) {
  json belief = json::array();
  for (const auto& [name, p] : m.belief) belief.push_back({{"strategy", name}, {"p", p}});
  json j = {{"type", "inspect"},
            {"step", m.step},
            {"step_limit", m.step_limit},
            {"hider", pose_json(m.hider)},
            {"seeker", pose_json(m.seeker)},
            {"hider_sees_seeker", m.hider_sees_seeker},
            {"seeker_sees_hider", m.seeker_sees_hider},
            {"belief", std::move(belief)},
            {"mode", m.mode},
            {"planning_ms", m.planning_ms},
            {"overrun", m.overrun},
            {"plan", m.plan},
            {"status", m.status}};
  if (m.hider_action) j["hider_action"] = std::string(action_name(*m.hider_action));
  if (m.seeker_action) j["seeker_action"] = std::string(action_name(*m.seeker_action));
  if (m.hider_input) j["hider_input"] = *m.hider_input;
  return j;
}

json plan_json(const Plan& plan, const PolicyBank& bank) {
  const World& world = bank.world();
  auto strategy_name = [&](int i) {
    return i >= 0 && i < bank.size() ? bank.strategy(i).name() : std::string("?");
  };
  auto actions_json = [](const std::vector<Action>& actions) {
    json a = json::array();
    for (Action x : actions) a.push_back(std::string(action_name(x)));
    return a;
  };
  auto parts_json = [](const CostParts& p) {
    return json{
        {"cdp_distance", p.cdp_distance}, {"task", p.task},     {"cone_steps", p.cone_steps},
        {"end_depth", p.end_depth},       {"caught", p.caught}, {"value", p.value}};
  };
  json strategies = json::array();
  for (std::size_t i = 0; i < plan.strategies.size(); ++i) {
    const auto& s = plan.strategies[i];
    strategies.push_back({{"strategy", strategy_name(static_cast<int>(i))},
                          {"cost", s.cost},
                          {"parts", parts_json(s.parts)},
                          {"actions", actions_json(s.actions)}});
  }
  json tree = json::array();
  for (const PlanNode& n : plan.tree) {
    json hider = json::array();
    for (const Pose& p : n.hider) hider.push_back(pose_json(p));
    tree.push_back({{"parent", n.parent},
                    {"depth", n.depth},
                    {"action", std::string(action_name(n.action))},
                    {"seeker", pose_json(n.seeker)},
                    {"hider", std::move(hider)},
                    {"parts", parts_json(n.parts)},
                    {"cost", n.cost},
                    {"chosen", n.chosen}});
  }
  json critical = json::array();
  for (int node : plan.critical_in_radius) critical.push_back(cell_json(world.cell_of(node)));
  return {{"action", std::string(action_name(plan.action))},
          {"strategy", strategy_name(plan.strategy)},
          {"cost", plan.cost},
          {"queue", actions_json(plan.queue)},
          {"strategies", std::move(strategies)},
          {"tree", std::move(tree)},
          {"critical_in_radius", std::move(critical)},
          {"expanded", plan.expanded}};
}

json cdp_map_message(const CdpMap& cdp, const World& world, int radius) {
  json cells = json::array();
  json critical = json::array();
  for (int n = 0; n < cdp.node_count(); ++n) {
    const Cell c = world.cell_of(n);
    cells.push_back(json::array({c.row, c.col, cdp.divergence(n)}));
    if (cdp.critical(n)) critical.push_back(cell_json(c));
  }
  return {{"type", "cdp_map"},
          {"theta", cdp.theta()},
          {"radius", radius},
          {"divergence", std::move(cells)},
          {"critical", std::move(critical)}};
}

json end_message(std::string_view outcome, int step) {
  return {{"type", "end"}, {"outcome", std::string(outcome)}, {"step", step}};
}

json error_message(const ProtocolError& e) {
  return {
      {"type", "error"}, {"code", std::string(error_code_name(e.code))}, {"message", e.message}};
}

json error_message(ErrorCode code, std::string message) {
  return error_message(ProtocolError{code, std::move(message)});
}

json pong_message() { return {{"type", "pong"}}; }

}  // namespace cdp::server
