// The planner debugger panel's logic: the timeline's decisions, the questions that show a node
// (only those not yet answered or asked), the what-if form read or refused by name, and the
// name a decision case is saved under.

#include "logic/debugger_logic.hpp"

#include <gtest/gtest.h>

namespace cdp::client::test {
namespace {

Snapshot with_history(const std::vector<std::string>& modes, int shown) {
  Snapshot s;
  for (std::size_t i = 0; i < modes.size(); ++i)
    s.history.push_back({static_cast<int>(i), {}, 0, modes[i], false});
  session::InspectMessage m;
  m.step = shown;
  s.inspect = m;
  return s;
}

TEST(DebuggerLogic, TheTimelineHoldsThePlannedSteps) {
  const Snapshot s = with_history({"start", "explore", "plan", "queue", "plan", "explore"}, 5);
  EXPECT_EQ(decision_steps(s), (std::vector<int>{2, 4}));
  EXPECT_EQ(latest_decision(s), 4);
  EXPECT_EQ(latest_decision(with_history({"start", "plan", "plan"}, 1)), 1);  // a replay at 1
  EXPECT_FALSE(latest_decision(with_history({"start", "explore"}, 1)));
}

TEST(DebuggerLogic, ShowingANodeAsksOnlyForWhatIsNotKnownOrAsked) {
  QuestionMaker questions;
  ExploredTree tree;
  std::set<std::vector<Action>> asked;
  const std::vector<Action> path{Action::N, Action::NW, Action::W};
  auto qs = reveal_path(questions, tree, 7, path, asked);
  ASSERT_EQ(qs.size(), 4u);  // the root and each node down to the one asked for
  EXPECT_EQ(qs[0].open.path, std::vector<Action>{});
  EXPECT_EQ(qs[3].open.path, path);
  EXPECT_EQ(qs[3].kind, session::QuestionKind::Open);
  EXPECT_EQ(qs[3].step, 7);
  EXPECT_NE(qs[0].id, qs[3].id);
  EXPECT_TRUE(reveal_path(questions, tree, 7, path, asked).empty());  // asked already

  // Known: the root's children received; a node at the horizon has none to ask for.
  std::set<std::vector<Action>> fresh;
  tree.step = 7;
  tree.horizon = 2;
  SubtreeNode root;
  root.children = 1;
  SubtreeNode n;
  n.path = {Action::N};
  n.depth = 1;
  n.action = Action::N;
  n.children = 3;
  tree.nodes[root.path] = root;
  tree.nodes[n.path] = n;
  qs = reveal_path(questions, tree, 7, {Action::N, Action::W}, fresh);
  ASSERT_EQ(qs.size(), 1u);
  EXPECT_EQ(qs[0].open.path, std::vector<Action>{Action::N});
}

TEST(DebuggerLogic, ReadsTheWhatIfFormOrNamesTheField) {
  WhatIfForm f;
  f.method = "distance";
  f.horizon = " 8 ";
  f.lambda_watch = "2.5";
  const auto ask = std::get<WhatIfAsk>(read_what_if(f));
  EXPECT_EQ(ask.method, "distance");
  EXPECT_EQ(ask.seeker.at("horizon"), SettingValue(8));
  EXPECT_EQ(ask.seeker.at("lambda_watch"), SettingValue(2.5));
  EXPECT_EQ(ask.seeker.size(), 2u);  // the empty fields keep the room's
  EXPECT_EQ(what_if_label(ask, "cdp"), "Baseline 2 with horizon 8, lambda_watch 2.5");
  EXPECT_EQ(what_if_label(WhatIfAsk{}, "cdp"), "cdp (the room's)");

  f.horizon = "8.5";
  EXPECT_EQ(std::get<std::string>(read_what_if(f)), "horizon must be a whole number, not \"8.5\"");
  f.horizon = "";
  f.intercept_belief = "most";
  EXPECT_EQ(std::get<std::string>(read_what_if(f)),
            "intercept_belief must be a number, not \"most\"");
}

TEST(DebuggerLogic, NamesACaseFileByItsRoomAndStep) {
  EXPECT_EQ(case_file_name("KQWZB", 12), "decision-KQWZB-step12.json");
  EXPECT_EQ(case_file_name("../x", 3), "decision----x-step3.json");
  EXPECT_EQ(case_file_name("", 3), "decision-replay-step3.json");
}

}  // namespace
}  // namespace cdp::client::test
