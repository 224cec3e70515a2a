// The tree explorer's outline of the planner's tree: the chosen path first and the rest by cost,
// expanding and collapsing, and the planner's own tree shown to full depth.

#include "logic/tree_layout.hpp"

#include <gtest/gtest.h>

#include <set>

#include "cdp/planning/rhp_planner.hpp"
#include "test_environment.hpp"

namespace cdp::client::test {
namespace {

session::PlanView small_tree() {
  // root -> a (chosen, cost 2) -> a1 (chosen) ; root -> b (cost 1) -> b1 ; root -> c (cost 3)
  session::PlanView p;
  auto node = [&](int parent, int depth, double cost, bool chosen) {
    session::PlanNodeView n;
    n.parent = parent;
    n.depth = depth;
    n.cost = cost;
    n.chosen = chosen;
    p.tree.push_back(n);
  };
  node(-1, 0, 2, true);  // 0
  node(0, 1, 3, false);  // 1 c
  node(0, 1, 2, true);   // 2 a
  node(0, 1, 1, false);  // 3 b
  node(2, 2, 2, true);   // 4 a1
  node(3, 2, 1, false);  // 5 b1
  return p;
}

std::vector<int> nodes_of(const std::vector<TreeRow>& rows) {
  std::vector<int> out;
  for (const auto& r : rows) out.push_back(r.node);
  return out;
}

TEST(TreeLayout, ChosenPathFirstThenByCost) {
  const TreeLayout t(small_tree());
  EXPECT_EQ(t.chosen_path(), (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(t.children(0), (std::vector<int>{2, 3, 1}));
  const auto rows = t.rows(t.default_expanded());
  EXPECT_EQ(nodes_of(rows), (std::vector<int>{0, 2, 4, 3, 1}));
  EXPECT_EQ(rows[2].depth, 2);
  EXPECT_TRUE(rows[1].chosen);
  EXPECT_FALSE(rows[3].chosen);
  EXPECT_TRUE(rows[3].has_children);
  EXPECT_FALSE(rows[3].expanded);
  EXPECT_FALSE(rows[4].has_children);
}

TEST(TreeLayout, ExpandAndCollapse) {
  const TreeLayout t(small_tree());
  EXPECT_EQ(nodes_of(t.rows({})), (std::vector<int>{0}));
  EXPECT_EQ(nodes_of(t.rows({0})), (std::vector<int>{0, 2, 3, 1}));
  EXPECT_EQ(nodes_of(t.rows({0, 3})), (std::vector<int>{0, 2, 3, 5, 1}));
  // A collapsed parent hides its expanded children.
  EXPECT_EQ(nodes_of(t.rows({2, 3})), (std::vector<int>{0}));
  EXPECT_EQ(t.rows({}).front().expanded, false);
  EXPECT_TRUE(TreeLayout(session::PlanView{}).rows({0}).empty());
}

TEST(TreeLayout, ThePlannersTreeHasItsChosenPathToFullDepth) {
  const auto env = environment("small-dense-room");
  RhpPlanner planner(*env->bank, *env->cdp);
  const Eigen::VectorXd belief =
      Eigen::VectorXd::Constant(env->bank->size(), 1.0 / env->bank->size());
  const Plan plan = planner.search_merged({{12, 12}, Heading::N}, {{9, 9}, Heading::S}, belief);
  const auto view = session::parse_plan(session::to_json(session::plan_view(plan, *env->bank)));
  ASSERT_TRUE(view.ok());
  const TreeLayout t(view.value());
  ASSERT_FALSE(t.chosen_path().empty());
  const auto& last = view.value().tree[static_cast<std::size_t>(t.chosen_path().back())];
  EXPECT_EQ(last.depth, static_cast<int>(t.chosen_path().size()) - 1);
  EXPECT_EQ(view.value().tree[static_cast<std::size_t>(t.chosen_path()[1])].action, plan.action);
  std::set<int> all;
  for (int i = 0; i < t.size(); ++i) all.insert(i);
  EXPECT_EQ(t.rows(all).size(), plan.tree.size());
}

}  // namespace
}  // namespace cdp::client::test
