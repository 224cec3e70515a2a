// The protocol's parsers: every client message, every way it can be wrong, and never a throw;
// the room request's fields; and the shapes of the server's messages.

#include "cdp/server/protocol.hpp"

#include <gtest/gtest.h>

#include "cdp/planning/rhp_planner.hpp"
#include "test_server.hpp"

namespace cdp::server {
namespace {

using nlohmann::json;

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
            ErrorCode::BadField);
  EXPECT_EQ(code_of(R"({"type":"hello","version":99999999999999999999,"role":"hider","room":"A"})"),
            ErrorCode::BadField);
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

TEST(Protocol, RoomRequestDefaultsAndChecks) {
  const auto r = parse_room_request(R"({"map":"crossroad"})");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().method, "cdp");
  EXPECT_EQ(r.value().hider, HiderKind::Person);
  EXPECT_EQ(r.value().step_limit, 100);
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
  const auto env = test::environment("small-dense-room");
  const json j = map_layout_json(env->world->map());
  ASSERT_EQ(j.at("grid").size(), static_cast<std::size_t>(env->world->grid().rows()));
  EXPECT_EQ(j.at("grid").at(0), "################");
  EXPECT_EQ(j.at("grid").at(1).get<std::string>().substr(0, 7),
            "#.....B");  // spawn marks are floor
  EXPECT_EQ(j.at("legend").at("B"), "bookshelf");
  EXPECT_EQ(j.at("hiding_spots").size(), env->world->map().hiding_spots.size());
  EXPECT_EQ(j.at("field_of_view").at("angle"), 90.0);
}

TEST(Protocol, PlanJsonCarriesTheBoundedTree) {
  const auto env = test::environment("small-dense-room");
  RhpPlanner planner(*env->bank, *env->cdp);
  const Eigen::VectorXd belief =
      Eigen::VectorXd::Constant(env->bank->size(), 1.0 / env->bank->size());
  const Plan plan = planner.search_merged({{12, 12}, Heading::N}, {{9, 9}, Heading::S}, belief);
  const json j = plan_json(plan, *env->bank);
  EXPECT_EQ(j.at("tree").size(), plan.tree.size());
  EXPECT_LE(j.at("tree").size(), 21u);
  EXPECT_EQ(j.at("strategies").size(), static_cast<std::size_t>(env->bank->size()));
  EXPECT_EQ(j.at("strategy"), env->bank->strategy(plan.strategy).name());
  EXPECT_EQ(j.at("tree").at(0).at("hider").size(), static_cast<std::size_t>(env->bank->size()));
}

}  // namespace
}  // namespace cdp::server
