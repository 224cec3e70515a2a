// The planner debugger's answers from a decision's inputs, as the rooms and the replay give them:
// the decision planned again is the one the seeker made, a what-if with the maker's own settings
// chooses the maker's action, a question the planner refuses is bad_field with its id, and a
// step with no decision is no_decision saying why.

#include "cdp/session/decision_questions.hpp"

#include <gtest/gtest.h>

#include "cdp/play/match_runner.hpp"
#include "cdp/session/session_log.hpp"
#include "test_environment.hpp"

namespace cdp::session::test {
namespace {

// The first few decisions of a seeded game on small-dense-room, recorded as a room records them.
struct Played {
  DecisionMaker maker;
  DecisionTimeline timeline;
  std::vector<Plan> plans;  // by step, for the steps that planned (else an empty plan)
};

Played play(const std::string& method, int steps) {
  Played p;
  p.maker.env = environment("small-dense-room");
  p.maker.method = method;
  apply_method(method, p.maker.config);
  p.maker.room = "TEST1";
  MatchRunner runner(*p.maker.env, method, p.maker.config, 5, 100);
  for (int i = 1; i <= steps && !runner.match().over(); ++i) {
    const SeekerObservation seen = runner.match().seeker_observation();
    const SeekerDecision d = runner.decide(seen);
    p.timeline.record({i,
                       std::string(d.mode),
                       seen.self,
                       seen.hider,
                       belief_values(runner.seeker()),
                       d.planning_ms,
                       {}});
    p.plans.push_back(d.plan ? *d.plan : Plan{});
    // The hider stays: a seeker that sees it plans every step.
    runner.step(Action::Stay, d.action);
  }
  return p;
}

Question ask(QuestionKind kind, int id, int step) {
  Question q;
  q.kind = kind;
  q.id = id;
  q.step = step;
  return q;
}

TEST(DecisionQuestions, ADecisionPlannedAgainIsTheOneMade) {
  const Played p = play("cdp", 30);
  int planned = 0;
  for (const DecisionInputs& d : p.timeline.decisions()) {
    const auto found = p.timeline.find(ask(QuestionKind::Decision, 1, d.step));
    if (d.mode != "plan") {
      const auto& e = std::get<nlohmann::json>(found);
      EXPECT_EQ(e.at("code"), "no_decision");
      EXPECT_NE(e.at("message").get<std::string>().find("did not plan"), std::string::npos);
      continue;
    }
    ++planned;
    const auto& inputs = std::get<DecisionInputs>(found);
    const auto answer = answer_question(p.maker, ask(QuestionKind::Decision, 2, d.step), inputs);
    const Plan& made = p.plans[static_cast<std::size_t>(d.step - 1)];
    EXPECT_EQ(answer.at("plan").at("action"), std::string(action_name(made.action))) << d.step;
    EXPECT_EQ(answer.at("plan").at("cost").get<double>(), made.cost) << d.step;
    const auto what_if = answer_question(p.maker, ask(QuestionKind::WhatIf, 3, d.step), inputs);
    EXPECT_EQ(what_if.at("plan").at("action"), answer.at("plan").at("action"));
    EXPECT_EQ(what_if.at("compare").size(), 1u);
  }
  EXPECT_GT(planned, 0) << "pick a seed where the seeker sees the hider";
}

TEST(DecisionQuestions, RecordsTheHiderAsTheStepBeforeSawIt) {
  const Played p = play("cdp", 6);
  const auto& d = p.timeline.decisions();
  ASSERT_GE(d.size(), 2u);
  EXPECT_FALSE(d[0].previous_hider);
  EXPECT_EQ(d[1].previous_hider, d[0].hider);
}

TEST(DecisionQuestions, ARefusedQuestionIsBadFieldWithItsId) {
  const Played p = play("cdp", 30);
  const auto& decisions = p.timeline.decisions();
  const auto it = std::find_if(decisions.begin(), decisions.end(),
                               [](const DecisionInputs& d) { return d.mode == "plan"; });
  ASSERT_NE(it, decisions.end());
  Question deep = ask(QuestionKind::Open, 41, it->step);
  deep.open.depth = 9;  // past the horizon
  auto e = answer_question(p.maker, deep, *it);
  EXPECT_EQ(e.at("code"), "bad_field");
  EXPECT_EQ(e.at("id"), 41);
  Question wall = ask(QuestionKind::Open, 42, it->step);
  wall.open.path.assign(12, Action::N);  // longer than the horizon
  e = answer_question(p.maker, wall, *it);
  EXPECT_EQ(e.at("code"), "bad_field") << e.dump();
  EXPECT_EQ(e.at("id"), 42);
  // A setting out of its range never gets here: the question is read as a room request's
  // settings are (parse_client_message), and refused naming it.
  Question heavy = ask(QuestionKind::WhatIf, 45, it->step);
  heavy.seeker["intercept_belief"] = 1.5;
  const auto read = parse_client_message(to_json(heavy).dump());
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.error().message.find("intercept_belief"), std::string::npos)
      << read.error().message;
  // cdp-watch's weights can be asked for now.
  Question watch = ask(QuestionKind::WhatIf, 43, it->step);
  watch.method = "cdp-watch";
  watch.seeker["lambda_watch"] = 4.0;
  const auto ok = answer_question(p.maker, watch, *it);
  EXPECT_EQ(ok.at("type"), "what_if") << ok.dump();
  EXPECT_EQ(ok.at("config").at("rhp").at("lambda_watch"), 4.0);
  EXPECT_EQ(
      std::get<nlohmann::json>(p.timeline.find(ask(QuestionKind::Case, 44, 999))).at("message"),
      "step 999 has not been played");
}

}  // namespace
}  // namespace cdp::session::test
