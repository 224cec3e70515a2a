// The snapshot the network thread builds from the server's messages: the inspector's history and
// latest plan, refusing what contradicts the map, the hider's memory of a hidden map, and the end
// and the errors kept.

#include "model/snapshot.hpp"

#include <gtest/gtest.h>

#include "cdp/planning/rhp_planner.hpp"
#include "test_environment.hpp"

namespace cdp::client::test {
namespace {

using nlohmann::json;
using session::ServerMessage;

ServerMessage parsed(const json& j) {
  auto p = session::parse_server_message(j.dump());
  if (!p) throw std::runtime_error(p.error().message);
  return p.value();
}

Snapshot inspector_snapshot(const Environment& env) {
  Snapshot s;
  session::WelcomeMessage w;
  w.role = Role::Inspector;
  w.room = "ROOM1";
  w.map = session::map_layout(env.world->map());
  w.status = "running";
  for (const auto& st : env.bank->strategies()) w.strategies.push_back(st.name());
  EXPECT_FALSE(apply_message(s, parsed(session::to_json(w))));
  return s;
}

session::InspectMessage inspect_at(const Environment& env, int step, double first_p) {
  session::InspectMessage m;
  m.step = step;
  m.hider = {env.world->cell_of(0), Heading::E};
  m.seeker = {env.world->cell_of(1), Heading::W};
  const int n = env.bank->size();
  for (int i = 0; i < n; ++i)
    m.belief.emplace_back(env.bank->strategy(i).name(), i == 0 ? first_p : (1 - first_p) / (n - 1));
  m.mode = "explore";
  m.status = "running";
  return m;
}

TEST(Snapshot, InspectorHistoryAndLatestPlan) {
  const auto env = environment("small-dense-room");
  Snapshot s = inspector_snapshot(*env);
  ASSERT_TRUE(s.map);
  EXPECT_EQ(s.map->rows, env->world->grid().rows());
  const auto v0 = s.version;
  EXPECT_FALSE(apply_message(s, parsed(session::to_json(inspect_at(*env, 0, 0.2)))));
  EXPECT_GT(s.version, v0);

  RhpPlanner planner(*env->bank, *env->cdp);
  const Eigen::VectorXd belief =
      Eigen::VectorXd::Constant(env->bank->size(), 1.0 / env->bank->size());
  const Plan plan = planner.search_merged({{12, 12}, Heading::N}, {{9, 9}, Heading::S}, belief);
  auto planned = inspect_at(*env, 1, 0.4);
  planned.mode = "plan";
  planned.plan = session::plan_view(plan, *env->bank);
  EXPECT_FALSE(apply_message(s, parsed(session::to_json(planned))));
  EXPECT_FALSE(apply_message(s, parsed(session::to_json(inspect_at(*env, 2, 0.6)))));
  ASSERT_EQ(s.history.size(), 3u);
  EXPECT_DOUBLE_EQ(s.history[2].belief[0], 0.6);
  // The latest plan stays shown, with the step it came from.
  ASSERT_TRUE(s.plan);
  EXPECT_EQ(s.plan_step, 1);
  EXPECT_EQ(s.plan->tree.size(), plan.tree.size());
  EXPECT_EQ(s.step(), 2);
  // A step seen again (a rejoin) replaces the history's tail instead of doubling it.
  EXPECT_FALSE(apply_message(s, parsed(session::to_json(inspect_at(*env, 2, 0.7)))));
  ASSERT_EQ(s.history.size(), 3u);
  EXPECT_DOUBLE_EQ(s.history[2].belief[0], 0.7);
}

TEST(Snapshot, RefusesWhatContradictsTheMap) {
  const auto env = environment("small-dense-room");
  Snapshot s = inspector_snapshot(*env);
  auto m = inspect_at(*env, 0, 0.5);
  m.seeker.cell = {400, 3};
  const auto before = s.inspect;
  const auto error = apply_message(s, parsed(session::to_json(m)));
  ASSERT_TRUE(error);
  EXPECT_NE(error->find("seeker"), std::string::npos) << *error;
  EXPECT_NE(error->find("[400,3]"), std::string::npos) << *error;
  EXPECT_FALSE(s.inspect);
  ASSERT_EQ(s.errors.size(), 1u);
  m = inspect_at(*env, 0, 0.5);
  m.belief.pop_back();
  EXPECT_TRUE(apply_message(s, parsed(session::to_json(m))));
  // A state before any welcome has no map to be drawn on.
  Snapshot fresh;
  session::StateMessage st;
  st.status = "running";
  EXPECT_TRUE(apply_message(fresh, parsed(session::to_json(st))));
}

TEST(Snapshot, HiderRemembersWhatItSawOfAHiddenMap) {
  const auto env = environment("small-dense-room");
  Snapshot s;
  session::WelcomeMessage w;
  w.role = Role::Hider;
  w.room = "R";
  w.map = session::map_layout(env->world->map(), false);
  w.show_map = false;
  w.status = "waiting";
  ASSERT_FALSE(apply_message(s, parsed(session::to_json(w))));
  EXPECT_FALSE(s.map->has_layout());
  EXPECT_EQ(s.symbol_at({3, 3}), ' ');
  session::StateMessage st;
  st.hider = {{3, 4}, Heading::N};
  st.view = {{3, 4}, {2, 4}};
  st.blocked_in_view = std::vector<std::pair<Cell, char>>{{{1, 4}, 'B'}, {{0, 4}, '#'}};
  st.status = "running";
  ASSERT_FALSE(apply_message(s, parsed(session::to_json(st))));
  EXPECT_EQ(s.symbol_at({1, 4}), 'B');
  EXPECT_EQ(s.symbol_at({0, 4}), '#');
  EXPECT_EQ(s.symbol_at({2, 4}), ' ');
  EXPECT_FALSE(s.state->seeker);  // nothing the server did not send
  EXPECT_EQ(s.symbol_at({-1, 0}), '#');
  session::StateMessage later = st;
  later.step = 1;
  later.blocked_in_view = std::vector<std::pair<Cell, char>>{};
  ASSERT_FALSE(apply_message(s, parsed(session::to_json(later))));
  EXPECT_EQ(s.symbol_at({1, 4}), 'B');  // remembered
}

TEST(Snapshot, EndAndErrorsAreKept) {
  Snapshot s;
  ASSERT_FALSE(apply_message(s, parsed(session::end_message("escaped", 100))));
  EXPECT_EQ(s.end->outcome, "escaped");
  EXPECT_EQ(s.status, "ended");
  for (int i = 0; i < 20; ++i)
    apply_message(s, parsed(session::error_message(session::ErrorCode::OutOfTurn,
                                                   "late " + std::to_string(i))));
  EXPECT_EQ(s.errors.size(), kMaxErrorsKept);
  EXPECT_NE(s.errors.back().find("late 19"), std::string::npos);
  EXPECT_NE(s.errors.back().find("out_of_turn"), std::string::npos);
}

// The debugger's answers go into a state of their own, shared by the frames' copies and replaced,
// never changed, by the next answer; one that contradicts the map is refused.
TEST(Snapshot, DebuggerAnswersAreSharedAndCheckedAgainstTheMap) {
  const auto env = environment("small-dense-room");
  Snapshot s = inspector_snapshot(*env);
  const Pose seeker{env->world->cell_of(1), Heading::W};
  const Pose hider{env->world->cell_of(0), Heading::E};
  const Eigen::VectorXd belief =
      Eigen::VectorXd::Constant(env->bank->size(), 1.0 / env->bank->size());
  const Subtree tree = RhpPlanner(*env->bank, *env->cdp).subtree(seeker, hider, belief, {});
  session::Question q;
  q.kind = session::QuestionKind::Open;
  q.id = 3;
  q.step = 4;
  ASSERT_FALSE(apply_message(s, parsed(session::subtree_message(q, tree, 1.0))));
  ASSERT_TRUE(s.debugger);
  const auto first = s.debugger;
  EXPECT_EQ(first->tree.step, 4);
  EXPECT_EQ(first->tree.nodes.size(), tree.nodes.size());
  const Snapshot copy = s;  // a frame's copy shares the state
  EXPECT_EQ(copy.debugger.get(), first.get());
  ASSERT_FALSE(apply_message(s, parsed(session::break_message(5, session::BreakWhen::OverBudget,
                                                              "the decision took 60 ms"))));
  EXPECT_NE(s.debugger.get(), first.get());
  EXPECT_TRUE(first->breaks.empty());  // the frame's copy is as it was
  EXPECT_EQ(s.debugger->breaks.size(), 1u);

  json off = session::subtree_message(q, tree, 1.0);
  off["nodes"][0]["seeker"]["row"] = 999;
  const auto error = apply_message(s, parsed(off));
  ASSERT_TRUE(error);
  EXPECT_NE(error->find("subtree: the seeker's cell"), std::string::npos) << *error;
}

}  // namespace
}  // namespace cdp::client::test
