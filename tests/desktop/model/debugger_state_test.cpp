// The planner debugger's state on the client: answers merged into one explored tree per
// decision (another decision starts again), the chosen branch followed, paths typed in the search
// box read or refused by name, and the what-if's sentence naming where the costs part.

#include "model/debugger_state.hpp"

#include <gtest/gtest.h>

namespace cdp::client::test {
namespace {

SubtreeNode node(std::vector<Action> path, int children, bool chosen) {
  SubtreeNode n;
  n.path = std::move(path);
  n.depth = static_cast<int>(n.path.size());
  n.action = n.path.empty() ? Action::Stay : n.path.back();
  n.children = children;
  n.chosen = chosen;
  n.strategies.resize(2);
  return n;
}

SubtreeReply subtree(int step, std::vector<SubtreeNode> nodes) {
  SubtreeReply r;
  r.id = 1;
  r.step = step;
  r.path = nodes.front().path;
  r.tree.horizon = 3;
  r.tree.nodes = std::move(nodes);
  r.tree.expanded = 40;
  r.ms = 0.5;
  return r;
}

TEST(DebuggerState, MergesTheOpenedNodesOfOneDecision) {
  DebuggerState s;
  apply_reply(
      s, subtree(7, {node({}, 2, true), node({Action::E}, 3, false), node({Action::N}, 2, true)}));
  EXPECT_EQ(s.tree.step, 7);
  EXPECT_TRUE(s.tree.opened({}));
  EXPECT_FALSE(s.tree.opened({Action::N}));
  EXPECT_EQ(s.tree.chosen_path(), (std::vector<Action>{Action::N}));
  apply_reply(s, subtree(7, {node({Action::N}, 2, true), node({Action::N, Action::W}, 0, true),
                             node({Action::N, Action::E}, 0, false)}));
  EXPECT_EQ(s.tree.nodes.size(), 5u);
  EXPECT_TRUE(s.tree.opened({Action::N}));
  EXPECT_TRUE(s.tree.opened({Action::N, Action::W}));  // a leaf: nothing to open
  // Children come in action order (stay, E, NE, N, NW, W, ...), whatever the answers' order.
  const auto children = s.tree.children({Action::N});
  ASSERT_EQ(children.size(), 2u);
  EXPECT_EQ(children[0]->action, Action::E);
  EXPECT_EQ(children[1]->action, Action::W);
  EXPECT_EQ(s.tree.chosen_path(), (std::vector<Action>{Action::N, Action::W}));
  EXPECT_EQ(s.tree.sent, 3u);
}

TEST(DebuggerState, AnotherDecisionStartsANewTree) {
  DebuggerState s;
  apply_reply(s, subtree(7, {node({}, 2, true), node({Action::E}, 3, true)}));
  DecisionReply d;
  d.step = 7;
  apply_reply(s, d);
  EXPECT_EQ(s.tree.nodes.size(), 2u);  // the same decision: the tree stays
  ASSERT_TRUE(s.decision);
  apply_reply(s, subtree(9, {node({}, 1, true)}));
  EXPECT_EQ(s.tree.step, 9);
  EXPECT_EQ(s.tree.nodes.size(), 1u);
  EXPECT_FALSE(s.decision);  // step 7's
}

TEST(DebuggerState, KeepsTheLatestBreaksAndSaysWhichQuestionWasRefused) {
  DebuggerState s;
  for (int i = 0; i < 12; ++i) apply_reply(s, BreakNotice{i, session::BreakWhen::OverBudget, "x"});
  ASSERT_EQ(s.breaks.size(), kMaxBreaksKept);
  EXPECT_EQ(s.breaks.back().step, 11);
  session::ErrorNotice e{{session::ErrorCode::NoDecision, "step 3 has not been played"}, 12};
  apply_question_error(s, e);
  ASSERT_TRUE(s.error);
  EXPECT_EQ(*s.error, "question 12: no_decision: step 3 has not been played");
  apply_reply(s, subtree(3, {node({}, 0, true)}));
  EXPECT_FALSE(s.error);  // answered since
}

TEST(DebuggerState, ReadsAPathOrNamesTheWordThatIsNoAction) {
  using P = std::vector<Action>;
  EXPECT_EQ(std::get<P>(parse_action_path("N, NW W")), (P{Action::N, Action::NW, Action::W}));
  EXPECT_EQ(std::get<P>(parse_action_path("root")), P{});
  EXPECT_EQ(std::get<P>(parse_action_path("  ")), P{});
  EXPECT_EQ(std::get<P>(parse_action_path("stay,E")), (P{Action::Stay, Action::E}));
  const auto bad = parse_action_path("N, up");
  ASSERT_TRUE(std::holds_alternative<std::string>(bad));
  EXPECT_NE(std::get<std::string>(bad).find("\"up\" is not an action"), std::string::npos);
  EXPECT_EQ(path_text({}), "root");
  EXPECT_EQ(path_text({Action::N, Action::NW}), "N,NW");
}

session::WhatIfSide side(std::string strategy, double cost, int task, int cdp) {
  CostParts p;
  p.task = task;
  p.cdp_distance = cdp;
  p.value = task + cdp;
  p.end_depth = 5;
  return {std::move(strategy), cost, p};
}

TEST(DebuggerState, SaysWhereTheTwoSeekersCostsPart) {
  WhatIfReply w;
  w.method = "distance";
  w.plan.action = Action::NW;
  w.plan.strategy = "s2";
  w.plan.cost = 3.2;
  w.compare = {{Action::N, side("s1", 5, 4, 1), side("s2", 4.1, 4, 0)},
               {Action::NW, side("s1", 6, 3, 3), side("s2", 3.2, 3, 0)}};
  EXPECT_EQ(what_if_sentence(w, method_label(w.method)),
            "Baseline 2 would have gone NW: its best branch under N costs 4.1 (task 4), under NW "
            "3.2 (task 3)");
  EXPECT_EQ(parts_that_differ(w.compare[0].room.parts, w.compare[0].what_if.parts),
            (std::vector<std::string>{"cdp_distance", "value"}));
  // One row: both seekers chose the same first action.
  w.plan.action = Action::N;
  w.compare.pop_back();
  EXPECT_EQ(what_if_sentence(w, "cdp with horizon 8"),
            "cdp with horizon 8 would also have gone N: its best branch under N costs 4.1 "
            "(cdp_distance 0), the room's 5 (cdp_distance 1)");
  CostParts watch;
  watch.entropy = 410;
  watch.caught = true;
  EXPECT_EQ(part_text("entropy", watch), "entropy 0.41 nats");
  EXPECT_EQ(part_text("caught", watch), "caught");
}

}  // namespace
}  // namespace cdp::client::test
