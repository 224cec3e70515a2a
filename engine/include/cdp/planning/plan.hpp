#pragma once
// What the RHP planner returns (rhp_planner.hpp): the plan, each strategy's best branch, the
// bounded tree, and the parts of Eq. 2's cost. Plain data with no Eigen and no planner, so that
// what only shows or sends a plan (the protocol, the clients) does not compile the planner.

#include <optional>
#include <vector>

#include "cdp/world/grid.hpp"

namespace cdp {

// The integer parts of one branch's cost, and its value lambda1 * cdp + lambda2 * task (with
// cdp-watch, + lambda3 * entropy / 1000).
struct CostParts {
  int cdp_distance = 0;  // dist(hider at the end, s_crit)
  int task =
      0;  // dist(seeker, hider) at the end (or the interception time) plus the cone penalties
  int cone_steps = 0;  // how many predicted steps drew the penalty
  int end_depth = 0;   // D, or the depth of the predicted catch
  bool caught = false;
  double value = 0;  // 0 for a catch
  // cdp-watch only (0 and false otherwise):
  int watch_steps =
      0;  // predicted steps on which the seeker sees the hider while the hider does not see it
  int entropy =
      0;  // the belief's entropy after each step's predicted observation, summed, in milli-nats
  bool intercept =
      false;  // the end distance is the time to intercept the strategy's predicted path
  friend bool operator==(const CostParts&, const CostParts&) = default;
};

struct StrategyPlan {
  double cost = 0;              // C_pi_i: (parts.value + offset) / bel(pi_i)
  CostParts parts;              // of the best branch
  std::vector<Action> actions;  // the best branch's seeker actions (to its end)
  std::vector<Pose> seeker;     // poses along it, depth 0 .. end
  std::vector<Pose> hider;      // the hider's predicted poses along it
};

// A node of the tree the planner returns: the chosen path and the best alternatives, each to
// its full depth. Bounded by (alternatives + 1) * D + 1 nodes.
struct PlanNode {
  int parent = -1;
  int depth = 0;
  Action action = Action::Stay;  // the seeker action into this node
  Pose seeker;
  std::vector<Pose> hider;  // predicted under each strategy, given these seeker actions
  CostParts parts;          // the chosen strategy's best branch below this node
  double cost = 0;          // its C_pi
  bool chosen = false;      // on the chosen path
  // cdp-watch: the predicted observation of this step under the chosen strategy.
  bool watched = false;      // the seeker sees the hider here while the hider does not see it
  double entropy_after = 0;  // the belief's entropy (nats) after that observation alone
};

struct Plan {
  Action action = Action::Stay;  // the first action of the chosen branch
  int strategy = 0;              // argmin_i C_pi_i
  double cost = 0;
  std::vector<Action> queue;  // the chosen branch's actions after the first
  std::vector<StrategyPlan> strategies;
  std::vector<PlanNode> tree;
  std::vector<int> critical_in_radius;  // the CDP nodes the cost used
  long expanded = 0;                    // search nodes (tree) or states (merged) expanded
};

// The planner debugger's view of the literal tree (RhpPlanner::subtree): a node reached by a
// sequence of seeker actions from the decision's state, and the levels below it.
struct SubtreeQuery {
  std::vector<Action> path;  // from the root; empty: the root
  int depth = 1;             // levels below the node, 0 .. D - its depth
  int max_nodes = 500;       // at most this many nodes, the opened one included
};

// A node under one strategy of the bank.
struct SubtreeBranch {
  bool ended = false;   // the branch ended in a catch above this node: nothing below holds
  Pose hider;           // the hider's predicted pose here
  bool caught = false;  // the step into this node catches it: the branch ends here
  CostParts best;       // the best branch through this node: the path so far and the best rest
  double cost = 0;      // its C_pi: (best.value + offset) / bel(pi)
  std::optional<Action> next;  // the first action of the best rest; none at a leaf or a catch
};

struct SubtreeNode {
  std::vector<Action> path;      // the seeker's actions from the root
  int parent = -1;               // in Subtree::nodes; -1 for the opened node
  int depth = 0;                 // path.size()
  Action action = Action::Stay;  // the last of path (Stay at the root)
  Pose seeker;
  bool chosen = false;  // on the plan's chosen branch
  int children = 0;     // legal seeker actions below (0 at the horizon or when every branch ended)
  std::vector<SubtreeBranch> strategies;  // one per strategy of the bank
};

struct Subtree {
  int horizon = 0;
  std::vector<SubtreeNode> nodes;  // breadth first, the opened node first, in action order
  bool truncated = false;          // max_nodes left some nodes off
  long expanded = 0;               // states solved, over all strategies
};

}  // namespace cdp
