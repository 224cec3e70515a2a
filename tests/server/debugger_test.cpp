// The planner debugger through the server (docs/protocol.md, "The planner debugger"): every
// planned decision of a finished game answered again, a subtree equal to the one its case file
// gives, a what-if with the room's own settings giving the room's choice and Baseline 2's giving
// its own, the errors, and a breakpoint pausing on the step its condition first holds.

#include <cmath>

#include "cdp/io/decision_case.hpp"
#include "cdp/session/session_log.hpp"
#include "test_server.hpp"

namespace cdp::server::test {
namespace {

const std::string kMap = "large-sparse-room";

// A finished game with a simulated hider, played as fast as the seeker decides; its inspector
// (joined after the end) and the steps on which the seeker planned.
struct FinishedGame {
  std::string code;
  std::vector<int> planned;
};

FinishedGame finished_game(TestServer& server, const std::string& method) {
  const json room = create_room(server.port(), {{"map", kMap},
                                                {"method", method},
                                                {"hider", "simulated"},
                                                {"strategy", "1"},
                                                {"seed", 2},
                                                {"step_period_ms", 0}});
  FinishedGame g;
  g.code = room.at("code");
  WsClient spectator(server.port());
  spectator.hello("spectator", g.code);
  spectator.read_until("end");
  return g;
}

std::vector<int> planned_steps(const json& welcome) {
  std::vector<int> steps;
  for (const json& h : welcome.at("history")) {
    if (h.at("mode") == "plan") steps.push_back(h.at("step"));
  }
  return steps;
}

// A finished cdp game on a server of its own, with its inspector joined after the end (its
// welcome) and the steps on which the seeker planned.
struct InspectedGame {
  TestServer server;
  FinishedGame game = finished_game(server, "cdp");
  WsClient inspector{server.port()};
  json welcome = inspector.hello("inspector", game.code, std::string(kToken));
  std::vector<int> planned = planned_steps(welcome);
};

json ask(WsClient& c, const json& question) {
  c.send(question);
  for (;;) {
    json m = c.read(30s);
    if (m.at("type") == "error" || m.value("id", -1) == question.at("id")) return m;
  }
}

TEST(Debugger, EveryPlannedDecisionIsTheOneThatWasPlayed) {
  InspectedGame t;
  WsClient& inspector = t.inspector;
  const std::vector<int>& planned = t.planned;
  ASSERT_GE(planned.size(), 3u) << "the game planned too little to test";
  SessionLog log(t.server.db());
  const auto sessions = log.sessions();
  ASSERT_FALSE(sessions.empty());
  const auto steps = log.steps(sessions.back().id);
  int id = 0;
  for (int step : planned) {
    const json d = ask(inspector, {{"type", "decision"}, {"id", ++id}, {"step", step}});
    ASSERT_EQ(d.at("type"), "decision") << d.dump().substr(0, 300);
    // The step record of step s holds the action the decision that led to it played.
    EXPECT_EQ(d.at("plan").at("action"), steps[static_cast<std::size_t>(step - 1)].seeker_action)
        << "step " << step;
    EXPECT_EQ(d.at("step"), step);
  }
}

// The subtree the server sends equals the one the decision's case file gives (what cdp-sim plan
// --case prints), three levels down the chosen branch.
TEST(Debugger, ASubtreeIsTheOneItsCaseGives) {
  InspectedGame t;
  WsClient& inspector = t.inspector;
  const std::vector<int>& planned = t.planned;
  ASSERT_FALSE(planned.empty());
  const int step = planned.front();
  const json c = ask(inspector, {{"type", "case"}, {"id", 1}, {"step", step}});
  ASSERT_EQ(c.at("type"), "case") << c.dump().substr(0, 300);
  const DecisionCase dc = decision_case_from_json(c.at("case"));
  EXPECT_EQ(dc.map, kMap);
  EXPECT_EQ(dc.step, step);
  const auto env = environment(kMap);
  const Plan plan = replan(*env, dc);
  EXPECT_EQ(plan.action, dc.action) << "the case replays to its own plan";
  std::vector<Action> path{plan.action};
  path.insert(path.end(), plan.queue.begin(), plan.queue.end());
  path.resize(std::min<std::size_t>(path.size(), 2));
  json wire_path = json::array();
  for (Action a : path) wire_path.push_back(std::string(action_name(a)));
  const json sub = ask(inspector, {{"type", "open"},
                                   {"id", 2},
                                   {"step", step},
                                   {"path", wire_path},
                                   {"depth", 1},
                                   {"max_nodes", 100}});
  ASSERT_EQ(sub.at("type"), "subtree") << sub.dump().substr(0, 300);
  Eigen::VectorXd belief(static_cast<int>(dc.belief.size()));
  for (std::size_t i = 0; i < dc.belief.size(); ++i) belief(static_cast<int>(i)) = dc.belief[i];
  const Subtree local = RhpPlanner(*env->bank, *env->cdp, dc.config.rhp)
                            .subtree(dc.seeker, dc.hider, belief, {path, 1, 100});
  session::Question q;
  q.kind = session::QuestionKind::Open;
  q.id = 2;
  q.step = step;
  q.open = {path, 1, 100};
  json expected = session::subtree_message(q, local, 0);
  json got = sub;
  got.erase("ms");
  expected.erase("ms");
  EXPECT_EQ(got, expected);
  EXPECT_TRUE(sub.at("nodes").at(0).at("chosen"));
  EXPECT_EQ(sub.at("nodes").at(0).at("depth"), static_cast<int>(path.size()));
  EXPECT_GT(sub.at("nodes").size(), 1u);
}

TEST(Debugger, AWhatIfWithTheRoomsSettingsIsTheRoomsChoice) {
  InspectedGame t;
  WsClient& inspector = t.inspector;
  const std::vector<int>& planned = t.planned;
  ASSERT_FALSE(planned.empty());
  int id = 0;
  for (int step : planned) {
    const json room = ask(inspector, {{"type", "decision"}, {"id", ++id}, {"step", step}});
    const json same = ask(inspector, {{"type", "what_if"}, {"id", ++id}, {"step", step}});
    ASSERT_EQ(same.at("type"), "what_if") << same.dump().substr(0, 300);
    EXPECT_EQ(same.at("plan").at("action"), room.at("plan").at("action"));
    EXPECT_EQ(same.at("plan").at("cost"), room.at("plan").at("cost"));
    ASSERT_EQ(same.at("compare").size(), 1u);
    EXPECT_EQ(same.at("compare")[0].at("room"), same.at("compare")[0].at("what_if"));
    const json b2 =
        ask(inspector, {{"type", "what_if"}, {"id", ++id}, {"step", step}, {"method", "distance"}});
    ASSERT_EQ(b2.at("type"), "what_if");
    EXPECT_EQ(b2.at("method"), "distance");
    EXPECT_EQ(b2.at("config").at("rhp").at("influence"), false);
    const bool differs = b2.at("plan").at("action") != room.at("plan").at("action");
    EXPECT_EQ(b2.at("compare").size(), differs ? 2u : 1u);
    // Under Baseline 2's own settings its action is at least as good as the room's.
    if (differs) {
      EXPECT_LE(b2.at("compare")[1].at("what_if").at("cost").get<double>(),
                b2.at("compare")[0].at("what_if").at("cost").get<double>());
    }
  }
  // A setting too: the horizon, as a room request names it.
  const json d8 = ask(
      inspector,
      {{"type", "what_if"}, {"id", ++id}, {"step", planned.front()}, {"seeker", {{"horizon", 8}}}});
  EXPECT_EQ(d8.at("config").at("rhp").at("horizon"), 8);
  // The chosen branch runs to the new horizon, or to a catch before it.
  const json& plan8 = d8.at("plan");
  json chosen8;
  for (const json& sp : plan8.at("strategies")) {
    if (sp.at("strategy") == plan8.at("strategy")) chosen8 = sp;
  }
  const json& parts8 = chosen8.at("parts");
  EXPECT_EQ(plan8.at("queue").size() + 1, parts8.at("end_depth").get<std::size_t>());
  EXPECT_TRUE(parts8.at("caught") == true || parts8.at("end_depth") == 8) << parts8.dump();
}

// Questions sent at once are answered one at a time, in the order asked (the room keeps the
// planners' pool for the games), and each gets its answer.
TEST(Debugger, QuestionsAtOnceAreAnsweredInTheOrderAsked) {
  InspectedGame t;
  WsClient& inspector = t.inspector;
  const std::vector<int>& planned = t.planned;
  ASSERT_FALSE(planned.empty());
  const std::vector<std::string> kinds = {"open", "what_if", "decision", "case"};
  for (int id = 1; id <= 12; ++id) {
    json q = {{"type", kinds[static_cast<std::size_t>(id) % kinds.size()]},
              {"id", id},
              {"step", planned[static_cast<std::size_t>(id) % planned.size()]}};
    if (q["type"] == "open") q["depth"] = 2;
    inspector.send(q);
  }
  for (int id = 1; id <= 12; ++id) {
    json m = inspector.read(30s);
    while (!m.contains("id")) m = inspector.read(30s);
    EXPECT_EQ(m.at("id"), id) << m.dump().substr(0, 200);
  }
}

TEST(Debugger, QuestionsItCannotAnswerAreRefusedByName) {
  InspectedGame t;
  WsClient& inspector = t.inspector;
  const json& welcome = t.welcome;
  int not_planned = -1;
  for (const json& h : welcome.at("history")) {
    if (h.at("mode") != "plan") not_planned = h.at("step");
  }
  ASSERT_GE(not_planned, 0);
  json e = ask(inspector, {{"type", "decision"}, {"id", 1}, {"step", not_planned}});
  EXPECT_EQ(e.at("code"), "no_decision");
  EXPECT_EQ(e.at("id"), 1) << "an error names the question it answers";
  e = ask(inspector, {{"type", "open"}, {"id", 2}, {"step", 100000}});
  EXPECT_EQ(e.at("code"), "no_decision");
  EXPECT_NE(e.at("message").get<std::string>().find("has not been played"), std::string::npos);
  const int step = t.planned.front();
  e = ask(inspector, {{"type", "open"}, {"id", 3}, {"step", step}, {"depth", 9}});
  EXPECT_EQ(e.at("code"), "bad_field");
  EXPECT_EQ(e.at("id"), 3);
  e = ask(inspector, {{"type", "what_if"}, {"id", 4}, {"step", step}, {"method", "random"}});
  EXPECT_EQ(e.at("code"), "bad_field");
  WsClient spectator(t.server.port());
  spectator.hello("spectator", t.game.code);
  spectator.send({{"type", "decision"}, {"id", 5}, {"step", step}});
  EXPECT_EQ(spectator.read_until("error").at("code"), "forbidden");
}

// A person hider that stays where it is, in lock-step: the inspector breaks when the belief's
// entropy first falls below that of the uniform belief, and the room pauses on that step.
TEST(Debugger, ABreakpointPausesOnTheStepItsConditionFirstHolds) {
  TestServer server;
  const json room =
      create_room(server.port(), {{"map", "small-dense-room"}, {"hider", "person"}, {"seed", 5}});
  const std::string code = room.at("code");
  WsClient inspector(server.port());
  const json welcome = inspector.hello("inspector", code, std::string(kToken));
  const double uniform = std::log(static_cast<double>(welcome.at("strategies").size()));
  inspector.send(
      {{"type", "breakpoints"}, {"set", {{{"when", "entropy_below"}, {"nats", uniform - 1e-3}}}}});
  const json echoed = inspector.read_until("breakpoints");
  EXPECT_EQ(echoed.at("set")[0].at("when"), "entropy_below");
  WsClient hider(server.port());
  hider.hello("hider", code);
  for (int step = 0; step < 100; ++step) {
    const json state = hider.read_until("state");
    if (state.at("status") == "ended") break;
    hider.send({{"type", "action"}, {"step", step}, {"action", "stay"}});
    json m = inspector.read_until("inspect");
    if (m.at("step") != step + 1) m = inspector.read_until("inspect");
    double h = 0;
    for (const json& b : m.at("belief")) {
      const double p = b.at("p");
      if (p > 0) h -= p * std::log(p);
    }
    if (h < uniform - 1e-3) {
      // The break came just before this step's inspect, and the inspect says paused.
      bool broke = false;
      for (const json& r : inspector.received()) {
        if (r.at("type") == "break") {
          EXPECT_EQ(r.at("step"), step + 1);
          EXPECT_EQ(r.at("when"), "entropy_below");
          broke = true;
        }
      }
      EXPECT_TRUE(broke) << "no break at step " << step + 1;
      EXPECT_EQ(m.at("status"), "paused");
      return;
    }
    EXPECT_EQ(m.at("status"), "running") << "step " << step + 1;
  }
  FAIL() << "the belief never moved from uniform";
}

}  // namespace
}  // namespace cdp::server::test
