// The messages on the wire, held to files: a change to the protocol's structs or their JSON that
// changes a byte of what a client receives fails here, and must then be versioned
// (kProtocolVersion) and written in docs/protocol.md. After a deliberate change, run the test
// with CDP_UPDATE_GOLDEN=1 to rewrite the files, and read their diff. The web client's mirror of
// the messages (client/web/src/protocol.ts) is held to the same files by its protocol.test.ts.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "cdp/io/decision_case.hpp"
#include "cdp/planning/rhp_planner.hpp"
#include "cdp/planning/seekers.hpp"
#include "cdp/session/protocol.hpp"
#include "test_environment.hpp"

namespace cdp::session {
namespace {

using nlohmann::json;

using test::environment;

// Compares `message` with the file tests/session/golden/NAME.json, one JSON document pretty
// printed; rewrites the file instead when CDP_UPDATE_GOLDEN is set.
void expect_golden(const std::string& name, const json& message) {
  const std::string file = std::string(CDP_GOLDEN_DIR) + "/" + name + ".json";
  const std::string text = message.dump(1) + "\n";
  if (std::getenv("CDP_UPDATE_GOLDEN")) {
    std::ofstream(file) << text;
    return;
  }
  std::ifstream in(file);
  ASSERT_TRUE(in) << file << " is missing; run with CDP_UPDATE_GOLDEN=1 to write it";
  std::stringstream want;
  want << in.rdbuf();
  EXPECT_EQ(text, want.str()) << "the wire form of " << name << " changed";
}

WelcomeMessage welcome_on(const std::string& map, Role role, bool layout) {
  const auto env = environment(map);
  WelcomeMessage w;
  w.role = role;
  w.room = "KQWZ";
  w.map = map_layout(env->world->map(), layout);
  w.show_map = layout;
  w.step_limit = 100;
  w.status = "waiting";
  if (role == Role::Inspector) {
    w.method = "cdp";
    w.hider_strategy = env->bank->strategy(1).name();
    for (const auto& s : env->bank->strategies()) w.strategies.push_back(s.name());
  } else {
    w.your_strategy = env->bank->strategy(1).name();
    w.resume_token = "0123456789abcdef";
  }
  return w;
}

TEST(WireGolden, WelcomeWithTheLayout) {
  expect_golden("welcome-inspector-crossroad",
                to_json(welcome_on("crossroad", Role::Inspector, true)));
}

TEST(WireGolden, WelcomeWithTheSizeOnly) {
  expect_golden("welcome-hider-crossroad-no-layout",
                to_json(welcome_on("crossroad", Role::Hider, false)));
}

InspectMessage planned_inspect(const std::string& map, bool watch) {
  const auto env = environment(map);
  RhpConfig config;
  config.watch = watch;
  RhpPlanner planner(*env->bank, *env->cdp, config);
  Eigen::VectorXd belief = Eigen::VectorXd::Constant(env->bank->size(), 1.0 / env->bank->size());
  belief(0) *= 3;
  belief /= belief.sum();
  const Pose seeker{{12, 12}, Heading::N};
  const Pose hider{{9, 9}, Heading::S};
  const Plan plan = planner.search_merged(seeker, hider, belief);
  InspectMessage m;
  m.step = 7;
  m.hider = hider;
  m.seeker = seeker;
  m.seeker_sees_hider = true;
  m.hider_action = Action::N;
  m.seeker_action = plan.action;
  m.hider_input = "N";
  for (int i = 0; i < env->bank->size(); ++i)
    m.belief.emplace_back(env->bank->strategy(i).name(), belief(i));
  m.mode = "plan";
  m.planning_ms = 0.25;
  m.plan = plan_view(plan, *env->bank);
  m.status = "running";
  return m;
}

TEST(WireGolden, InspectWithThePlan) {
  expect_golden("inspect-small-dense-room", to_json(planned_inspect("small-dense-room", false)));
}

TEST(WireGolden, InspectWithTheWatchPlan) {
  expect_golden("inspect-small-dense-room-watch",
                to_json(planned_inspect("small-dense-room", true)));
}

TEST(WireGolden, StateWithoutTheLayout) {
  StateMessage m;
  m.step = 3;
  m.hider = {{4, 5}, Heading::NE};
  m.view = {{4, 5}, {3, 6}};
  m.blocked_in_view = std::vector<std::pair<Cell, char>>{{{2, 7}, '#'}, {{3, 8}, 'B'}};
  m.seeker = Pose{{3, 6}, Heading::SW};
  m.status = "running";
  expect_golden("state-no-layout", to_json(m));
}

TEST(WireGolden, StateWithTheSeekerUnseen) {
  StateMessage m;
  m.hider = {{4, 5}, Heading::W};
  m.view = {{4, 5}, {4, 4}};
  m.status = "paused";
  expect_golden("state-seeker-unseen", to_json(m));
}

// The inspector's first inspect: no step played, so no actions and no plan (null on the wire).
TEST(WireGolden, InspectAtTheStart) {
  const auto env = environment("small-dense-room");
  InspectMessage m;
  m.hider = {{9, 9}, Heading::S};
  m.seeker = {{12, 12}, Heading::N};
  for (int i = 0; i < env->bank->size(); ++i)
    m.belief.emplace_back(env->bank->strategy(i).name(), 1.0 / env->bank->size());
  m.mode = "start";
  m.status = "waiting";
  expect_golden("inspect-start-small-dense-room", to_json(m));
}

TEST(WireGolden, CdpMap) {
  const auto env = environment("small-dense-room");
  expect_golden("cdp-map-small-dense-room", cdp_map_message(*env->cdp, *env->world, 8));
}

TEST(WireGolden, EndErrorAndPong) {
  expect_golden("end-caught", end_message("caught", 37));
  expect_golden(
      "error-out-of-turn",
      error_message(ErrorCode::OutOfTurn, "the action is for step 11 but the game is at step 12"));
  expect_golden("pong", pong_message());
}

// What a client sends, as the desktop client writes it; each file is also read back by the
// server's parser, so that a golden the server would refuse cannot stand.
void expect_client_golden(const std::string& name, const json& message) {
  expect_golden(name, message);
  const auto parsed = parse_client_message(message.dump());
  EXPECT_TRUE(parsed.ok()) << name << ": " << (parsed.ok() ? "" : parsed.error().message);
}

TEST(WireGolden, ClientMessages) {
  Hello inspector;
  inspector.role = Role::Inspector;
  inspector.room = "KQWZB";
  inspector.token = "3f9c2a";
  expect_client_golden("hello-inspector", to_json(inspector));
  Hello hider;
  hider.role = Role::Hider;
  hider.room = "KQWZB";
  hider.resume = "0123456789abcdef";
  expect_client_golden("hello-hider-resume", to_json(hider));
  expect_client_golden("action", to_json(ActionInput{12, Action::NE, {}, {}}));
  expect_client_golden("control-pause", to_json(Control{ControlCommand::Pause}));
  expect_client_golden("ping", ping_message());
}

// ---- the planner debugger ----

// The situation of planned_inspect, asked about and answered.
struct Asked {
  std::shared_ptr<const Environment> env;
  Pose seeker{{12, 12}, Heading::N};
  Pose hider{{9, 9}, Heading::S};
  Eigen::VectorXd belief;
  Asked() : env(environment("small-dense-room")) {
    belief = Eigen::VectorXd::Constant(env->bank->size(), 1.0 / env->bank->size());
    belief(0) *= 3;
    belief /= belief.sum();
  }
  std::vector<double> belief_values() const {
    return {belief.data(), belief.data() + belief.size()};
  }
};

TEST(WireGolden, DebuggerQuestions) {
  Question open;
  open.kind = QuestionKind::Open;
  open.id = 4;
  open.step = 7;
  open.open = {{Action::N, Action::NW}, 1, 50};
  expect_client_golden("ask-open", to_json(open));
  Question what_if;
  what_if.kind = QuestionKind::WhatIf;
  what_if.id = 5;
  what_if.step = 7;
  what_if.method = "distance";
  what_if.seeker["horizon"] = 8;
  expect_client_golden("ask-what-if", to_json(what_if));
  expect_client_golden("ask-breakpoints", to_json(Breakpoints{{{BreakWhen::EntropyBelow, 0.5},
                                                               {BreakWhen::CdpChangedAction, 0},
                                                               {BreakWhen::OverBudget, 20}}}));
}

TEST(WireGolden, DebuggerAnswers) {
  const Asked a;
  const RhpPlanner planner(*a.env->bank, *a.env->cdp, RhpConfig{});
  const Plan plan = planner.search_merged(a.seeker, a.hider, a.belief);
  Question q;
  q.id = 3;
  q.step = 7;
  expect_golden("answer-decision", decision_message(q, a.seeker, a.hider, a.belief_values(), 0.25,
                                                    plan_view(plan, *a.env->bank)));
  q.kind = QuestionKind::Open;
  q.open = {{plan.action}, 1, 4};
  expect_golden("answer-subtree",
                subtree_message(q, planner.subtree(a.seeker, a.hider, a.belief, q.open), 1.5));
  q.kind = QuestionKind::WhatIf;
  SeekerConfig b2;
  apply_method("distance", b2);
  const Plan other =
      RhpPlanner(*a.env->bank, *a.env->cdp, b2.rhp).search_merged(a.seeker, a.hider, a.belief);
  const WhatIfSide side{a.env->bank->strategy(plan.strategy).name(), plan.cost,
                        plan.strategies[static_cast<std::size_t>(plan.strategy)].parts};
  expect_golden("answer-what-if",
                what_if_message(q, "distance", seeker_config_json(b2),
                                plan_view(other, *a.env->bank), {{plan.action, side, side}}));
  q.kind = QuestionKind::Case;
  DecisionCase c;
  c.map = "small-dense-room";
  c.room = "KQWZB";
  c.step = 7;
  c.seeker = a.seeker;
  c.hider = a.hider;
  for (const auto& s : a.env->bank->strategies()) c.strategies.push_back(s.name());
  c.belief = a.belief_values();
  c.action = plan.action;
  c.strategy = a.env->bank->strategy(plan.strategy).name();
  c.cost = plan.cost;
  expect_golden("answer-case", case_message(q, decision_case_json(c)));
  expect_golden("answer-breakpoints", to_json(Breakpoints{{{BreakWhen::SeesHiderOnCdp, 0}}}));
  expect_golden("break-entropy",
                break_message(14, BreakWhen::EntropyBelow,
                              "the belief's entropy fell to 0.410 nats, below 0.5"));
}

// ---- the REST bodies ----

TEST(WireGolden, Maps) {
  json maps = json::array();
  for (const char* name : {"small-dense-room", "crossroad"})
    maps.push_back(map_summary_json(load_map_file(resolve_map(name, CDP_MAPS_DIR))));
  expect_golden("maps", maps);
}

TEST(WireGolden, RoomMade) {
  RoomInfo r;
  r.code = "KQWZB";
  r.request.map = "small-dense-room";
  r.request.method = "cdp-watch";
  r.request.participant = "P07";
  r.request.step_limit = 100;  // the answer's is the one the room plays: the map's when none asked
  r.strategy = "behind-cabinet";
  r.seed = 42;
  r.seeker = seeker_settings_of(SeekerConfig{});  // the paper's, every setting
  expect_golden("room-info", to_json(r));
}

TEST(WireGolden, Rooms) {
  // A room still waiting for its hider has no session yet; an ended one has its outcome.
  RoomListing waiting;
  waiting.code = "KQWZB";
  waiting.map = "small-dense-room";
  waiting.method = "cdp";
  waiting.hider = "person";
  waiting.status = "waiting";
  waiting.step_limit = 100;
  waiting.inspectors = 1;
  RoomListing ended;
  ended.code = "MNPRS";
  ended.map = "crossroad";
  ended.method = "distance";
  ended.hider = "simulated";
  ended.status = "ended";
  ended.step = 37;
  ended.step_limit = 100;
  ended.step_period_ms = 200;
  ended.hider_connected = true;
  ended.spectators = 2;
  ended.outcome = "caught";
  ended.session = 3;
  expect_golden("rooms", json::array({to_json(waiting), to_json(ended)}));
}

// A room request is only ever written by a client (the lobby, a script), so the library has no
// to_json for it, and its golden files are written by hand; CDP_UPDATE_GOLDEN leaves them alone.
// They are held to the server's parser instead: each file parses, and the fields it was read
// into, written back, give the file again (with the defaults of the fields it leaves out), so
// that no field of the file goes unread or is read as another value.
json request_json(const RoomRequest& r) {
  json j = {{"map", r.map},
            {"method", r.method},
            {"hider", std::string(hider_kind_name(r.hider))},
            {"strategy", r.strategy},
            {"participant", r.participant},
            {"step_period_ms", r.step_period_ms},
            {"step_limit", r.step_limit},
            {"show_map", r.show_map},
            {"seeker", to_json(r.seeker)}};
  if (r.seed) j["seed"] = *r.seed;
  return j;
}

TEST(WireGolden, RoomRequestsTheServerReads) {
  for (const std::string name : {"room-request", "room-request-minimal"}) {
    const std::string file = std::string(CDP_GOLDEN_DIR) + "/" + name + ".json";
    std::ifstream in(file);
    ASSERT_TRUE(in) << file << " is missing";
    std::stringstream text;
    text << in.rdbuf();
    const auto parsed = parse_room_request(text.str());
    ASSERT_TRUE(parsed.ok()) << name << ": " << parsed.error().message;
    json want = request_json(RoomRequest{});
    want.update(json::parse(text.str()));
    EXPECT_EQ(request_json(parsed.value()), want) << name;
  }
}

}  // namespace
}  // namespace cdp::session
