// The protocol's parsers: every client message, every way it can be wrong, and never a throw;
// the room request's fields; and the shapes of the server's messages.

#include "cdp/session/protocol.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "cdp/planning/rhp_planner.hpp"
#include "cdp/planning/seekers.hpp"
#include "test_environment.hpp"

namespace cdp::session {
namespace {

using nlohmann::json;

using test::environment;

ErrorCode code_of(std::string_view text) {
  const auto p = parse_client_message(text);
  EXPECT_FALSE(p.ok()) << text;
  return p.ok() ? ErrorCode::Internal : p.error().code;
}

TEST(Protocol, ParsesEachClientMessage) {
  const auto hello = parse_client_message(
      R"({"type":"hello","version":1,"role":"inspector","room":"ABCDE","token":"t"})");
  ASSERT_TRUE(hello.ok());
  const auto& h = std::get<Hello>(hello.value());
  EXPECT_EQ(h.version, 1);
  EXPECT_EQ(h.role, Role::Inspector);
  EXPECT_EQ(h.room, "ABCDE");
  EXPECT_EQ(h.token, "t");
  EXPECT_FALSE(h.resume);

  const auto action = parse_client_message(R"({"type":"action","step":12,"action":"NE"})");
  ASSERT_TRUE(action.ok());
  EXPECT_EQ(std::get<ActionInput>(action.value()).step, 12);
  EXPECT_EQ(std::get<ActionInput>(action.value()).action, Action::NE);
  for (Action a : kAllActions) {
    const auto p = parse_client_message(
        json{{"type", "action"}, {"step", 0}, {"action", std::string(action_name(a))}}.dump());
    ASSERT_TRUE(p.ok());
    EXPECT_EQ(std::get<ActionInput>(p.value()).action, a);
  }
  const auto control = parse_client_message(R"({"type":"control","command":"step"})");
  ASSERT_TRUE(control.ok());
  EXPECT_EQ(std::get<Control>(control.value()).command, ControlCommand::Step);
  EXPECT_TRUE(std::holds_alternative<Ping>(parse_client_message(R"({"type":"ping"})").value()));
}

TEST(Protocol, BadInputIsAnErrorWithACodeNeverAThrow) {
  EXPECT_EQ(code_of(""), ErrorCode::BadJson);
  EXPECT_EQ(code_of("{"), ErrorCode::BadJson);
  EXPECT_EQ(code_of("null"), ErrorCode::BadJson);
  EXPECT_EQ(code_of("42"), ErrorCode::BadJson);
  EXPECT_EQ(code_of(std::string("\xff\xfe", 2)), ErrorCode::BadJson);
  EXPECT_EQ(code_of(R"({"type":null})"), ErrorCode::BadField);
  EXPECT_EQ(code_of(R"({"kind":"ping"})"), ErrorCode::BadField);
  EXPECT_EQ(code_of(R"({"type":"PING"})"), ErrorCode::UnknownType);
  EXPECT_EQ(code_of(R"({"type":"hello","version":1.5,"role":"hider","room":"A"})"),
            ErrorCode::UnsupportedVersion);
  EXPECT_EQ(code_of(R"({"type":"hello","version":99999999999999999999,"role":"hider","room":"A"})"),
            ErrorCode::UnsupportedVersion);
  EXPECT_EQ(code_of(R"({"type":"hello","version":1,"role":"hider","room":5})"),
            ErrorCode::BadField);
  EXPECT_EQ(code_of(R"({"type":"hello","version":1,"role":"hider","room":"A","token":5})"),
            ErrorCode::BadField);
  EXPECT_EQ(code_of(R"({"type":"action","step":"3","action":"N"})"), ErrorCode::BadField);
  EXPECT_EQ(code_of(R"({"type":"action","step":3,"action":"north"})"), ErrorCode::BadField);
  EXPECT_EQ(code_of(R"({"type":"action","step":3})"), ErrorCode::BadField);
  EXPECT_EQ(code_of(R"({"type":"control"})"), ErrorCode::BadField);
  // Deep nesting and long strings are refused or read, not crashed on.
  const std::string deep = std::string(10000, '[') + std::string(10000, ']');
  EXPECT_EQ(code_of(deep), ErrorCode::BadJson);
  EXPECT_EQ(code_of(R"({"type":"hello","version":1,"role":"hider","room":")" +
                    std::string(1000, 'A') + "\"}"),
            ErrorCode::BadField);
  const auto p = parse_client_message(R"({"type":"frobnicate"})");
  EXPECT_NE(p.error().message.find("frobnicate"), std::string::npos);
}

// ---- Strictness (docs/protocol.md): one rule for every message the server reads ----------------

ProtocolError error_of(std::string_view text) {
  const auto p = parse_client_message(text);
  EXPECT_FALSE(p.ok()) << text;
  return p.ok() ? ProtocolError{ErrorCode::Internal, ""} : p.error();
}

ProtocolError room_error_of(std::string_view body) {
  const auto p = parse_room_request(body);
  EXPECT_FALSE(p.ok()) << body;
  return p.ok() ? ProtocolError{ErrorCode::Internal, ""} : p.error();
}

bool names(const ProtocolError& e, const std::string& field) {
  return e.message.find("\"" + field + "\"") != std::string::npos;
}

TEST(ProtocolStrictness, UnknownFieldsAreRefusedInEveryMessageNamingTheField) {
  for (const char* text :
       {R"({"type":"hello","version":1,"role":"hider","room":"A","colour":"red"})",
        R"({"type":"action","step":0,"action":"N","colour":"red"})",
        R"({"type":"control","command":"pause","colour":"red"})",
        R"({"type":"ping","colour":1})"}) {
    const ProtocolError e = error_of(text);
    EXPECT_EQ(e.code, ErrorCode::BadField) << text;
    EXPECT_TRUE(names(e, "colour")) << text << " -> " << e.message;
  }
  // An action naming a room is not taken as one for the sender's own room.
  const ProtocolError e = error_of(R"({"type":"action","step":0,"action":"N","room":"OTHER"})");
  EXPECT_EQ(e.code, ErrorCode::BadField);
  EXPECT_EQ(e.message, "unknown field \"room\" in an action");
  // The same rule in the room request, and inside its "seeker".
  EXPECT_EQ(room_error_of(R"({"map":"m","colour":"red"})").message,
            "unknown field \"colour\" in the room request");
  EXPECT_EQ(room_error_of(R"({"map":"m","seeker":{"colour":1}})").code, ErrorCode::BadField);
  // Every documented field is still taken.
  EXPECT_TRUE(
      parse_client_message(
          R"({"type":"hello","version":1,"role":"hider","room":"A","token":"t","resume":"r"})")
          .ok());
}

TEST(ProtocolStrictness, IntegersAreWrittenAsIntegersAndMinusZeroIsNotZero) {
  for (const char* step : {"1.0", "1e0", "1.5", "-0", "-0.0", "0.0", "\"1\"", "true", "null"}) {
    const std::string text =
        std::string(R"({"type":"action","step":)") + step + R"(,"action":"N"})";
    const ProtocolError e = error_of(text);
    EXPECT_EQ(e.code, ErrorCode::BadField) << text;
    EXPECT_TRUE(names(e, "step")) << text << " -> " << e.message;
  }
  // A step is never negative: -1 is a bad field, not a step out of turn.
  const ProtocolError minus_one = error_of(R"({"type":"action","step":-1,"action":"N"})");
  EXPECT_EQ(minus_one.code, ErrorCode::BadField);
  EXPECT_EQ(minus_one.message, "field \"step\" must be between 0 and 2147483647, not -1");
  const auto zero = parse_client_message(R"({"type":"action","step":0,"action":"N"})");
  ASSERT_TRUE(zero.ok());
  EXPECT_EQ(std::get<ActionInput>(zero.value()).step, 0);
  // The room request's integers, the seed and the seeker's integer settings alike.
  EXPECT_TRUE(names(room_error_of(R"({"map":"m","step_limit":100.0})"), "step_limit"));
  EXPECT_TRUE(names(room_error_of(R"({"map":"m","step_period_ms":-0})"), "step_period_ms"));
  EXPECT_TRUE(names(room_error_of(R"({"map":"m","seed":-0})"), "seed"));
  EXPECT_TRUE(names(room_error_of(R"({"map":"m","seed":1.0})"), "seed"));
  EXPECT_TRUE(names(room_error_of(R"({"map":"m","seeker":{"cdp_radius":-0}})"), "cdp_radius"));
  EXPECT_TRUE(names(room_error_of(R"({"map":"m","seeker":{"horizon":5.0}})"), "horizon"));
  const auto zeros = parse_room_request(R"({"map":"m","step_period_ms":0,"seed":0})");
  ASSERT_TRUE(zeros.ok()) << zeros.error().message;
  EXPECT_EQ(zeros.value().step_period_ms, 0);
  EXPECT_EQ(zeros.value().seed, 0u);
  // A number field takes -0 as the number it is.
  const auto lambda = parse_room_request(R"({"map":"m","seeker":{"lambda_cdp":-0}})");
  ASSERT_TRUE(lambda.ok()) << lambda.error().message;
  SeekerConfig config;
  apply_seeker_settings(lambda.value().seeker, config);
  EXPECT_EQ(config.rhp.lambda_cdp, 0.0);
}

TEST(ProtocolStrictness, AKeyGivenTwiceIsRefusedNamingIt) {
  ProtocolError e = error_of(R"({"type":"action","step":1,"step":2,"action":"N"})");
  EXPECT_EQ(e.code, ErrorCode::BadField);
  EXPECT_EQ(e.message, "field \"step\" is given twice in the message");
  e = error_of(R"({"type":"ping","type":"hello","version":1,"role":"hider","room":"A"})");
  EXPECT_EQ(e.code, ErrorCode::BadField);
  EXPECT_TRUE(names(e, "type")) << e.message;
  // Twice with the same value is refused too: the rule is about the text, not the values.
  EXPECT_EQ(error_of(R"({"type":"ping","type":"ping"})").code, ErrorCode::BadField);
  // Before the version is looked at: the hello is not one reading.
  EXPECT_EQ(error_of(R"({"type":"hello","version":1,"version":2,"role":"hider","room":"A"})").code,
            ErrorCode::BadField);
  e = room_error_of(R"({"map":"a","map":"b"})");
  EXPECT_EQ(e.code, ErrorCode::BadField);
  EXPECT_EQ(e.message, "field \"map\" is given twice in the request body");
  // Inside "seeker", named by its path; a key after a nested object is still checked against
  // its own object's keys, and the same key in two objects is no repeat.
  EXPECT_TRUE(
      names(room_error_of(R"({"map":"m","seeker":{"horizon":3,"horizon":4}})"), "seeker.horizon"));
  EXPECT_TRUE(names(room_error_of(R"({"seeker":{"horizon":3},"map":"m","seeker":{}})"), "seeker"));
  EXPECT_TRUE(parse_room_request(R"({"map":"m","seeker":{"horizon":3},"step_limit":5})").ok());
}

TEST(ProtocolStrictness, AHelloVersionThatIsMissingOrNotTheIntegerOneIsUnsupported) {
  for (const char* version : {"", R"("version":"1",)", R"("version":1.5,)", R"("version":1.0,)",
                              R"("version":-0,)", R"("version":2,)", R"("version":0,)",
                              R"("version":-1,)", R"("version":null,)", R"("version":[1],)"}) {
    const std::string text =
        std::string(R"({"type":"hello",)") + version + R"("role":"hider","room":"A"})";
    EXPECT_EQ(error_of(text).code, ErrorCode::UnsupportedVersion) << text;
  }
  // The version is read first: another protocol's hello, with fields this one does not know or
  // does not take, is told its version is not spoken here.
  EXPECT_EQ(error_of(R"({"type":"hello","version":2,"role":"king","features":[]})").code,
            ErrorCode::UnsupportedVersion);
  EXPECT_EQ(error_of(R"({"type":"hello","version":1,"role":"king","room":"A"})").code,
            ErrorCode::BadField);
  EXPECT_NE(error_of(R"({"type":"hello","version":"1","role":"hider","room":"A"})")
                .message.find("version 1"),
            std::string::npos);
}

TEST(ProtocolStrictness, AnInspectorTokenThatIsNotAStringIsUnauthorized) {
  for (const char* token : {"5", "null", "true", "[]", "{}"}) {
    const std::string inspector =
        std::string(R"({"type":"hello","version":1,"role":"inspector","room":"A","token":)") +
        token + "}";
    EXPECT_EQ(error_of(inspector).code, ErrorCode::Unauthorized) << inspector;
    // A hider or a spectator needs no token: the wrong kind of one is a bad field.
    for (const char* role : {"hider", "spectator"}) {
      const std::string other = std::string(R"({"type":"hello","version":1,"role":")") + role +
                                R"(","room":"A","token":)" + token + "}";
      EXPECT_EQ(error_of(other).code, ErrorCode::BadField) << other;
    }
  }
}

TEST(ProtocolStrictness, OnlyAWrongVersionAndAnUnauthorizedInspectorCloseTheConnection) {
  for (int i = 0; i <= static_cast<int>(ErrorCode::ServerBusy); ++i) {
    const auto c = static_cast<ErrorCode>(i);
    EXPECT_EQ(error_closes_connection(c),
              c == ErrorCode::UnsupportedVersion || c == ErrorCode::Unauthorized)
        << error_code_name(c);
  }
}

TEST(ProtocolStrictness, InvalidUtf8IsNotJson) {
  // Over the WebSocket Beast closes such a text frame (1007) before the parser sees it; the
  // parsers themselves, and so the REST body, refuse it as bad_json.
  EXPECT_EQ(
      error_of("{\"type\":\"hello\",\"version\":1,\"role\":\"hider\",\"room\":\"\xff\"}").code,
      ErrorCode::BadJson);
  EXPECT_EQ(room_error_of("{\"map\":\"\xc3\x28\"}").code, ErrorCode::BadJson);
}

TEST(ProtocolStrictness, AWelcomeWithoutAStrategyHasNoYourStrategyField) {
  WelcomeMessage w;
  w.role = Role::Hider;
  w.status = "waiting";
  EXPECT_FALSE(to_json(w).contains("your_strategy"));  // absent: not null, not ""
  w.your_strategy = "behind-desk";
  EXPECT_EQ(to_json(w).at("your_strategy"), "behind-desk");
}

TEST(Protocol, RoomRequestDefaultsAndChecks) {
  const auto r = parse_room_request(R"({"map":"crossroad"})");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().method, "cdp");
  EXPECT_EQ(r.value().hider, HiderKind::Person);
  EXPECT_EQ(r.value().step_limit, -1);  // the map's, which the server looks up
  EXPECT_EQ(r.value().period_ms(), 0);
  EXPECT_TRUE(r.value().show_map);
  EXPECT_FALSE(r.value().seed);
  const auto s = parse_room_request(
      R"({"map":"m","method":"random","hider":"simulated","strategy":"x","seed":18446744073709551615,"show_map":false})");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s.value().period_ms(), 200);
  EXPECT_EQ(*s.value().seed, 18446744073709551615ull);
  EXPECT_FALSE(s.value().show_map);
  EXPECT_FALSE(parse_room_request(R"({"map":"m","step_limit":100000})").ok());
  EXPECT_FALSE(parse_room_request(R"({"map":"m","colour":"red"})").ok());
}

// A room's "seeker" object is read by the settings' codec: the room names, their ranges, and the
// message naming the field inside "seeker".
TEST(Protocol, RoomSeekerSettingsApplyOverAConfigAndReadBack) {
  const auto r = parse_room_request(
      R"({"map":"m","seeker":{"horizon":3,"lambda_cdp":0.5,"lambda_task":2,"cdp_radius":7,)"
      R"("approach":2,"cone_penalty":9,"likelihood":"action","switching":0.1,)"
      R"("belief_floor":0.01,"lambda_watch":3,"intercept_belief":0.8}})");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const SeekerSettings& all = r.value().seeker;
  EXPECT_EQ(all.given.size(), 11u);
  SeekerConfig config;
  apply_seeker_settings(all, config);
  EXPECT_EQ(config.rhp.horizon, 3);
  EXPECT_EQ(config.rhp.cdp_radius, 7);
  EXPECT_EQ(config.rhp.approach_distance, 2);
  EXPECT_DOUBLE_EQ(config.rhp.lambda_task, 2.0);
  EXPECT_EQ(config.belief.likelihood, Likelihood::Action);
  EXPECT_DOUBLE_EQ(config.rhp.lambda_watch, 3.0);
  EXPECT_DOUBLE_EQ(config.rhp.intercept_belief, 0.8);
  EXPECT_EQ(seeker_settings_of(config), all);
  EXPECT_EQ(to_json(all).at("lambda_task"), json(2.0));
  // A setting not given keeps the config's.
  const auto some = parse_room_request(R"({"map":"m","seeker":{"likelihood":"state"}})");
  ASSERT_TRUE(some.ok());
  apply_seeker_settings(some.value().seeker, config);
  EXPECT_EQ(config.belief.likelihood, Likelihood::StateVisitation);
  EXPECT_EQ(config.rhp.horizon, 3);
  EXPECT_EQ(to_json(seeker_settings_of(SeekerConfig{})).size(), 11u);  // every setting, always
  const auto bad = parse_room_request(R"({"map":"m","seeker":{"horizon":13}})");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "field \"horizon\" must be an integer between 1 and 12, not 13");
  const auto unknown = parse_room_request(R"({"map":"m","seeker":{"approach_distance":2}})");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().message,
            "unknown field \"approach_distance\" in the seeker's settings");
}

TEST(Protocol, StateShowsTheSeekerOnlyWhenSet) {
  StateMessage m;
  m.hider = {{1, 2}, Heading::N};
  m.view = {{1, 2}, {0, 2}};
  json j = to_json(m);
  EXPECT_EQ(j.at("type"), "state");
  EXPECT_FALSE(j.contains("seeker"));
  EXPECT_EQ(j.at("view").size(), 2u);
  m.seeker = Pose{{0, 2}, Heading::S};
  j = to_json(m);
  EXPECT_EQ(j.at("seeker"), (json{{"row", 0}, {"col", 2}, {"heading", "S"}}));
}

TEST(Protocol, MapLayoutUsesTheFileSymbols) {
  const auto env = environment("small-dense-room");
  const json j = to_json(map_layout(env->world->map()));
  ASSERT_EQ(j.at("grid").size(), static_cast<std::size_t>(env->world->grid().rows()));
  EXPECT_EQ(j.at("grid").at(0), "################");
  EXPECT_EQ(j.at("grid").at(1).get<std::string>().substr(0, 7),
            "#.....B");  // spawn marks are floor
  EXPECT_EQ(j.at("legend").at("B"), "bookshelf");
  EXPECT_EQ(j.at("hiding_spots").size(), env->world->map().hiding_spots.size());
  EXPECT_EQ(j.at("field_of_view").at("angle"), 90.0);
}

TEST(Protocol, PlanJsonCarriesTheBoundedTree) {
  const auto env = environment("small-dense-room");
  RhpPlanner planner(*env->bank, *env->cdp);
  const Eigen::VectorXd belief =
      Eigen::VectorXd::Constant(env->bank->size(), 1.0 / env->bank->size());
  const Plan plan = planner.search_merged({{12, 12}, Heading::N}, {{9, 9}, Heading::S}, belief);
  const json j = to_json(plan_view(plan, *env->bank));
  EXPECT_EQ(j.at("tree").size(), plan.tree.size());
  EXPECT_LE(j.at("tree").size(), 21u);
  EXPECT_EQ(j.at("strategies").size(), static_cast<std::size_t>(env->bank->size()));
  EXPECT_EQ(j.at("strategy"), env->bank->strategy(plan.strategy).name());
  EXPECT_EQ(j.at("tree").at(0).at("hider").size(), static_cast<std::size_t>(env->bank->size()));
}

// ---- the server's messages read back: to_json -> parse_server_message gives the same fields ----

template <typename T>
T parse_as(const json& j) {
  const auto p = parse_server_message(j.dump());
  EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().message) << "\n" << j.dump();
  if (!p.ok()) return T{};
  EXPECT_TRUE(std::holds_alternative<T>(p.value())) << j.dump();
  return std::holds_alternative<T>(p.value()) ? std::get<T>(p.value()) : T{};
}

ProtocolError server_error_of(const json& j) {
  const auto p = parse_server_message(j.dump());
  EXPECT_FALSE(p.ok()) << j.dump();
  return p.ok() ? ProtocolError{ErrorCode::Internal, ""} : p.error();
}

TEST(ProtocolServerMessages, WelcomeRoundTripsForEachRole) {
  const auto env = environment("small-dense-room");
  WelcomeMessage w;
  w.role = Role::Inspector;
  w.room = "KQWZB";
  w.map = map_layout(env->world->map());
  w.show_map = true;
  w.hider_strategy = "behind-cabinet";
  w.method = "cdp";
  for (const auto& s : env->bank->strategies()) w.strategies.push_back(s.name());
  w.step_limit = 77;
  w.step_period_ms = 250;
  w.status = "paused";
  const auto r = parse_as<WelcomeMessage>(to_json(w));
  EXPECT_EQ(r.role, Role::Inspector);
  EXPECT_EQ(r.room, "KQWZB");
  EXPECT_EQ(r.map, w.map);
  EXPECT_TRUE(r.show_map);
  EXPECT_EQ(r.hider_strategy, w.hider_strategy);
  EXPECT_EQ(r.method, w.method);
  EXPECT_EQ(r.strategies, w.strategies);
  EXPECT_FALSE(r.your_strategy);
  EXPECT_FALSE(r.resume_token);
  EXPECT_EQ(r.step_limit, 77);
  EXPECT_EQ(r.step_period_ms, 250);
  EXPECT_EQ(r.status, "paused");

  WelcomeMessage h;
  h.role = Role::Hider;
  h.room = "ABCDE";
  h.map = map_layout(env->world->map(), false);
  h.show_map = false;
  h.your_strategy = "behind-desk";
  h.resume_token = "9b1c";
  h.status = "waiting";
  const auto rh = parse_as<WelcomeMessage>(to_json(h));
  EXPECT_EQ(rh.role, Role::Hider);
  EXPECT_EQ(rh.your_strategy, h.your_strategy);
  EXPECT_EQ(rh.resume_token, h.resume_token);
  EXPECT_FALSE(rh.show_map);
  EXPECT_TRUE(rh.strategies.empty());
}

TEST(ProtocolServerMessages, MapLayoutReadsBackTheMap) {
  const auto env = environment("small-dense-room");
  const Map& map = env->world->map();
  const auto l = parse_map_layout(to_json(map_layout(map)));
  ASSERT_TRUE(l.ok()) << l.error().message;
  EXPECT_EQ(l.value().name, map.name);
  EXPECT_EQ(l.value().rows, map.grid.rows());
  EXPECT_EQ(l.value().cols, map.grid.cols());
  EXPECT_DOUBLE_EQ(l.value().cell_size, map.cell_size_m);
  EXPECT_DOUBLE_EQ(l.value().field_of_view.angle_degrees, map.field_of_view.angle_degrees);
  EXPECT_DOUBLE_EQ(l.value().field_of_view.range_cells, map.field_of_view.range_cells);
  ASSERT_TRUE(l.value().has_layout());
  for (int r = 0; r < map.grid.rows(); ++r) {
    for (int c = 0; c < map.grid.cols(); ++c) {
      EXPECT_EQ(l.value().grid[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)],
                map_symbol(map, {r, c}));
    }
  }
  ASSERT_EQ(l.value().hiding_spots.size(), map.hiding_spots.size());
  for (std::size_t i = 0; i < map.hiding_spots.size(); ++i) {
    EXPECT_EQ(l.value().hiding_spots[i].name, map.hiding_spots[i].name);
    EXPECT_EQ(l.value().hiding_spots[i].cell, map.hiding_spots[i].cell);
  }
  EXPECT_EQ(l.value().objects.size(), map.grid.object_names().size());

  const auto size_only = parse_map_layout(to_json(map_layout(map, false)));
  ASSERT_TRUE(size_only.ok());
  EXPECT_FALSE(size_only.value().has_layout());

  json bad = to_json(map_layout(map));
  bad["grid"][3] = "#..";
  EXPECT_NE(parse_map_layout(bad).error().message.find("map.grid[3]"), std::string::npos);
  bad = to_json(map_layout(map));
  bad["grid"][2] = std::string(static_cast<std::size_t>(map.grid.cols()), '?');
  EXPECT_NE(parse_map_layout(bad).error().message.find("legend"), std::string::npos);
  bad = to_json(map_layout(map));
  bad["hiding_spots"][0]["cell"] = json::array({999, 1});
  EXPECT_NE(parse_map_layout(bad).error().message.find("map.hiding_spots[0].cell"),
            std::string::npos);
}

TEST(ProtocolServerMessages, StateRoundTripsWithAndWithoutTheSeeker) {
  StateMessage m;
  m.step = 12;
  m.step_limit = 100;
  m.hider = {{3, 4}, Heading::NE};
  m.view = {{3, 4}, {2, 5}, {1, 5}};
  m.status = "running";
  auto r = parse_as<StateMessage>(to_json(m));
  EXPECT_EQ(r.step, 12);
  EXPECT_EQ(r.hider, m.hider);
  EXPECT_EQ(r.view, m.view);
  EXPECT_FALSE(r.seeker);
  EXPECT_FALSE(r.blocked_in_view);
  m.seeker = Pose{{1, 5}, Heading::W};
  m.blocked_in_view = std::vector<std::pair<Cell, char>>{{{2, 6}, '#'}, {{1, 6}, 'B'}};
  m.status = "ended";
  r = parse_as<StateMessage>(to_json(m));
  EXPECT_EQ(r.seeker, m.seeker);
  EXPECT_EQ(r.blocked_in_view, m.blocked_in_view);
  EXPECT_EQ(r.status, "ended");
}

TEST(ProtocolServerMessages, InspectRoundTripsWithItsPlan) {
  const auto env = environment("small-dense-room");
  RhpPlanner planner(*env->bank, *env->cdp);
  const Eigen::VectorXd belief =
      Eigen::VectorXd::Constant(env->bank->size(), 1.0 / env->bank->size());
  const Plan plan = planner.search_merged({{12, 12}, Heading::N}, {{9, 9}, Heading::S}, belief);
  InspectMessage m;
  m.step = 5;
  m.step_limit = 100;
  m.hider = {{9, 9}, Heading::S};
  m.seeker = {{12, 12}, Heading::N};
  m.hider_sees_seeker = true;
  m.seeker_sees_hider = true;
  m.hider_action = Action::S;
  m.seeker_action = Action::N;
  m.hider_input = "S";
  for (int i = 0; i < env->bank->size(); ++i)
    m.belief.emplace_back(env->bank->strategy(i).name(), belief[i]);
  m.mode = "plan";
  m.planning_ms = 1.75;
  m.overrun = true;
  m.plan = plan_view(plan, *env->bank);
  m.status = "running";
  const auto r = parse_as<InspectMessage>(to_json(m));
  EXPECT_EQ(r.step, 5);
  EXPECT_EQ(r.hider, m.hider);
  EXPECT_EQ(r.seeker, m.seeker);
  EXPECT_TRUE(r.hider_sees_seeker);
  EXPECT_EQ(r.hider_action, Action::S);
  EXPECT_EQ(r.seeker_action, Action::N);
  EXPECT_EQ(r.hider_input, "S");
  EXPECT_EQ(r.belief, m.belief);
  EXPECT_EQ(r.mode, "plan");
  EXPECT_DOUBLE_EQ(r.planning_ms, 1.75);
  EXPECT_TRUE(r.overrun);
  EXPECT_EQ(r.plan, m.plan);

  ASSERT_TRUE(r.plan);
  const PlanView& p = *r.plan;
  EXPECT_EQ(p.action, plan.action);
  EXPECT_EQ(p.strategy, env->bank->strategy(plan.strategy).name());
  EXPECT_DOUBLE_EQ(p.cost, plan.cost);
  EXPECT_EQ(p.queue, plan.queue);
  EXPECT_EQ(p.expanded, plan.expanded);
  ASSERT_EQ(p.tree.size(), plan.tree.size());
  for (std::size_t i = 0; i < plan.tree.size(); ++i) {
    EXPECT_EQ(p.tree[i].parent, plan.tree[i].parent);
    EXPECT_EQ(p.tree[i].depth, plan.tree[i].depth);
    EXPECT_EQ(p.tree[i].action, plan.tree[i].action);
    EXPECT_EQ(p.tree[i].seeker, plan.tree[i].seeker);
    EXPECT_EQ(p.tree[i].hider, plan.tree[i].hider);
    EXPECT_EQ(p.tree[i].chosen, plan.tree[i].chosen);
    EXPECT_DOUBLE_EQ(p.tree[i].cost, plan.tree[i].cost);
    EXPECT_EQ(p.tree[i].parts.task, plan.tree[i].parts.task);
    EXPECT_EQ(p.tree[i].parts.caught, plan.tree[i].parts.caught);
    EXPECT_EQ(p.tree[i].parts.watch_steps, plan.tree[i].parts.watch_steps);
    EXPECT_EQ(p.tree[i].watched, plan.tree[i].watched);
    EXPECT_DOUBLE_EQ(p.tree[i].entropy_after, plan.tree[i].entropy_after);
  }
  ASSERT_EQ(p.strategies.size(), plan.strategies.size());
  for (std::size_t i = 0; i < plan.strategies.size(); ++i) {
    EXPECT_EQ(p.strategies[i].actions, plan.strategies[i].actions);
    EXPECT_DOUBLE_EQ(p.strategies[i].cost, plan.strategies[i].cost);
    EXPECT_EQ(p.strategies[i].parts.cdp_distance, plan.strategies[i].parts.cdp_distance);
  }
  ASSERT_EQ(p.critical_in_radius.size(), plan.critical_in_radius.size());
  for (std::size_t i = 0; i < plan.critical_in_radius.size(); ++i)
    EXPECT_EQ(p.critical_in_radius[i], env->world->cell_of(plan.critical_in_radius[i]));

  // A tree whose node names a later parent, or a missing hider pose, is refused by name.
  json bad = to_json(*m.plan);
  ASSERT_GE(bad["tree"].size(), 2u);
  bad["tree"][1]["parent"] = 5;
  EXPECT_NE(parse_plan(bad).error().message.find("plan.tree[1].parent"), std::string::npos);
  bad = to_json(*m.plan);
  bad["tree"][1]["hider"].erase(0);
  EXPECT_NE(parse_plan(bad).error().message.find("plan.tree[1].hider"), std::string::npos);
  json inspect = to_json(m);
  inspect["plan"]["tree"][0]["seeker"]["heading"] = "up";
  EXPECT_NE(server_error_of(inspect).message.find("plan.tree[0].seeker.heading"),
            std::string::npos);
}

// A small-dense-room plan with cdp-watch's parts set by hand on one strategy and one node: the
// cdp planner leaves them at their defaults, which would not show that they are carried.
struct WatchedPlan {
  std::shared_ptr<const Environment> env;
  Plan plan;
};

WatchedPlan watched_plan() {
  WatchedPlan w{environment("small-dense-room"), {}};
  RhpPlanner planner(*w.env->bank, *w.env->cdp);
  const Eigen::VectorXd belief =
      Eigen::VectorXd::Constant(w.env->bank->size(), 1.0 / w.env->bank->size());
  w.plan = planner.search_merged({{12, 12}, Heading::N}, {{9, 9}, Heading::S}, belief);
  CostParts& s = w.plan.strategies.at(0).parts;
  s.watch_steps = 2;
  s.entropy = 1386;
  s.intercept = true;
  PlanNode& n = w.plan.tree.at(1);
  n.parts.watch_steps = 3;
  n.parts.entropy = 2079;
  n.parts.intercept = true;
  n.watched = true;
  n.entropy_after = 0.6931;
  return w;
}

TEST(ProtocolServerMessages, PlanCarriesTheWatchParts) {
  const WatchedPlan w = watched_plan();
  const auto v = parse_plan(to_json(plan_view(w.plan, *w.env->bank)));
  ASSERT_TRUE(v.ok()) << v.error().message;
  const PlanView& p = v.value();
  EXPECT_EQ(p.strategies.at(0).parts.watch_steps, 2);
  EXPECT_EQ(p.strategies.at(0).parts.entropy, 1386);
  EXPECT_TRUE(p.strategies.at(0).parts.intercept);
  const PlanNodeView& n = p.tree.at(1);
  EXPECT_EQ(n.parts.watch_steps, 3);
  EXPECT_EQ(n.parts.entropy, 2079);
  EXPECT_TRUE(n.parts.intercept);
  EXPECT_TRUE(n.watched);
  EXPECT_DOUBLE_EQ(n.entropy_after, 0.6931);
  EXPECT_FALSE(p.tree.at(0).watched);
  EXPECT_EQ(p.tree.at(0).parts.watch_steps, 0);
}

TEST(ProtocolServerMessages, PlanWithoutTheWatchPartsReadsAsTheDefaults) {
  // As logged before the cdp-watch seeker: none of its fields.
  const WatchedPlan w = watched_plan();
  json j = to_json(plan_view(w.plan, *w.env->bank));
  auto strip_parts = [](json& parts) {
    for (const char* key : {"watch_steps", "entropy", "intercept"}) parts.erase(key);
  };
  for (json& s : j["strategies"]) strip_parts(s["parts"]);
  for (json& n : j["tree"]) {
    strip_parts(n["parts"]);
    n.erase("watched");
    n.erase("entropy_after");
  }
  const auto v = parse_plan(j);
  ASSERT_TRUE(v.ok()) << v.error().message;
  for (const PlanStrategyView& s : v.value().strategies) {
    EXPECT_EQ(s.parts.watch_steps, 0);
    EXPECT_EQ(s.parts.entropy, 0);
    EXPECT_FALSE(s.parts.intercept);
  }
  for (const PlanNodeView& n : v.value().tree) {
    EXPECT_EQ(n.parts.watch_steps, 0);
    EXPECT_EQ(n.parts.entropy, 0);
    EXPECT_FALSE(n.parts.intercept);
    EXPECT_FALSE(n.watched);
    EXPECT_EQ(n.entropy_after, 0);
  }
}

TEST(ProtocolServerMessages, WatchPartsOfTheWrongKindAreRefusedByName) {
  const WatchedPlan w = watched_plan();
  const json good = to_json(plan_view(w.plan, *w.env->bank));
  auto error_of = [&](const std::function<void(json&)>& spoil) {
    json bad = good;
    spoil(bad);
    const auto v = parse_plan(bad);
    EXPECT_FALSE(v.ok()) << bad.dump();
    return v.ok() ? std::string() : v.error().message;
  };
  EXPECT_EQ(error_of([](json& j) { j["strategies"][0]["parts"]["watch_steps"] = "2"; }),
            "field \"plan.strategies[0].parts.watch_steps\" must be an integer");
  EXPECT_EQ(error_of([](json& j) { j["tree"][1]["parts"]["entropy"] = 1.5; }),
            "field \"plan.tree[1].parts.entropy\" must be an integer");
  EXPECT_EQ(error_of([](json& j) { j["tree"][1]["parts"]["entropy"] = -1; }),
            "field \"plan.tree[1].parts.entropy\" must be between 0 and 2147483647, not -1");
  EXPECT_EQ(error_of([](json& j) { j["tree"][1]["parts"]["intercept"] = 1; }),
            "field \"plan.tree[1].parts.intercept\" must be true or false");
  EXPECT_EQ(error_of([](json& j) { j["tree"][1]["watched"] = "yes"; }),
            "field \"plan.tree[1].watched\" must be true or false");
  EXPECT_EQ(error_of([](json& j) { j["tree"][1]["entropy_after"] = nullptr; }),
            "field \"plan.tree[1].entropy_after\" must be a number");
}

TEST(ProtocolServerMessages, CdpMapEndErrorPongRoundTrip) {
  const auto env = environment("small-dense-room");
  const auto m = parse_as<CdpMapMessage>(cdp_map_message(*env->cdp, *env->world, 8));
  EXPECT_EQ(m.theta, env->cdp->theta());
  EXPECT_EQ(m.radius, 8);
  ASSERT_EQ(m.divergence.size(), static_cast<std::size_t>(env->cdp->node_count()));
  std::size_t critical = 0;
  for (int n = 0; n < env->cdp->node_count(); ++n) {
    EXPECT_EQ(m.divergence[static_cast<std::size_t>(n)].first, env->world->cell_of(n));
    EXPECT_EQ(m.divergence[static_cast<std::size_t>(n)].second, env->cdp->divergence(n));
    critical += env->cdp->critical(n) ? 1 : 0;
  }
  EXPECT_EQ(m.critical.size(), critical);

  const auto e = parse_as<EndMessage>(end_message("caught", 37));
  EXPECT_EQ(e.outcome, "caught");
  EXPECT_EQ(e.step, 37);
  const auto err = parse_as<ErrorNotice>(error_message(ErrorCode::OutOfTurn, "wrong step"));
  EXPECT_EQ(err.error.code, ErrorCode::OutOfTurn);
  EXPECT_EQ(err.error.message, "wrong step");
  EXPECT_TRUE(parse_server_message(pong_message().dump()).ok());
  EXPECT_TRUE(std::holds_alternative<Pong>(parse_server_message(pong_message().dump()).value()));
  for (int i = 0; i <= static_cast<int>(ErrorCode::ServerBusy); ++i)
    EXPECT_EQ(parse_error_code(error_code_name(static_cast<ErrorCode>(i))),
              static_cast<ErrorCode>(i));
}

TEST(Protocol, ClientMessagesRoundTrip) {
  Hello h;
  h.role = Role::Inspector;
  h.room = "KQWZB";
  h.token = "secret";
  const auto ph = parse_client_message(to_json(h).dump());
  ASSERT_TRUE(ph.ok());
  EXPECT_EQ(std::get<Hello>(ph.value()).role, Role::Inspector);
  EXPECT_EQ(std::get<Hello>(ph.value()).room, "KQWZB");
  EXPECT_EQ(std::get<Hello>(ph.value()).token, "secret");
  EXPECT_FALSE(std::get<Hello>(ph.value()).resume);
  const auto pa =
      parse_client_message(to_json(ActionInput{7, Action::SW, 53210.5, 53702.25}).dump());
  ASSERT_TRUE(pa.ok());
  EXPECT_EQ(std::get<ActionInput>(pa.value()).step, 7);
  EXPECT_EQ(std::get<ActionInput>(pa.value()).action, Action::SW);
  EXPECT_EQ(std::get<ActionInput>(pa.value()).shown_ms, 53210.5);
  EXPECT_EQ(std::get<ActionInput>(pa.value()).pressed_ms, 53702.25);
  // The client's timings are optional, and a number of milliseconds of a page's clock.
  EXPECT_FALSE(std::get<ActionInput>(
                   parse_client_message(R"({"type":"action","step":1,"action":"N"})").value())
                   .shown_ms);
  for (const char* bad : {R"({"type":"action","step":1,"action":"N","shown_ms":-1})",
                          R"({"type":"action","step":1,"action":"N","pressed_ms":"soon"})",
                          R"({"type":"action","step":1,"action":"N","pressed_ms":1e13})"}) {
    const auto p = parse_client_message(bad);
    ASSERT_FALSE(p.ok()) << bad;
    EXPECT_EQ(p.error().code, ErrorCode::BadField) << bad;
  }
  for (auto c : {ControlCommand::Pause, ControlCommand::Resume, ControlCommand::Step}) {
    const auto pc = parse_client_message(to_json(Control{c}).dump());
    ASSERT_TRUE(pc.ok());
    EXPECT_EQ(std::get<Control>(pc.value()).command, c);
  }
  EXPECT_TRUE(std::holds_alternative<Ping>(parse_client_message(ping_message().dump()).value()));
}

TEST(ProtocolServerMessages, BadServerMessagesNameWhatIsWrong) {
  EXPECT_EQ(parse_server_message("{").error().code, ErrorCode::BadJson);
  EXPECT_EQ(parse_server_message("[]").error().code, ErrorCode::BadJson);
  EXPECT_EQ(parse_server_message(R"({"type":"welcomed"})").error().code, ErrorCode::UnknownType);
  EXPECT_EQ(parse_server_message(R"({"step":1})").error().code, ErrorCode::BadField);
  EXPECT_NE(server_error_of(end_message("won", 3)).message.find("outcome"), std::string::npos);
  EXPECT_NE(server_error_of(json{{"type", "error"}, {"code", "oops"}, {"message", ""}})
                .message.find("code"),
            std::string::npos);
  StateMessage s;
  s.status = "running";
  json j = to_json(s);
  j["hider"]["heading"] = "NNE";
  EXPECT_NE(server_error_of(j).message.find("hider.heading"), std::string::npos);
  j = to_json(s);
  j["view"] = json::array({json::array({1})});
  EXPECT_NE(server_error_of(j).message.find("view[0]"), std::string::npos);
  j = to_json(s);
  j["status"] = "sleeping";
  EXPECT_NE(server_error_of(j).message.find("status"), std::string::npos);
  WelcomeMessage w;
  w.status = "waiting";
  j = to_json(w);
  j["map"] = json{{"name", "m"}};
  EXPECT_NE(server_error_of(j).message.find("map.rows"), std::string::npos);
  j = to_json(w);
  j["version"] = 2;
  EXPECT_NE(server_error_of(j).message.find("version"), std::string::npos);
  InspectMessage in;
  in.status = "running";
  in.mode = "start";
  j = to_json(in);
  j["belief"] = json::array({{{"strategy", "a"}, {"p", 1.5}}});
  EXPECT_NE(server_error_of(j).message.find("belief[0].p"), std::string::npos);
}

}  // namespace
}  // namespace cdp::session
