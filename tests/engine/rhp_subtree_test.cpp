// The planner debugger's subtree (RhpPlanner::subtree): the literal tree at any node agrees with
// the plan (the root's best branches, each first action's best under the chosen strategy, the
// chosen path's predicted hider), each node's best is the best of its children's, a leaf is
// scored as Eq. 2 says, and the query's limits hold.

#include <gtest/gtest.h>

#include <map>

#include "cdp/inference/environment.hpp"
#include "cdp/io/map_file.hpp"
#include "cdp/planning/rhp_planner.hpp"
#include "sanitizers.hpp"

namespace cdp {
namespace {

#if defined(CDP_UNDER_SANITIZERS)
constexpr int kSituations = 6;
#else
constexpr int kSituations = 40;
#endif

const Environment& shipped(const std::string& map) {
  static std::map<std::string, std::shared_ptr<const Environment>> cache;
  auto& env = cache[map];
  if (!env)
    env = Environment::build(load_map_file(std::string(CDP_MAPS_DIR) + "/" + map + ".yaml"));
  return *env;
}

struct Situation {
  Pose seeker, hider;
  Eigen::VectorXd belief;
};

// The seeker within 6 steps of the hider and seeing it, as when it plans in a game; a random
// belief with no zeros.
Situation situation(const World& w, int strategies, Rng& rng) {
  for (;;) {
    Situation s;
    s.hider = {w.cell_of(static_cast<int>(rng.uniform_int(0, w.node_count() - 1))),
               static_cast<Heading>(rng.uniform_int(0, kHeadingCount - 1))};
    const Cell c = w.cell_of(static_cast<int>(rng.uniform_int(0, w.node_count() - 1)));
    if (c == s.hider.cell || w.distance(c, s.hider.cell) > 6) continue;
    s.seeker = {c, static_cast<Heading>(rng.uniform_int(0, kHeadingCount - 1))};
    s.belief = Eigen::VectorXd(strategies);
    for (int i = 0; i < strategies; ++i) s.belief(i) = rng.uniform01() + 0.05;
    s.belief /= s.belief.sum();
    return s;
  }
}

void expect_same_parts(const CostParts& a, const CostParts& b, const std::string& what) {
  EXPECT_EQ(a.caught, b.caught) << what;
  EXPECT_EQ(a.end_depth, b.end_depth) << what;
  EXPECT_DOUBLE_EQ(a.value, b.value) << what;
  if (a.caught || b.caught) return;  // a catch's value is 0 whatever its parts
  EXPECT_EQ(a.cdp_distance, b.cdp_distance) << what;
  EXPECT_EQ(a.task, b.task) << what;
  EXPECT_EQ(a.cone_steps, b.cone_steps) << what;
  EXPECT_EQ(a.watch_steps, b.watch_steps) << what;
  EXPECT_EQ(a.entropy, b.entropy) << what;
  EXPECT_EQ(a.intercept, b.intercept) << what;
}

RhpConfig method_config(const std::string& method, int horizon) {
  RhpConfig c;
  c.horizon = horizon;
  c.influence = method != "distance";
  c.watch = method == "cdp-watch";
  c.alternatives = kActionCount;  // every first action in the plan's tree, to compare with
  return c;
}

class Subtrees : public ::testing::TestWithParam<std::string> {};

// The root and its children against the literal tree's plan (search_tree), on random situations.
TEST_P(Subtrees, TheRootAndItsChildrenAreThePlans) {
  const Environment& env = shipped("crossroad");
  const World& w = *env.world;
  const int n = env.bank->size();
  Rng rng(7);
  for (int k = 0; k < kSituations; ++k) {
    const Situation s = situation(w, n, rng);
    const RhpPlanner planner(*env.bank, *env.cdp, method_config(GetParam(), 3));
    const Plan plan = planner.search_tree(s.seeker, s.hider, s.belief);
    const Subtree t = planner.subtree(s.seeker, s.hider, s.belief, {{}, 1, 500});
    ASSERT_FALSE(t.nodes.empty());
    const SubtreeNode& root = t.nodes.front();
    ASSERT_EQ(root.strategies.size(), static_cast<std::size_t>(n));
    EXPECT_TRUE(root.chosen);
    for (int i = 0; i < n; ++i) {
      const std::string what = "situation " + std::to_string(k) + " strategy " + std::to_string(i);
      expect_same_parts(root.strategies[static_cast<std::size_t>(i)].best,
                        plan.strategies[static_cast<std::size_t>(i)].parts, what);
      EXPECT_DOUBLE_EQ(root.strategies[static_cast<std::size_t>(i)].cost,
                       plan.strategies[static_cast<std::size_t>(i)].cost)
          << what;
    }
    // Each first action's best under the chosen strategy: the plan's tree keeps them all.
    int compared = 0;
    for (const PlanNode& p : plan.tree) {
      if (p.depth != 1) continue;
      const auto c = std::find_if(t.nodes.begin(), t.nodes.end(), [&](const SubtreeNode& x) {
        return x.depth == 1 && x.action == p.action;
      });
      ASSERT_NE(c, t.nodes.end());
      EXPECT_EQ(c->seeker, p.seeker);
      EXPECT_EQ(c->chosen, p.chosen);
      const SubtreeBranch& b = c->strategies[static_cast<std::size_t>(plan.strategy)];
      expect_same_parts(b.best, p.parts, "first action " + std::string(action_name(p.action)));
      EXPECT_EQ(b.hider, p.hider[static_cast<std::size_t>(plan.strategy)]);
      ++compared;
    }
    EXPECT_EQ(compared, root.children);
  }
}

// Down the whole tree at D = 3: a node's best is the best of its children's (a smaller value,
// or the same ending sooner, the first in action order), its `next` the child that gives it; a
// leaf of the distance seeker is scored by the distance at the end.
TEST_P(Subtrees, EachNodesBestIsItsBestChilds) {
  const Environment& env = shipped("small-dense-room");
  const World& w = *env.world;
  const int n = env.bank->size();
  Rng rng(11);
  for (int k = 0; k < kSituations / 2; ++k) {
    const Situation s = situation(w, n, rng);
    const RhpPlanner planner(*env.bank, *env.cdp, method_config(GetParam(), 3));
    const Subtree t = planner.subtree(s.seeker, s.hider, s.belief, {{}, 3, 5000});
    EXPECT_FALSE(t.truncated);
    std::vector<std::vector<int>> children(t.nodes.size());
    for (std::size_t j = 1; j < t.nodes.size(); ++j)
      children[static_cast<std::size_t>(t.nodes[j].parent)].push_back(static_cast<int>(j));
    for (std::size_t j = 0; j < t.nodes.size(); ++j) {
      const SubtreeNode& node = t.nodes[j];
      EXPECT_EQ(static_cast<int>(children[j].size()), node.children) << "node " << j;
      for (int i = 0; i < n; ++i) {
        const SubtreeBranch& b = node.strategies[static_cast<std::size_t>(i)];
        if (b.ended || b.caught) {
          EXPECT_FALSE(b.next);
          continue;
        }
        if (node.depth == t.horizon) {
          EXPECT_FALSE(b.next);
          if (GetParam() == "distance") {
            EXPECT_EQ(b.best.task - 4 * b.best.cone_steps,
                      w.distance(node.seeker.cell, b.hider.cell));
            EXPECT_EQ(b.best.cone_steps, 0);  // Baseline 2 draws no penalty
          }
          continue;
        }
        const SubtreeBranch* best = nullptr;
        Action best_action = Action::Stay;
        for (int c : children[j]) {
          const SubtreeBranch& cb =
              t.nodes[static_cast<std::size_t>(c)].strategies[static_cast<std::size_t>(i)];
          ASSERT_FALSE(cb.ended);
          const bool better =
              !best || cb.best.value < best->best.value ||
              (cb.best.value == best->best.value && cb.best.end_depth < best->best.end_depth);
          if (better) {
            best = &cb;
            best_action = t.nodes[static_cast<std::size_t>(c)].action;
          }
        }
        ASSERT_NE(best, nullptr);
        const std::string what = "node " + std::to_string(j) + " strategy " + std::to_string(i);
        expect_same_parts(b.best, best->best, what);
        ASSERT_TRUE(b.next) << what;
        EXPECT_EQ(*b.next, best_action) << what;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, Subtrees, ::testing::Values("cdp", "distance", "cdp-watch"),
                         [](const auto& p) {
                           std::string name = p.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// The chosen branch opened node by node: every node on it is marked chosen, and its predicted
// hider is the plan's.
TEST(Subtree, TheChosenBranchIsMarkedAndPredictsThePlansHider) {
  const Environment& env = shipped("large-sparse-room");
  const int n = env.bank->size();
  Rng rng(3);
  const Situation s = situation(*env.world, n, rng);
  const RhpPlanner planner(*env.bank, *env.cdp, method_config("cdp", 5));
  const Plan plan = planner.search_merged(s.seeker, s.hider, s.belief);
  std::vector<Action> path{plan.action};
  path.insert(path.end(), plan.queue.begin(), plan.queue.end());
  const StrategyPlan& chosen = plan.strategies[static_cast<std::size_t>(plan.strategy)];
  for (std::size_t d = 0; d <= path.size(); ++d) {
    const std::vector<Action> prefix(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(d));
    const Subtree t = planner.subtree(s.seeker, s.hider, s.belief, {prefix, 0, 1});
    ASSERT_EQ(t.nodes.size(), 1u);
    const SubtreeNode& node = t.nodes.front();
    EXPECT_TRUE(node.chosen) << "depth " << d;
    EXPECT_EQ(node.path, prefix);
    EXPECT_EQ(node.seeker, chosen.seeker[d]);
    EXPECT_EQ(node.strategies[static_cast<std::size_t>(plan.strategy)].hider, chosen.hider[d]);
    EXPECT_DOUBLE_EQ(node.strategies[static_cast<std::size_t>(plan.strategy)].cost, plan.cost);
    if (d < path.size()) {
      EXPECT_EQ(node.strategies[static_cast<std::size_t>(plan.strategy)].next, path[d]);
    }
  }
}

TEST(Subtree, KeepsToItsLimitsAndNamesWhatIsWrong) {
  const Environment& env = shipped("crossroad");
  const World& w = *env.world;
  const int n = env.bank->size();
  Rng rng(5);
  const Situation s = situation(w, n, rng);
  const RhpPlanner planner(*env.bank, *env.cdp, method_config("cdp", 5));
  const Subtree some = planner.subtree(s.seeker, s.hider, s.belief, {{}, 3, 20});
  EXPECT_EQ(some.nodes.size(), 20u);
  EXPECT_TRUE(some.truncated);
  for (std::size_t j = 1; j < some.nodes.size(); ++j)
    EXPECT_LE(some.nodes[j - 1].depth, some.nodes[j].depth) << "breadth first";
  EXPECT_THROW(planner.subtree(s.seeker, s.hider, s.belief, {{}, 6, 20}), std::invalid_argument);
  EXPECT_THROW(planner.subtree(s.seeker, s.hider, s.belief, {{}, 1, 0}), std::invalid_argument);
  EXPECT_THROW(
      planner.subtree(s.seeker, s.hider, s.belief, {std::vector<Action>(6, Action::Stay), 0, 1}),
      std::invalid_argument);
  // An action into a wall, named with its place in the path and the cell.
  Action into_wall = Action::Stay;
  for (Action a : kAllActions) {
    if (!w.grid().is_legal(s.seeker.cell, a)) into_wall = a;
  }
  if (into_wall != Action::Stay) {
    try {
      planner.subtree(s.seeker, s.hider, s.belief, {{into_wall}, 0, 1});
      ADD_FAILURE() << "an illegal path was opened";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("action 1 (" + std::string(action_name(into_wall)) +
                                           ") is not legal from"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(planner.subtree(s.seeker, s.hider, Eigen::VectorXd::Ones(1), {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace cdp
