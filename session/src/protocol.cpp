#include "cdp/session/protocol.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "cdp/inference/cdp_map.hpp"
#include "cdp/inference/policy_bank.hpp"
#include "cdp/planning/rhp_planner.hpp"
#include "cdp/planning/seekers.hpp"
#include "cdp/util/text.hpp"

namespace cdp::session {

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
    case ErrorCode::NoDecision:
      return "no_decision";
    case ErrorCode::Internal:
      return "internal";
    case ErrorCode::NotFound:
      return "not_found";
    case ErrorCode::BadRequest:
      return "bad_request";
    case ErrorCode::ServerBusy:
      return "server_busy";
  }
  return "internal";
}

bool error_closes_connection(ErrorCode c) {
  return c == ErrorCode::UnsupportedVersion || c == ErrorCode::Unauthorized;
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

std::string_view question_name(QuestionKind k) {
  switch (k) {
    case QuestionKind::Decision:
      return "decision";
    case QuestionKind::Open:
      return "open";
    case QuestionKind::WhatIf:
      return "what_if";
    case QuestionKind::Case:
      return "case";
  }
  return "decision";
}

std::string_view break_when_name(BreakWhen w) {
  switch (w) {
    case BreakWhen::CdpChangedAction:
      return "cdp_changed_action";
    case BreakWhen::EntropyBelow:
      return "entropy_below";
    case BreakWhen::SeesHiderOnCdp:
      return "sees_hider_on_cdp";
    case BreakWhen::OverBudget:
      return "over_budget";
    case BreakWhen::CatchMissed:
      return "catch_missed";
  }
  return "cdp_changed_action";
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
  } else if (it->is_number()) {
    // 1.5, and also 1.0, 1e0 and -0 (parse_object reads -0 as -0.0): see parse_object.
    return bad_field(std::string("field \"") + key +
                     "\" must be an integer, written without a fraction, an exponent or a sign "
                     "on 0, not " +
                     it->dump());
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

// The one reader of every text the server takes from a client: each WebSocket message and the
// body of POST /api/rooms. The text must be JSON (and so UTF-8) holding an object, and two rules
// are applied while it is read, as nlohmann::json would otherwise hide what was sent:
//  - a key given twice in one object is refused (bad_field naming it by its path, e.g.
//    "seeker.horizon"): nlohmann::json keeps the last one silently, and a client that repeats a
//    key cannot know which one counts;
//  - JSON's -0 is read as the float -0.0. nlohmann::json reads it as the integer 0, so that a step
//    -0 would silently be step 0; -0 is what a float's negative zero prints as (printf "%.0f"),
//    never an integer as a client writes one, so an integer field refuses it like 1.0.
// `what` names the text in the errors ("the message", "the request body").
Parsed<json> parse_object(std::string_view text, std::string_view what) {
  struct Level {
    bool object = false;
    std::set<std::string> keys;
    std::string key;  // the latest key read in this object
  };
  std::vector<Level> levels;
  std::optional<std::string> repeated;  // the first key given twice, by its path
  auto reading = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        levels.push_back({event == json::parse_event_t::object_start, {}, {}});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!levels.empty()) levels.pop_back();
        break;
      case json::parse_event_t::key: {
        if (levels.empty()) break;
        Level& level = levels.back();
        level.key = parsed.get<std::string>();
        if (!level.keys.insert(level.key).second && !repeated) {
          std::string path;
          for (const Level& l : levels) {
            if (!l.object) continue;
            if (!path.empty()) path += '.';
            path += l.key;
          }
          repeated = path;
        }
        break;
      }
      case json::parse_event_t::value:
        // Parsed, a non-negative integer is unsigned: a signed 0 was written -0.
        if (parsed.is_number_integer() && !parsed.is_number_unsigned() &&
            parsed.get<std::int64_t>() == 0)
          parsed = -0.0;
        break;
    }
    return true;
  };
  json obj = json::parse(text, reading, /*allow_exceptions=*/false);
  if (obj.is_discarded())
    return ProtocolError{ErrorCode::BadJson, std::string(what) + " is not valid JSON"};
  if (!obj.is_object())
    return ProtocolError{ErrorCode::BadJson, std::string(what) + " must be a JSON object"};
  if (repeated)
    return bad_field("field \"" + repeated->substr(0, 64) + "\" is given twice in " +
                     std::string(what));
  return obj;
}

std::optional<ProtocolError> check_known_fields(const json& obj,
                                                const std::vector<std::string_view>& known,
                                                std::string_view what) {
  for (const auto& [key, value] : obj.items()) {
    bool found = false;
    for (auto k : known) found = found || k == key;
    if (!found) return bad_field("unknown field \"" + key + "\" in " + std::string(what));
  }
  return std::nullopt;
}

// The messages name the field inside "seeker", e.g. field "horizon" must be an integer between 1
// and 12, not 13.
std::optional<ProtocolError> read_seeker_settings(const json& obj, SeekerSettings& s) {
  if (!obj.is_object())
    return bad_field("field \"seeker\" must be an object of the seeker's settings");
  std::vector<std::string_view> names;
  for (const SeekerSetting& setting : seeker_settings())
    if (!setting.room_name.empty()) names.push_back(setting.room_name);
  if (auto e = check_known_fields(obj, names, "the seeker's settings")) return e;
  for (const auto& [name, value] : obj.items()) {
    SettingValue v;
    if (auto e = setting_from_json(*seeker_setting_by_room_name(name), value, v))
      return bad_field("field \"" + name + "\" " + *e);
    s.given[name] = std::move(v);
  }
  return std::nullopt;
}

// The version is read before anything else: a client of another protocol, whose hello may have
// other fields, is told unsupported_version rather than what this protocol finds wrong with it.
// A version that is missing or not the integer kProtocolVersion (2, "1", 1.5, 1.0) is
// unsupported_version alike: that client does not speak this protocol.
std::optional<ProtocolError> check_hello_version(const json& obj) {
  const std::string speaks =
      "this server speaks protocol version " + std::to_string(kProtocolVersion);
  const auto it = obj.find("version");
  if (it == obj.end())
    return ProtocolError{ErrorCode::UnsupportedVersion, "hello has no \"version\": " + speaks +
                                                            ", given as the integer " +
                                                            std::to_string(kProtocolVersion)};
  int version = 0;
  if (read_int(obj, "version", version, true, std::numeric_limits<int>::min(),
               std::numeric_limits<int>::max()) ||
      version != kProtocolVersion) {
    return ProtocolError{ErrorCode::UnsupportedVersion, speaks + ", given as the integer " +
                                                            std::to_string(kProtocolVersion) +
                                                            ", not " + it->dump().substr(0, 32)};
  }
  return std::nullopt;
}

Parsed<ClientMessage> parse_hello(const json& obj) {
  if (auto e = check_hello_version(obj)) return *e;
  if (auto e =
          check_known_fields(obj, {"type", "version", "role", "room", "token", "resume"}, "hello"))
    return *e;
  Hello h;
  h.version = kProtocolVersion;
  std::string role;
  if (auto e = read_string(obj, "role", role, true)) return *e;
  const auto r = parse_role(role);
  if (!r)
    return bad_field("field \"role\" must be hider, inspector or spectator, not \"" +
                     role.substr(0, 32) + "\"");
  h.role = *r;
  if (auto e = read_string(obj, "room", h.room, true, 64)) return *e;
  std::string s;
  if (obj.contains("token")) {
    if (auto e = read_string(obj, "token", s, true)) {
      // For an inspector a token that is not a string is a wrong token, and is answered as one:
      // unauthorized, then closed. For the other roles, which need none, it is a bad field.
      if (h.role == Role::Inspector)
        return ProtocolError{ErrorCode::Unauthorized,
                             "the inspector needs the server's inspector token, a string"};
      return *e;
    }
    h.token = s;
  }
  if (obj.contains("resume")) {
    if (auto e = read_string(obj, "resume", s, true)) return *e;
    h.resume = s;
  }
  return ClientMessage{std::move(h)};
}

// A step is never negative: -1 (or -0, 2.5) is not a step of any state, so it is bad_field, and
// out_of_turn (the server's, once the message is read) is for a step that is not the game's.
Parsed<ClientMessage> parse_action_input(const json& obj) {
  if (auto e = check_known_fields(obj, {"type", "step", "action", "shown_ms", "pressed_ms"},
                                  "an action"))
    return *e;
  ActionInput a;
  if (auto e = read_int(obj, "step", a.step, true, 0, std::numeric_limits<int>::max())) return *e;
  std::string name;
  if (auto e = read_string(obj, "action", name, true, 16)) return *e;
  const auto action = parse_action(name);
  if (!action)
    return bad_field("field \"action\" must be one of stay, E, NE, N, NW, W, SW, S, SE, not \"" +
                     name + "\"");
  a.action = *action;
  using Timing = std::pair<const char*, std::optional<double>*>;
  for (const auto& [key, out] :
       {Timing{"shown_ms", &a.shown_ms}, Timing{"pressed_ms", &a.pressed_ms}}) {
    const auto it = obj.find(key);
    if (it == obj.end()) continue;
    // A page's clock: milliseconds since it loaded, so not negative and not years.
    if (!it->is_number() || it->get<double>() < 0 || it->get<double>() > 1e12)
      return bad_field(std::string("field \"") + key +
                       "\" must be a number of milliseconds between 0 and 1e12");
    *out = it->get<double>();
  }
  return ClientMessage{a};
}

Parsed<ClientMessage> parse_control(const json& obj) {
  if (auto e = check_known_fields(obj, {"type", "command"}, "a control")) return *e;
  std::string name;
  if (auto e = read_string(obj, "command", name, true, 16)) return *e;
  for (ControlCommand c : {ControlCommand::Pause, ControlCommand::Resume, ControlCommand::Step}) {
    if (control_name(c) == name) return ClientMessage{Control{c}};
  }
  return bad_field("field \"command\" must be pause, resume or step, not \"" + name + "\"");
}

// The methods a what-if can plan with, and that a what-if's answer names.
bool planning_method(std::string_view m) {
  return m == "cdp" || m == "distance" || m == "cdp-watch";
}

// A debugger question: its id and step, and what its kind takes (docs/protocol.md).
Parsed<ClientMessage> parse_question(const json& obj, QuestionKind kind) {
  std::vector<std::string_view> fields{"type", "id", "step"};
  if (kind == QuestionKind::Open) fields.insert(fields.end(), {"path", "depth", "max_nodes"});
  if (kind == QuestionKind::WhatIf) fields.insert(fields.end(), {"method", "seeker"});
  const std::string what = "a " + std::string(question_name(kind));
  if (auto e = check_known_fields(obj, fields, what)) return *e;
  Question q;
  q.kind = kind;
  if (auto e = read_int(obj, "id", q.id, true, 0, std::numeric_limits<int>::max())) return *e;
  if (auto e = read_int(obj, "step", q.step, true, 0, std::numeric_limits<int>::max())) return *e;
  if (kind == QuestionKind::Open) {
    if (const auto it = obj.find("path"); it != obj.end()) {
      if (!it->is_array() || it->size() > 64)
        return bad_field("field \"path\" must be a list of actions");
      for (const auto& a : *it) {
        const auto action = a.is_string() ? parse_action(a.get<std::string>()) : std::nullopt;
        if (!action)
          return bad_field("field \"path\" must hold actions: stay, E, NE, N, NW, W, SW, S, SE");
        q.open.path.push_back(*action);
      }
    }
    if (auto e = read_int(obj, "depth", q.open.depth, false, 0, 64)) return *e;
    if (auto e = read_int(obj, "max_nodes", q.open.max_nodes, false, 1, kMaxSubtreeNodes))
      return *e;
  }
  if (kind == QuestionKind::WhatIf) {
    std::string method;
    if (auto e = read_string(obj, "method", method, false, 32)) return *e;
    if (obj.contains("method")) {
      if (!planning_method(method))
        return bad_field(
            "field \"method\" must be a planning method (cdp, distance, cdp-watch), "
            "not \"" +
            method + "\"");
      q.method = method;
    }
    if (const auto it = obj.find("seeker"); it != obj.end()) {
      SeekerSettings settings;
      if (auto e = read_seeker_settings(*it, settings)) return *e;
      q.seeker = std::move(settings.given);
    }
  }
  return ClientMessage{std::move(q)};
}

constexpr const char* kBreakWhenNames =
    "cdp_changed_action, entropy_below, sees_hider_on_cdp, over_budget or catch_missed";

std::optional<BreakWhen> parse_break_when(std::string_view name) {
  for (BreakWhen w : {BreakWhen::CdpChangedAction, BreakWhen::EntropyBelow,
                      BreakWhen::SeesHiderOnCdp, BreakWhen::OverBudget, BreakWhen::CatchMissed}) {
    if (break_when_name(w) == name) return w;
  }
  return std::nullopt;
}

Parsed<ClientMessage> parse_breakpoints(const json& obj) {
  if (auto e = check_known_fields(obj, {"type", "set"}, "breakpoints")) return *e;
  const auto it = obj.find("set");
  if (it == obj.end() || !it->is_array() || it->size() > 16)
    return bad_field("field \"set\" must be a list of at most 16 breakpoints");
  Breakpoints b;
  for (std::size_t k = 0; k < it->size(); ++k) {
    const json& entry = (*it)[k];
    const std::string at = "set[" + std::to_string(k) + "]";
    if (!entry.is_object()) return bad_field("field \"" + at + "\" must be an object");
    const auto when = entry.find("when");
    const std::optional<BreakWhen> kind = when != entry.end() && when->is_string()
                                              ? parse_break_when(when->get<std::string>())
                                              : std::nullopt;
    if (!kind) return bad_field("field \"" + at + ".when\" must be " + kBreakWhenNames);
    Breakpoint bp{*kind, 0};
    const char* number = *kind == BreakWhen::EntropyBelow ? "nats"
                         : *kind == BreakWhen::OverBudget ? "ms"
                                                          : nullptr;
    std::vector<std::string_view> known{"when"};
    if (number) known.emplace_back(number);
    if (auto e = check_known_fields(entry, known, at)) return *e;
    if (number) {
      const auto v = entry.find(number);
      if (v == entry.end() || !v->is_number() || !(v->get<double>() >= 0) || v->get<double>() > 1e6)
        return bad_field("field \"" + at + "." + number + "\" must be a number from 0 to 1e6");
      bp.value = v->get<double>();
    }
    b.set.push_back(bp);
  }
  return ClientMessage{std::move(b)};
}

Parsed<ClientMessage> parse_ping(const json& obj) {
  if (auto e = check_known_fields(obj, {"type"}, "a ping")) return *e;
  return ClientMessage{Ping{}};
}

}  // namespace

Parsed<ClientMessage> parse_client_message(std::string_view text) noexcept {
  try {
    const auto parsed = parse_object(text, "the message");
    if (!parsed) return parsed.error();
    const json& obj = parsed.value();
    const auto type = obj.find("type");
    if (type == obj.end()) return bad_field("missing field \"type\"");
    if (!type->is_string()) return bad_field("field \"type\" must be a string");
    const auto& t = type->get_ref<const std::string&>();
    if (t == "hello") return parse_hello(obj);
    if (t == "action") return parse_action_input(obj);
    if (t == "control") return parse_control(obj);
    if (t == "ping") return parse_ping(obj);
    if (t == "breakpoints") return parse_breakpoints(obj);
    for (QuestionKind k :
         {QuestionKind::Decision, QuestionKind::Open, QuestionKind::WhatIf, QuestionKind::Case}) {
      if (t == question_name(k)) return parse_question(obj, k);
    }
    std::string shown = t.substr(0, 64);
    return ProtocolError{
        ErrorCode::UnknownType,
        "unknown message type \"" + shown +
            "\" (expected hello, action, control, ping, decision, open, what_if, case or "
            "breakpoints)"};
  } catch (const std::exception& e) {
    // Only allocation failures can get here; the message is refused like any bad input.
    return ProtocolError{ErrorCode::BadJson,
                         std::string("the message could not be read: ") + e.what()};
  }
}

Parsed<RoomRequest> parse_room_request(std::string_view body) noexcept {
  try {
    const auto parsed = parse_object(body, "the request body");
    if (!parsed) return parsed.error();
    const json& obj = parsed.value();
    if (auto e = check_known_fields(obj,
                                    {"map", "method", "hider", "strategy", "participant",
                                     "step_period_ms", "step_limit", "seed", "show_map", "seeker"},
                                    "the room request")) {
      return *e;
    }
    RoomRequest r;
    if (auto e = read_string(obj, "map", r.map, true, 128)) return *e;
    if (auto e = read_string(obj, "method", r.method, false, 32)) return *e;
    bool known_method = false;
    for (const auto& m : seeker_methods()) known_method = known_method || m == r.method;
    if (!known_method)
      return bad_field("field \"method\" must be one of " + join(seeker_methods(), ", ") +
                       ", not \"" + r.method + "\"");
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
    if (const auto it = obj.find("seeker"); it != obj.end()) {
      if (auto e = read_seeker_settings(*it, r.seeker)) return *e;
    }
    return r;
  } catch (const std::exception& e) {
    return ProtocolError{ErrorCode::BadJson,
                         std::string("the request could not be read: ") + e.what()};
  }
}

json to_json(const SeekerSettings& s) {
  json j = json::object();
  for (const auto& [name, value] : s.given) j[name] = setting_json(value);
  return j;
}

void apply_seeker_settings(const SeekerSettings& s, SeekerConfig& config) {
  for (const auto& [name, value] : s.given) seeker_setting_by_room_name(name)->set(config, value);
}

SeekerSettings seeker_settings_of(const SeekerConfig& config) {
  SeekerSettings s;
  for (const SeekerSetting& setting : seeker_settings())
    if (!setting.room_name.empty()) s.given[std::string(setting.room_name)] = setting.get(config);
  return s;
}

json map_summary_json(const Map& map) {
  json strategies = json::array();
  for (const auto& spot : map.hiding_spots) strategies.push_back(spot.name);
  return {{"name", map.name},
          {"description", map.description},
          {"rows", map.grid.rows()},
          {"cols", map.grid.cols()},
          {"strategies", std::move(strategies)}};
}

json to_json(const RoomRequest& r) {
  json j = {{"map", r.map},
            {"method", r.method},
            {"hider", std::string(hider_kind_name(r.hider))},
            {"participant", r.participant},
            {"step_period_ms", r.period_ms()},
            {"show_map", r.show_map},
            {"seeker", to_json(r.seeker)}};
  if (r.step_limit > 0) j["step_limit"] = r.step_limit;
  if (!r.strategy.empty()) j["strategy"] = r.strategy;
  if (r.seed) j["seed"] = *r.seed;
  return j;
}

json to_json(const RoomInfo& r) {
  return {{"code", r.code},
          {"map", r.request.map},
          {"method", r.request.method},
          {"hider", std::string(hider_kind_name(r.request.hider))},
          {"strategy", r.strategy},
          {"participant", r.request.participant},
          {"step_period_ms", r.request.period_ms()},
          {"step_limit", r.request.step_limit},
          {"seed", r.seed},
          {"show_map", r.request.show_map},
          {"seeker", to_json(r.seeker)},
          {"websocket", "/ws"}};
}

json to_json(const RoomListing& r) {
  json j = {{"code", r.code},
            {"map", r.map},
            {"method", r.method},
            {"hider", r.hider},
            {"status", r.status},
            {"step", r.step},
            {"step_limit", r.step_limit},
            {"step_period_ms", r.step_period_ms},
            {"hider_connected", r.hider_connected},
            {"spectators", r.spectators},
            {"inspectors", r.inspectors}};
  if (r.outcome) j["outcome"] = *r.outcome;
  if (r.session) j["session"] = *r.session;
  return j;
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

MapLayout map_layout(const Map& map, bool with_layout) {
  MapLayout l;
  l.name = map.name;
  l.rows = map.grid.rows();
  l.cols = map.grid.cols();
  l.cell_size = map.cell_size_m;
  l.connectivity = static_cast<int>(map.grid.connectivity());
  l.field_of_view = map.field_of_view;
  if (!with_layout) return l;
  for (int r = 0; r < map.grid.rows(); ++r) {
    std::string line;
    for (int c = 0; c < map.grid.cols(); ++c) line += map_symbol(map, {r, c});
    l.grid.push_back(std::move(line));
  }
  // The legend in the order, and with the one meaning per symbol, that its JSON object has, so
  // that a layout read back from the wire equals the one sent.
  std::map<std::string, std::string> legend = {{".", "floor"}, {"#", "wall"}};
  const auto& names = map.grid.object_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const char symbol = i < map.object_symbols.size() ? map.object_symbols[i] : 'O';
    legend[std::string(1, symbol)] = names[i];
    l.objects.push_back({names[i], symbol, map.grid.object_cells(names[i])});
  }
  for (const auto& [symbol, meaning] : legend) l.legend.emplace_back(symbol[0], meaning);
  for (const auto& s : map.hiding_spots) l.hiding_spots.push_back({s.name, s.cell, s.object});
  return l;
}

json to_json(const MapLayout& m) {
  json j = {{"name", m.name},
            {"rows", m.rows},
            {"cols", m.cols},
            {"cell_size", m.cell_size},
            {"connectivity", m.connectivity},
            {"field_of_view", fov_json(m.field_of_view)}};
  if (!m.has_layout()) return j;
  j["grid"] = m.grid;
  json legend = json::object();
  // Later entries win, as a JSON object keeps one value per key.
  for (const auto& [symbol, meaning] : m.legend) legend[std::string(1, symbol)] = meaning;
  j["legend"] = std::move(legend);
  json objects = json::array();
  for (const auto& o : m.objects) {
    json cells = json::array();
    for (const Cell& c : o.cells) cells.push_back(cell_json(c));
    objects.push_back(
        {{"name", o.name}, {"symbol", std::string(1, o.symbol)}, {"cells", std::move(cells)}});
  }
  j["objects"] = std::move(objects);
  json spots = json::array();
  for (const auto& s : m.hiding_spots)
    spots.push_back({{"name", s.name}, {"cell", cell_json(s.cell)}, {"object", s.object}});
  j["hiding_spots"] = std::move(spots);
  return j;
}

json to_json(const WelcomeMessage& m) {
  json j = {{"type", "welcome"},
            {"version", kProtocolVersion},
            {"role", std::string(role_name(m.role))},
            {"room", m.room},
            {"map", to_json(m.map)},
            {"show_map", m.show_map},
            {"step_limit", m.step_limit},
            {"step_period_ms", m.step_period_ms},
            {"status", m.status}};
  if (m.resume_token) j["resume_token"] = *m.resume_token;
  if (m.your_strategy) j["your_strategy"] = *m.your_strategy;
  if (m.hider_strategy) j["hider_strategy"] = *m.hider_strategy;
  if (m.method) j["method"] = *m.method;
  if (!m.strategies.empty()) j["strategies"] = m.strategies;
  if (!m.history.empty()) {
    json h = json::array();
    for (const auto& e : m.history)
      h.push_back({{"step", e.step},
                   {"belief", e.belief},
                   {"planning_ms", e.planning_ms},
                   {"mode", e.mode},
                   {"overrun", e.overrun}});
    j["history"] = std::move(h);
  }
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
            {"plan", m.plan ? to_json(*m.plan) : json(nullptr)},
            {"status", m.status}};
  if (m.hider_action) j["hider_action"] = std::string(action_name(*m.hider_action));
  if (m.seeker_action) j["seeker_action"] = std::string(action_name(*m.seeker_action));
  if (m.hider_input) j["hider_input"] = *m.hider_input;
  return j;
}

PlanView plan_view(const Plan& plan, const PolicyBank& bank) {
  auto strategy_name = [&](int i) {
    return i >= 0 && i < bank.size() ? bank.strategy(i).name() : std::string("?");
  };
  PlanView v;
  v.action = plan.action;
  v.strategy = strategy_name(plan.strategy);
  v.cost = plan.cost;
  v.queue = plan.queue;
  for (std::size_t i = 0; i < plan.strategies.size(); ++i) {
    const auto& s = plan.strategies[i];
    v.strategies.push_back({strategy_name(static_cast<int>(i)), s.cost, s.parts, s.actions});
  }
  for (const PlanNode& n : plan.tree) {
    v.tree.push_back({n.parent, n.depth, n.action, n.seeker, n.hider, n.parts, n.cost, n.chosen,
                      n.watched, n.entropy_after});
  }
  for (int node : plan.critical_in_radius)
    v.critical_in_radius.push_back(bank.world().cell_of(node));
  v.expanded = plan.expanded;
  return v;
}

namespace {

json actions_json(const std::vector<Action>& actions) {
  json a = json::array();
  for (Action x : actions) a.push_back(std::string(action_name(x)));
  return a;
}

json parts_json(const CostParts& p) {
  return json{
      {"cdp_distance", p.cdp_distance}, {"task", p.task},       {"cone_steps", p.cone_steps},
      {"end_depth", p.end_depth},       {"caught", p.caught},   {"value", p.value},
      {"watch_steps", p.watch_steps},   {"entropy", p.entropy}, {"intercept", p.intercept}};
}

json node_json(const PlanNodeView& n) {
  json hider = json::array();
  for (const Pose& p : n.hider) hider.push_back(pose_json(p));
  return {{"parent", n.parent},
          {"depth", n.depth},
          {"action", std::string(action_name(n.action))},
          {"seeker", pose_json(n.seeker)},
          {"hider", std::move(hider)},
          {"parts", parts_json(n.parts)},
          {"cost", n.cost},
          {"chosen", n.chosen},
          {"watched", n.watched},
          {"entropy_after", n.entropy_after}};
}

}  // namespace

json to_json(const PlanView& p) {
  json strategies = json::array();
  for (const auto& s : p.strategies) {
    strategies.push_back({{"strategy", s.strategy},
                          {"cost", s.cost},
                          {"parts", parts_json(s.parts)},
                          {"actions", actions_json(s.actions)}});
  }
  json tree = json::array();
  for (const PlanNodeView& n : p.tree) tree.push_back(node_json(n));
  json critical = json::array();
  for (const Cell& c : p.critical_in_radius) critical.push_back(cell_json(c));
  return {{"action", std::string(action_name(p.action))},
          {"strategy", p.strategy},
          {"cost", p.cost},
          {"queue", actions_json(p.queue)},
          {"strategies", std::move(strategies)},
          {"tree", std::move(tree)},
          {"critical_in_radius", std::move(critical)},
          {"expanded", p.expanded}};
}

namespace {

json question_reply(const Question& q) {
  return {{"type", question_name(q.kind) == "open" ? "subtree" : question_name(q.kind)},
          {"id", q.id},
          {"step", q.step}};
}

json branch_json(const SubtreeBranch& b) {
  if (b.ended) return {{"ended", true}};
  return {{"hider", pose_json(b.hider)},
          {"caught", b.caught},
          {"best", parts_json(b.best)},
          {"cost", b.cost},
          {"next", b.next ? json(std::string(action_name(*b.next))) : json(nullptr)}};
}

json side_json(const WhatIfSide& s) {
  return {{"strategy", s.strategy}, {"cost", s.cost}, {"parts", parts_json(s.parts)}};
}

}  // namespace

json decision_message(const Question& q, const Pose& seeker, const Pose& hider,
                      const std::vector<double>& belief, double planning_ms, const PlanView& plan) {
  json j = question_reply(q);
  j["seeker"] = pose_json(seeker);
  j["hider"] = pose_json(hider);
  j["belief"] = belief;
  j["planning_ms"] = planning_ms;
  j["plan"] = to_json(plan);
  return j;
}

json subtree_message(const Question& q, const Subtree& tree, double ms) {
  json nodes = json::array();
  for (const SubtreeNode& n : tree.nodes) {
    json strategies = json::array();
    for (const SubtreeBranch& b : n.strategies) strategies.push_back(branch_json(b));
    nodes.push_back({{"path", actions_json(n.path)},
                     {"parent", n.parent},
                     {"depth", n.depth},
                     {"action", std::string(action_name(n.action))},
                     {"seeker", pose_json(n.seeker)},
                     {"chosen", n.chosen},
                     {"children", n.children},
                     {"strategies", std::move(strategies)}});
  }
  json j = question_reply(q);
  j["horizon"] = tree.horizon;
  j["path"] = actions_json(q.open.path);
  j["truncated"] = tree.truncated;
  j["expanded"] = tree.expanded;
  j["ms"] = ms;
  j["nodes"] = std::move(nodes);
  return j;
}

json what_if_message(const Question& q, const std::string& method, const std::string& config_json,
                     const PlanView& plan, const std::vector<WhatIfRow>& compare) {
  json rows = json::array();
  for (const WhatIfRow& r : compare) {
    rows.push_back({{"action", std::string(action_name(r.action))},
                    {"room", side_json(r.room)},
                    {"what_if", side_json(r.what_if)}});
  }
  json j = question_reply(q);
  j["method"] = method;
  j["config"] = json::parse(config_json);
  j["plan"] = to_json(plan);
  j["compare"] = std::move(rows);
  return j;
}

json case_message(const Question& q, const json& decision_case) {
  json j = question_reply(q);
  j["case"] = decision_case;
  return j;
}

json break_message(int step, BreakWhen when, const std::string& message) {
  return {{"type", "break"},
          {"step", step},
          {"when", std::string(break_when_name(when))},
          {"message", message}};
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

json to_json(const Hello& m) {
  json j = {{"type", "hello"},
            {"version", m.version},
            {"role", std::string(role_name(m.role))},
            {"room", m.room}};
  if (m.token) j["token"] = *m.token;
  if (m.resume) j["resume"] = *m.resume;
  return j;
}

json to_json(const ActionInput& m) {
  json j = {{"type", "action"}, {"step", m.step}, {"action", std::string(action_name(m.action))}};
  if (m.shown_ms) j["shown_ms"] = *m.shown_ms;
  if (m.pressed_ms) j["pressed_ms"] = *m.pressed_ms;
  return j;
}

json to_json(const Question& m) {
  json j = {{"type", std::string(question_name(m.kind))}, {"id", m.id}, {"step", m.step}};
  if (m.kind == QuestionKind::Open) {
    j["path"] = actions_json(m.open.path);
    j["depth"] = m.open.depth;
    j["max_nodes"] = m.open.max_nodes;
  }
  if (m.kind == QuestionKind::WhatIf) {
    if (m.method) j["method"] = *m.method;
    if (!m.seeker.empty()) j["seeker"] = to_json(SeekerSettings{m.seeker});
  }
  return j;
}

json to_json(const Breakpoints& m) {
  json set = json::array();
  for (const Breakpoint& b : m.set) {
    json e = {{"when", std::string(break_when_name(b.when))}};
    if (b.when == BreakWhen::EntropyBelow) e["nats"] = b.value;
    if (b.when == BreakWhen::OverBudget) e["ms"] = b.value;
    set.push_back(std::move(e));
  }
  return {{"type", "breakpoints"}, {"set", std::move(set)}};
}

json to_json(const Control& m) {
  return {{"type", "control"}, {"command", std::string(control_name(m.command))}};
}

json ping_message() { return {{"type", "ping"}}; }

}  // namespace cdp::session

// ---- the server's messages, read back -------------------------------------------------------

namespace cdp::session {

std::optional<ErrorCode> parse_error_code(std::string_view name) {
  for (int i = 0; i <= static_cast<int>(ErrorCode::ServerBusy); ++i) {
    const auto c = static_cast<ErrorCode>(i);
    if (error_code_name(c) == name) return c;
  }
  return std::nullopt;
}

namespace {

// The readers below throw a FieldError naming the field by its path ("plan.tree[3].seeker.row");
// the public parsers catch it and return it as a ProtocolError, so nothing escapes them.
struct FieldError {
  std::string message;
};

std::string at_path(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

const json& field(const json& obj, const std::string& path, std::string_view key) {
  if (!obj.is_object()) throw FieldError{"\"" + path + "\" must be an object"};
  const auto it = obj.find(key);
  if (it == obj.end()) throw FieldError{"missing field \"" + at_path(path, key) + "\""};
  return *it;
}

bool has(const json& obj, std::string_view key) { return obj.is_object() && obj.contains(key); }

long long integer(const json& v, const std::string& name, long long lo, long long hi) {
  long long x = 0;
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(hi))
      throw FieldError{"field \"" + name + "\" is out of range"};
    x = static_cast<long long>(u);
  } else if (v.is_number_integer()) {
    x = v.get<std::int64_t>();
  } else {
    throw FieldError{"field \"" + name + "\" must be an integer"};
  }
  if (x < lo || x > hi) {
    throw FieldError{"field \"" + name + "\" must be between " + std::to_string(lo) + " and " +
                     std::to_string(hi) + ", not " + std::to_string(x)};
  }
  return x;
}

int int_field(const json& obj, const std::string& path, std::string_view key, long long lo = 0,
              long long hi = std::numeric_limits<int>::max()) {
  return static_cast<int>(integer(field(obj, path, key), at_path(path, key), lo, hi));
}

double number_field(const json& obj, const std::string& path, std::string_view key) {
  const json& v = field(obj, path, key);
  if (!v.is_number()) throw FieldError{"field \"" + at_path(path, key) + "\" must be a number"};
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw FieldError{"field \"" + at_path(path, key) + "\" must be finite"};
  return x;
}

bool bool_field(const json& obj, const std::string& path, std::string_view key) {
  const json& v = field(obj, path, key);
  if (!v.is_boolean())
    throw FieldError{"field \"" + at_path(path, key) + "\" must be true or false"};
  return v.get<bool>();
}

// Fields added with the cdp-watch seeker. Session logs written before it lack them, and must
// still read back, as the defaults; a field that is there is checked like any other.
int int_field_or(const json& obj, const std::string& path, std::string_view key, int fallback) {
  return has(obj, key) ? int_field(obj, path, key) : fallback;
}

double number_field_or(const json& obj, const std::string& path, std::string_view key,
                       double fallback) {
  return has(obj, key) ? number_field(obj, path, key) : fallback;
}

bool bool_field_or(const json& obj, const std::string& path, std::string_view key, bool fallback) {
  return has(obj, key) ? bool_field(obj, path, key) : fallback;
}

std::string string_value(const json& v, const std::string& name) {
  if (!v.is_string()) throw FieldError{"field \"" + name + "\" must be a string"};
  return v.get<std::string>();
}

std::string string_field(const json& obj, const std::string& path, std::string_view key) {
  return string_value(field(obj, path, key), at_path(path, key));
}

std::optional<std::string> optional_string(const json& obj, const std::string& path,
                                           std::string_view key) {
  if (!has(obj, key)) return std::nullopt;
  return string_field(obj, path, key);
}

const json& array_field(const json& obj, const std::string& path, std::string_view key) {
  const json& v = field(obj, path, key);
  if (!v.is_array()) throw FieldError{"field \"" + at_path(path, key) + "\" must be an array"};
  return v;
}

std::string index_path(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

std::vector<double> numbers_field(const json& obj, const std::string& path, std::string_view key) {
  const json& a = array_field(obj, path, key);
  std::vector<double> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number())
      throw FieldError{"field \"" + index_path(at_path(path, key), i) + "\" must be a number"};
    out.push_back(a[i].get<double>());
  }
  return out;
}

Action action_value(const json& v, const std::string& name) {
  const std::string s = string_value(v, name);
  const auto a = parse_action(s);
  if (!a) {
    throw FieldError{"field \"" + name +
                     "\" must be one of stay, E, NE, N, NW, W, SW, S, SE, not \"" +
                     s.substr(0, 32) + "\""};
  }
  return *a;
}

std::vector<Action> actions_field(const json& obj, const std::string& path, std::string_view key) {
  const json& a = array_field(obj, path, key);
  std::vector<Action> out;
  for (std::size_t i = 0; i < a.size(); ++i)
    out.push_back(action_value(a[i], index_path(at_path(path, key), i)));
  return out;
}

constexpr long long kMaxCoordinate = 1 << 20;

Cell cell_value(const json& v, const std::string& name, std::size_t size = 2) {
  if (!v.is_array() || v.size() != size) {
    throw FieldError{"field \"" + name + "\" must be an array of " + std::to_string(size) +
                     (size == 2 ? " integers [row, col]" : " values [row, col, ...]")};
  }
  return {static_cast<int>(integer(v[0], name + "[0]", 0, kMaxCoordinate)),
          static_cast<int>(integer(v[1], name + "[1]", 0, kMaxCoordinate))};
}

std::vector<Cell> cells_field(const json& obj, const std::string& path, std::string_view key) {
  const json& a = array_field(obj, path, key);
  std::vector<Cell> out;
  for (std::size_t i = 0; i < a.size(); ++i)
    out.push_back(cell_value(a[i], index_path(at_path(path, key), i)));
  return out;
}

Pose pose_value(const json& v, const std::string& name) {
  if (!v.is_object()) throw FieldError{"field \"" + name + "\" must be a pose {row, col, heading}"};
  Pose p;
  p.cell.row = static_cast<int>(integer(field(v, name, "row"), name + ".row", 0, kMaxCoordinate));
  p.cell.col = static_cast<int>(integer(field(v, name, "col"), name + ".col", 0, kMaxCoordinate));
  const std::string h = string_field(v, name, "heading");
  const auto heading = parse_heading(h);
  if (!heading) {
    throw FieldError{"field \"" + name +
                     ".heading\" must be one of E, NE, N, NW, W, SW, S, SE, not \"" +
                     h.substr(0, 32) + "\""};
  }
  p.heading = *heading;
  return p;
}

Pose pose_field(const json& obj, const std::string& path, std::string_view key) {
  return pose_value(field(obj, path, key), at_path(path, key));
}

// A plan's "parts", or a subtree branch's "best": the cost parts of a branch.
CostParts parts_field(const json& obj, const std::string& path, std::string_view key = "parts") {
  const json& p = field(obj, path, key);
  const std::string name = at_path(path, key);
  CostParts c;
  c.cdp_distance = int_field(p, name, "cdp_distance", std::numeric_limits<int>::min());
  c.task = int_field(p, name, "task", std::numeric_limits<int>::min());
  c.cone_steps = int_field(p, name, "cone_steps");
  c.end_depth = int_field(p, name, "end_depth");
  c.caught = bool_field(p, name, "caught");
  c.value = number_field(p, name, "value");
  c.watch_steps = int_field_or(p, name, "watch_steps", 0);
  c.entropy = int_field_or(p, name, "entropy", 0);
  c.intercept = bool_field_or(p, name, "intercept", false);
  return c;
}

std::string status_field(const json& obj) {
  const std::string s = string_field(obj, "", "status");
  for (const char* known : {"waiting", "running", "paused", "hider_away", "ended"}) {
    if (s == known) return s;
  }
  throw FieldError{
      "field \"status\" must be waiting, running, paused, hider_away or ended, not \"" +
      s.substr(0, 32) + "\""};
}

MapLayout read_map_layout(const json& m) {
  const std::string path = "map";
  if (!m.is_object()) throw FieldError{"field \"map\" must be an object"};
  MapLayout l;
  l.name = string_field(m, path, "name");
  l.rows = int_field(m, path, "rows", 1, kMaxCoordinate);
  l.cols = int_field(m, path, "cols", 1, kMaxCoordinate);
  l.cell_size = number_field(m, path, "cell_size");
  l.connectivity = int_field(m, path, "connectivity", 4, 8);
  if (l.connectivity != 4 && l.connectivity != 8)
    throw FieldError{"field \"map.connectivity\" must be 4 or 8"};
  const json& fov = field(m, path, "field_of_view");
  l.field_of_view.angle_degrees = number_field(fov, "map.field_of_view", "angle");
  l.field_of_view.range_cells = number_field(fov, "map.field_of_view", "range");
  if (!has(m, "grid")) return l;
  const json& legend = field(m, path, "legend");
  if (!legend.is_object()) throw FieldError{"field \"map.legend\" must be an object"};
  for (const auto& [symbol, meaning] : legend.items()) {
    if (symbol.size() != 1)
      throw FieldError{"field \"map.legend\" has the key \"" + symbol.substr(0, 16) +
                       "\", not one character"};
    l.legend.emplace_back(symbol[0], string_value(meaning, "map.legend." + symbol));
  }
  const json& grid = array_field(m, path, "grid");
  if (grid.size() != static_cast<std::size_t>(l.rows))
    throw FieldError{"field \"map.grid\" has " + std::to_string(grid.size()) + " rows, not " +
                     std::to_string(l.rows)};
  for (std::size_t r = 0; r < grid.size(); ++r) {
    const std::string name = index_path("map.grid", r);
    std::string line = string_value(grid[r], name);
    if (line.size() != static_cast<std::size_t>(l.cols))
      throw FieldError{"field \"" + name + "\" has " + std::to_string(line.size()) +
                       " symbols, not " + std::to_string(l.cols)};
    for (char ch : line) {
      bool known = false;
      for (const auto& [symbol, meaning] : l.legend) known = known || symbol == ch;
      if (!known)
        throw FieldError{"field \"" + name + "\" holds '" + std::string(1, ch) +
                         "', which is not in map.legend"};
    }
    l.grid.push_back(std::move(line));
  }
  auto on_map = [&](const Cell& c, const std::string& name) {
    if (c.row >= l.rows || c.col >= l.cols)
      throw FieldError{"field \"" + name + "\" is off the " + std::to_string(l.rows) + " x " +
                       std::to_string(l.cols) + " map"};
  };
  const json& objects = array_field(m, path, "objects");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string name = index_path("map.objects", i);
    MapLayout::Object o;
    o.name = string_field(objects[i], name, "name");
    const std::string symbol = string_field(objects[i], name, "symbol");
    if (symbol.size() != 1) throw FieldError{"field \"" + name + ".symbol\" must be one character"};
    o.symbol = symbol[0];
    o.cells = cells_field(objects[i], name, "cells");
    for (std::size_t k = 0; k < o.cells.size(); ++k)
      on_map(o.cells[k], index_path(name + ".cells", k));
    l.objects.push_back(std::move(o));
  }
  const json& spots = array_field(m, path, "hiding_spots");
  for (std::size_t i = 0; i < spots.size(); ++i) {
    const std::string name = index_path("map.hiding_spots", i);
    MapLayout::Spot s;
    s.name = string_field(spots[i], name, "name");
    s.cell = cell_value(field(spots[i], name, "cell"), name + ".cell");
    on_map(s.cell, name + ".cell");
    s.object = string_field(spots[i], name, "object");
    l.hiding_spots.push_back(std::move(s));
  }
  return l;
}

PlanView read_plan(const json& p) {
  const std::string path = "plan";
  if (!p.is_object()) throw FieldError{"field \"plan\" must be an object or null"};
  PlanView v;
  v.action = action_value(field(p, path, "action"), "plan.action");
  v.strategy = string_field(p, path, "strategy");
  v.cost = number_field(p, path, "cost");
  v.queue = actions_field(p, path, "queue");
  v.expanded = integer(field(p, path, "expanded"), "plan.expanded", 0,
                       std::numeric_limits<long long>::max());
  v.critical_in_radius = cells_field(p, path, "critical_in_radius");
  const json& strategies = array_field(p, path, "strategies");
  for (std::size_t i = 0; i < strategies.size(); ++i) {
    const std::string name = index_path("plan.strategies", i);
    PlanStrategyView s;
    s.strategy = string_field(strategies[i], name, "strategy");
    s.cost = number_field(strategies[i], name, "cost");
    s.parts = parts_field(strategies[i], name);
    s.actions = actions_field(strategies[i], name, "actions");
    v.strategies.push_back(std::move(s));
  }
  const json& tree = array_field(p, path, "tree");
  for (std::size_t i = 0; i < tree.size(); ++i) {
    const std::string name = index_path("plan.tree", i);
    PlanNodeView n;
    n.parent = int_field(tree[i], name, "parent", -1);
    n.depth = int_field(tree[i], name, "depth");
    if (i == 0 && (n.parent != -1 || n.depth != 0))
      throw FieldError{"field \"" + name + "\" must be the root: parent -1, depth 0"};
    if (i > 0) {
      if (n.parent < 0 || static_cast<std::size_t>(n.parent) >= i)
        throw FieldError{"field \"" + name + ".parent\" must name an earlier node, not " +
                         std::to_string(n.parent)};
      if (n.depth != v.tree[static_cast<std::size_t>(n.parent)].depth + 1)
        throw FieldError{"field \"" + name + ".depth\" must be one more than its parent's"};
    }
    n.action = action_value(field(tree[i], name, "action"), name + ".action");
    n.seeker = pose_field(tree[i], name, "seeker");
    const json& hider = array_field(tree[i], name, "hider");
    if (hider.size() != strategies.size())
      throw FieldError{"field \"" + name + ".hider\" must hold one pose per strategy (" +
                       std::to_string(strategies.size()) + ")"};
    for (std::size_t k = 0; k < hider.size(); ++k)
      n.hider.push_back(pose_value(hider[k], index_path(name + ".hider", k)));
    n.parts = parts_field(tree[i], name);
    n.cost = number_field(tree[i], name, "cost");
    n.chosen = bool_field(tree[i], name, "chosen");
    n.watched = bool_field_or(tree[i], name, "watched", false);
    n.entropy_after = number_field_or(tree[i], name, "entropy_after", 0);
    v.tree.push_back(std::move(n));
  }
  return v;
}

void check_version(const json& obj) {
  const int version = int_field(obj, "", "version");
  if (version != kProtocolVersion)
    throw FieldError{"the server speaks protocol version " + std::to_string(version) +
                     ", this client " + std::to_string(kProtocolVersion)};
}

WelcomeMessage read_welcome(const json& obj) {
  check_version(obj);
  WelcomeMessage w;
  const std::string role = string_field(obj, "", "role");
  const auto r = parse_role(role);
  if (!r)
    throw FieldError{"field \"role\" must be hider, inspector or spectator, not \"" +
                     role.substr(0, 32) + "\""};
  w.role = *r;
  w.room = string_field(obj, "", "room");
  w.resume_token = optional_string(obj, "", "resume_token");
  w.map = read_map_layout(field(obj, "", "map"));
  w.show_map = bool_field(obj, "", "show_map");
  w.your_strategy = optional_string(obj, "", "your_strategy");
  w.hider_strategy = optional_string(obj, "", "hider_strategy");
  w.method = optional_string(obj, "", "method");
  if (has(obj, "strategies")) {
    const json& s = array_field(obj, "", "strategies");
    for (std::size_t i = 0; i < s.size(); ++i)
      w.strategies.push_back(string_value(s[i], index_path("strategies", i)));
  }
  if (has(obj, "history")) {
    const json& h = array_field(obj, "", "history");
    for (std::size_t i = 0; i < h.size(); ++i) {
      const std::string at = index_path("history", i);
      HistoryEntry e;
      e.step = int_field(h[i], at, "step");
      e.belief = numbers_field(h[i], at, "belief");
      e.planning_ms = number_field(h[i], at, "planning_ms");
      e.mode = string_field(h[i], at, "mode");
      e.overrun = bool_field(h[i], at, "overrun");
      w.history.push_back(std::move(e));
    }
  }
  w.step_limit = int_field(obj, "", "step_limit", 1);
  w.step_period_ms = int_field(obj, "", "step_period_ms");
  w.status = status_field(obj);
  return w;
}

StateMessage read_state(const json& obj) {
  StateMessage m;
  m.step = int_field(obj, "", "step");
  m.step_limit = int_field(obj, "", "step_limit", 1);
  m.hider = pose_field(obj, "", "hider");
  m.view = cells_field(obj, "", "view");
  if (has(obj, "blocked_in_view")) {
    const json& b = array_field(obj, "", "blocked_in_view");
    std::vector<std::pair<Cell, char>> blocked;
    for (std::size_t i = 0; i < b.size(); ++i) {
      const std::string name = index_path("blocked_in_view", i);
      const Cell c = cell_value(b[i], name, 3);
      const std::string symbol = string_value(b[i][2], name + "[2]");
      if (symbol.size() != 1) throw FieldError{"field \"" + name + "[2]\" must be one character"};
      blocked.emplace_back(c, symbol[0]);
    }
    m.blocked_in_view = std::move(blocked);
  }
  if (has(obj, "seeker")) m.seeker = pose_field(obj, "", "seeker");
  m.status = status_field(obj);
  return m;
}

InspectMessage read_inspect(const json& obj) {
  InspectMessage m;
  m.step = int_field(obj, "", "step");
  m.step_limit = int_field(obj, "", "step_limit", 1);
  m.hider = pose_field(obj, "", "hider");
  m.seeker = pose_field(obj, "", "seeker");
  m.hider_sees_seeker = bool_field(obj, "", "hider_sees_seeker");
  m.seeker_sees_hider = bool_field(obj, "", "seeker_sees_hider");
  if (has(obj, "hider_action"))
    m.hider_action = action_value(obj.at("hider_action"), "hider_action");
  if (has(obj, "seeker_action"))
    m.seeker_action = action_value(obj.at("seeker_action"), "seeker_action");
  m.hider_input = optional_string(obj, "", "hider_input");
  const json& belief = array_field(obj, "", "belief");
  for (std::size_t i = 0; i < belief.size(); ++i) {
    const std::string name = index_path("belief", i);
    const double p = number_field(belief[i], name, "p");
    if (p < 0 || p > 1) throw FieldError{"field \"" + name + ".p\" must be between 0 and 1"};
    m.belief.emplace_back(string_field(belief[i], name, "strategy"), p);
  }
  m.mode = string_field(obj, "", "mode");
  m.planning_ms = number_field(obj, "", "planning_ms");
  m.overrun = bool_field(obj, "", "overrun");
  const json& plan = field(obj, "", "plan");
  if (!plan.is_null()) m.plan = read_plan(plan);
  m.status = status_field(obj);
  return m;
}

CdpMapMessage read_cdp_map(const json& obj) {
  CdpMapMessage m;
  m.theta = int_field(obj, "", "theta");
  m.radius = int_field(obj, "", "radius");
  const json& d = array_field(obj, "", "divergence");
  for (std::size_t i = 0; i < d.size(); ++i) {
    const std::string name = index_path("divergence", i);
    const Cell c = cell_value(d[i], name, 3);
    m.divergence.emplace_back(c, static_cast<int>(integer(d[i][2], name + "[2]", 0, 1 << 20)));
  }
  m.critical = cells_field(obj, "", "critical");
  return m;
}

EndMessage read_end(const json& obj) {
  EndMessage e;
  e.outcome = string_field(obj, "", "outcome");
  if (e.outcome != "caught" && e.outcome != "escaped" && e.outcome != "abandoned")
    throw FieldError{"field \"outcome\" must be caught, escaped or abandoned, not \"" +
                     e.outcome.substr(0, 32) + "\""};
  e.step = int_field(obj, "", "step");
  return e;
}

ErrorNotice read_error(const json& obj) {
  const std::string code = string_field(obj, "", "code");
  const auto c = parse_error_code(code);
  if (!c)
    throw FieldError{"field \"code\" is not an error code of protocol 1: \"" + code.substr(0, 32) +
                     "\""};
  ErrorNotice n{ProtocolError{*c, string_field(obj, "", "message")}, std::nullopt};
  if (has(obj, "id")) n.id = int_field(obj, "", "id");
  return n;
}

// ---- the planner debugger's answers ----

DecisionReply read_decision(const json& obj) {
  DecisionReply r;
  r.id = int_field(obj, "", "id");
  r.step = int_field(obj, "", "step");
  r.seeker = pose_field(obj, "", "seeker");
  r.hider = pose_field(obj, "", "hider");
  r.belief = numbers_field(obj, "", "belief");
  r.planning_ms = number_field(obj, "", "planning_ms");
  r.plan = read_plan(field(obj, "", "plan"));
  if (r.belief.size() != r.plan.strategies.size())
    throw FieldError{"field \"belief\" must hold one number per strategy of the plan (" +
                     std::to_string(r.plan.strategies.size()) + ")"};
  return r;
}

// One strategy at a subtree node: {"ended": true}, or its hider, catch, best branch and next
// action.
SubtreeBranch read_subtree_branch(const json& b, const std::string& name) {
  if (!b.is_object()) throw FieldError{"field \"" + name + "\" must be an object"};
  SubtreeBranch s;
  if (has(b, "ended")) {
    if (!bool_field(b, name, "ended"))
      throw FieldError{"field \"" + name + ".ended\" must be true when given"};
    s.ended = true;
    return s;
  }
  s.hider = pose_field(b, name, "hider");
  s.caught = bool_field(b, name, "caught");
  const json& next = field(b, name, "next");
  if (!next.is_null()) s.next = action_value(next, name + ".next");
  s.cost = number_field(b, name, "cost");
  s.best = parts_field(b, name, "best");
  return s;
}

SubtreeNode read_subtree_node(const json& n, const std::string& name) {
  if (!n.is_object()) throw FieldError{"field \"" + name + "\" must be an object"};
  SubtreeNode s;
  s.path = actions_field(n, name, "path");
  s.parent = int_field(n, name, "parent", -1);
  s.depth = int_field(n, name, "depth");
  s.action = action_value(field(n, name, "action"), name + ".action");
  s.seeker = pose_field(n, name, "seeker");
  s.chosen = bool_field(n, name, "chosen");
  s.children = int_field(n, name, "children", 0, kActionCount);
  const json& strategies = array_field(n, name, "strategies");
  for (std::size_t i = 0; i < strategies.size(); ++i)
    s.strategies.push_back(read_subtree_branch(strategies[i], index_path(name + ".strategies", i)));
  return s;
}

// The nodes hang by their paths: the opened node first, at the answer's path, every other one
// action below an earlier node, each as deep as its path is long and with one entry per strategy.
void check_subtree_shape(const std::vector<Action>& path, const Subtree& tree) {
  if (tree.nodes.empty()) throw FieldError{"field \"nodes\" must hold the opened node at least"};
  for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
    const std::string name = index_path("nodes", i);
    const SubtreeNode& n = tree.nodes[i];
    if (n.depth != static_cast<int>(n.path.size()) || n.depth > tree.horizon)
      throw FieldError{"field \"" + name + ".depth\" must be its path's length (" +
                       std::to_string(n.path.size()) + "), at most the horizon " +
                       std::to_string(tree.horizon) + ", not " + std::to_string(n.depth)};
    if (n.action != (n.path.empty() ? Action::Stay : n.path.back()))
      throw FieldError{"field \"" + name + ".action\" must be the last of its path"};
    if (n.strategies.size() != tree.nodes.front().strategies.size())
      throw FieldError{"field \"" + name + ".strategies\" must have as many entries as nodes[0]'s"};
    if (i == 0) {
      if (n.parent != -1 || n.path != path)
        throw FieldError{"field \"nodes[0]\" must be the opened node: parent -1, at \"path\""};
      continue;
    }
    if (n.parent < 0 || static_cast<std::size_t>(n.parent) >= i)
      throw FieldError{"field \"" + name + ".parent\" must name an earlier node, not " +
                       std::to_string(n.parent)};
    const std::vector<Action>& up = tree.nodes[static_cast<std::size_t>(n.parent)].path;
    if (n.path.size() != up.size() + 1 || !std::equal(up.begin(), up.end(), n.path.begin()))
      throw FieldError{"field \"" + name + ".path\" must be one action below its parent's"};
  }
}

SubtreeReply read_subtree(const json& obj) {
  SubtreeReply r;
  r.id = int_field(obj, "", "id");
  r.step = int_field(obj, "", "step");
  r.path = actions_field(obj, "", "path");
  r.tree.horizon = int_field(obj, "", "horizon", 1);
  r.tree.truncated = bool_field(obj, "", "truncated");
  r.tree.expanded = static_cast<long>(
      integer(field(obj, "", "expanded"), "expanded", 0, std::numeric_limits<long>::max()));
  r.ms = number_field(obj, "", "ms");
  const json& nodes = array_field(obj, "", "nodes");
  for (std::size_t i = 0; i < nodes.size(); ++i)
    r.tree.nodes.push_back(read_subtree_node(nodes[i], index_path("nodes", i)));
  check_subtree_shape(r.path, r.tree);
  return r;
}

WhatIfSide read_what_if_side(const json& row, const std::string& path, std::string_view key) {
  const json& s = field(row, path, key);
  const std::string name = at_path(path, key);
  if (!s.is_object()) throw FieldError{"field \"" + name + "\" must be an object"};
  return {string_field(s, name, "strategy"), number_field(s, name, "cost"), parts_field(s, name)};
}

// The first actions compared: the room's and the what-if's, one row when they are the same.
std::vector<WhatIfRow> read_compare(const json& obj, Action what_if_action) {
  const json& rows = array_field(obj, "", "compare");
  if (rows.empty() || rows.size() > 2)
    throw FieldError{"field \"compare\" must hold one or two first actions, not " +
                     std::to_string(rows.size())};
  std::vector<WhatIfRow> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string name = index_path("compare", i);
    out.push_back({action_value(field(rows[i], name, "action"), name + ".action"),
                   read_what_if_side(rows[i], name, "room"),
                   read_what_if_side(rows[i], name, "what_if")});
  }
  if (std::none_of(out.begin(), out.end(),
                   [&](const WhatIfRow& r) { return r.action == what_if_action; }))
    throw FieldError{"field \"compare\" must score the what-if's action " +
                     std::string(action_name(what_if_action))};
  return out;
}

WhatIfReply read_what_if(const json& obj) {
  WhatIfReply r;
  r.id = int_field(obj, "", "id");
  r.step = int_field(obj, "", "step");
  r.method = string_field(obj, "", "method");
  if (!planning_method(r.method))
    throw FieldError{
        "field \"method\" must be a planning method (cdp, distance, cdp-watch), not \"" +
        r.method.substr(0, 32) + "\""};
  const json& config = field(obj, "", "config");
  if (!config.is_object())
    throw FieldError{"field \"config\" must be an object of the seeker's settings"};
  r.config_json = config.dump();
  r.plan = read_plan(field(obj, "", "plan"));
  r.compare = read_compare(obj, r.plan.action);
  return r;
}

CaseReply read_case(const json& obj) {
  CaseReply r;
  r.id = int_field(obj, "", "id");
  r.step = int_field(obj, "", "step");
  const json& c = field(obj, "", "case");
  if (!c.is_object()) throw FieldError{"field \"case\" must be an object: a decision case"};
  if (string_field(c, "case", "format") != "cdp-decision-case")
    throw FieldError{"field \"case.format\" must be \"cdp-decision-case\""};
  r.decision_case = c;
  return r;
}

// The room's whole set, read as the server reads an inspector's.
Breakpoints read_breakpoints(const json& obj) {
  const auto parsed = parse_breakpoints(obj);
  if (!parsed) throw FieldError{parsed.error().message};
  return std::get<Breakpoints>(parsed.value());
}

BreakNotice read_break(const json& obj) {
  BreakNotice b;
  b.step = int_field(obj, "", "step");
  const std::string when = string_field(obj, "", "when");
  const auto w = parse_break_when(when);
  if (!w)
    throw FieldError{"field \"when\" must be " + std::string(kBreakWhenNames) + ", not \"" +
                     when.substr(0, 32) + "\""};
  b.when = *w;
  b.message = string_field(obj, "", "message");
  return b;
}

}  // namespace

Parsed<ServerMessage> parse_server_message(std::string_view text) noexcept {
  try {
    const json obj = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (obj.is_discarded())
      return ProtocolError{ErrorCode::BadJson, "the message is not valid JSON"};
    if (!obj.is_object())
      return ProtocolError{ErrorCode::BadJson, "the message must be a JSON object"};
    const std::string type = string_field(obj, "", "type");
    if (type == "welcome") return ServerMessage{read_welcome(obj)};
    if (type == "state") return ServerMessage{read_state(obj)};
    if (type == "inspect") return ServerMessage{read_inspect(obj)};
    if (type == "cdp_map") return ServerMessage{read_cdp_map(obj)};
    if (type == "end") return ServerMessage{read_end(obj)};
    if (type == "error") return ServerMessage{read_error(obj)};
    if (type == "pong") return ServerMessage{Pong{}};
    if (type == "decision") return ServerMessage{read_decision(obj)};
    if (type == "subtree") return ServerMessage{read_subtree(obj)};
    if (type == "what_if") return ServerMessage{read_what_if(obj)};
    if (type == "case") return ServerMessage{read_case(obj)};
    if (type == "breakpoints") return ServerMessage{read_breakpoints(obj)};
    if (type == "break") return ServerMessage{read_break(obj)};
    return ProtocolError{ErrorCode::UnknownType,
                         "unknown message type \"" + type.substr(0, 64) +
                             "\" (expected welcome, state, inspect, cdp_map, end, error, pong, "
                             "decision, subtree, what_if, case, breakpoints or break)"};
  } catch (const FieldError& e) {
    return ProtocolError{ErrorCode::BadField, e.message};
  } catch (const std::exception& e) {
    return ProtocolError{ErrorCode::BadJson,
                         std::string("the message could not be read: ") + e.what()};
  }
}

Parsed<MapLayout> parse_map_layout(const json& map) noexcept {
  try {
    return read_map_layout(map);
  } catch (const FieldError& e) {
    return ProtocolError{ErrorCode::BadField, e.message};
  } catch (const std::exception& e) {
    return ProtocolError{ErrorCode::BadJson, std::string("the map could not be read: ") + e.what()};
  }
}

Parsed<PlanView> parse_plan(const json& plan) noexcept {
  try {
    return read_plan(plan);
  } catch (const FieldError& e) {
    return ProtocolError{ErrorCode::BadField, e.message};
  } catch (const std::exception& e) {
    return ProtocolError{ErrorCode::BadJson,
                         std::string("the plan could not be read: ") + e.what()};
  }
}

}  // namespace cdp::session
