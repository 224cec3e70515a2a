#pragma once
// Receding Horizon Planning towards Critical Decision Points (paper, Alg. 1 and Eq. 2).
//
// For each strategy pi_i of the bank, the seeker expands the tree of its own action sequences
// of length D against the hider's predicted responses under pi_i, and scores each leaf with
//
//   C_pi_i(s^t) = (lambda1 * dist(s_h^{t+D}, s_crit) + lambda2 * C_task) / bel(pi_i^t)     (Eq. 2)
//
// It then takes the first action of the best branch of the strategy of least cost (Alg. 1,
// line 25), and keeps that branch as its action queue.
//
// Choices the paper leaves open, made here (and in docs/method.md):
// - The hider's response: the strategy's behaviour tree, run on the predicted poses. The hider
//   sees the planned seeker when the seeker is in its cone, and then evades (the evasion is the
//   same for every strategy). At the root the hider remembers no seeker: the seeker cannot know
//   what an unseen hider saw.
// - s_crit: the Critical Decision Point nearest to the hider's pose at t+D among those within
//   `cdp_radius` steps of the hider's current cell (IV.B: "the closest Critical Decision Point ...
//   in a fixed radius around the hider's current position"). With none in the radius the term
//   is 0 for every branch.
// - C_task = dist(seeker, hider) at t+D, plus `cone_penalty` for every predicted step on which
//   the seeker stands in the hider's field of view while the hider is within
//   `approach_distance` steps of such a CDP (IV.B: "the seeker optimizes for staying out of the
//   hider's field of view when it approaches a Critical Decision Point").
// - A catch inside the horizon ends the branch with value 0, and an earlier catch beats a later
//   one. `cost_offset` is added before dividing by the belief, so that a catch predicted under
//   an unlikely strategy does not win outright (0 / bel is 0 for every bel).
// - Ties: the branch found first in action order (stay, E, NE, N, ... SE) at each depth, and the
//   strategy first in the bank's order.
// - Baseline 2 (the `distance` seeker) is this planner with the CDP term and the cone penalty off:
//   C = dist(seeker, hider at t+D) / bel.
//
// Two searches give the same plan: `search_tree` expands the literal tree of Alg. 1, running
// the behaviour trees at every node; `search_merged` merges states with the same future at each
// depth (the seeker's pose, its heading only where the hider can still see it, and the hider's
// chain of unseen moves to the horizon rather than its memory), a dynamic programme over a DAG
// with the bank's precomputed action tables, and shares one search between strategies that
// agree wherever it looked (see rhp_merged.hpp). A test holds them to the same plan.
//
// cdp-watch (RhpConfig::watch, ours) adds the terms of watch_terms.hpp to both; search_merged
// then hands off to search_watch, an exact-state search (rhp_watch.cpp).

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "cdp/inference/cdp_map.hpp"
#include "cdp/inference/policy_bank.hpp"
#include "cdp/planning/plan.hpp"

namespace cdp {

namespace detail {
class ExactSearch;
class MergedSearch;
class WatchTerms;
}  // namespace detail

struct RhpConfig {
  int horizon = 5;            // D; the paper's D is 5
  double lambda_cdp = 1.0;    // lambda1
  double lambda_task = 1.0;   // lambda2
  int cdp_radius = 8;         // steps around the hider's current cell in which CDPs count
  int approach_distance = 2;  // the hider "approaches" a CDP when this close to one
  int cone_penalty = 4;       // added to C_task per predicted step seen while it approaches
  double cost_offset = 1.0;   // added before dividing by the belief
  bool influence = true;      // false: Baseline 2, distance only
  int alternatives = 3;       // other first actions the returned tree keeps, best first
  // The `cdp-watch` extension (ours, not the paper's; docs/method.md, "cdp-watch"). Off for
  // `cdp` and `distance`, which stay Eq. 2 and Baseline 2 exactly.
  bool watch = false;
  // Chosen on the paper's four maps and tb3-world, seed 2 (docs/results.md, "cdp-watch"):
  // lambda3 from {0.5, 1, 2, 4, 8, 16}, the threshold from {0.8, 0.9, 0.95}.
  double lambda_watch = 16.0;  // lambda3, per nat of the belief's entropy left after each step
  double intercept_belief =
      0.95;  // a strategy at least this likely is planned against by interception
};

// The hider as the planner predicts it: its pose and the seeker pose it remembers.
struct PredictedHider {
  Pose pose;
  std::optional<Pose> estimate;
  friend bool operator==(const PredictedHider&, const PredictedHider&) = default;
};

class RhpPlanner {
 public:
  // The bank and the CDP map must outlive the planner.
  RhpPlanner(const PolicyBank& bank, const CdpMap& cdp, const RhpConfig& config = {});

  const RhpConfig& config() const { return config_; }

  // Plans from the current seeker pose and observed hider pose, with the belief's probabilities.
  Plan search_tree(const Pose& seeker, const Pose& hider, const Eigen::VectorXd& belief) const;
  Plan search_merged(const Pose& seeker, const Pose& hider, const Eigen::VectorXd& belief) const;

  // The literal tree of Alg. 1 at a node and the levels below it, for the planner debugger: per
  // strategy, the hider's predicted pose, whether the step catches it, and the best branch
  // through each node, with the plan's chosen branch marked. Exact for every method: each
  // strategy's tree is solved by the exact-state search (exact_search.hpp), so the root's best
  // branches are the plan's and each first action's are those of search_tree. Throws
  // std::invalid_argument for a path with an illegal action, longer than the horizon or through
  // a catch under every strategy, and for a depth or node count out of range.
  Subtree subtree(const Pose& seeker, const Pose& hider, const Eigen::VectorXd& belief,
                  const SubtreeQuery& query) const;

  // One step of the hider under strategy i as the planner predicts it, given the seeker's pose:
  // the fast model of the merged search (tables), equal to the behaviour tree's act().
  PredictedHider predict(int strategy, const PredictedHider& hider, const Pose& seeker) const;

 private:
  friend class detail::MergedSearch;  // search_merged's search (rhp_merged.hpp) reads the Context
  friend class detail::ExactSearch;   // the exact-state search (exact_search.hpp), the same
  struct Context;
  Context context(const Pose& hider) const;
  // cdp-watch's search (search_merged calls it): a dynamic programme over the exact states
  // (seeker pose, predicted hider) of each depth, in rhp_watch.cpp.
  Plan search_watch(const Pose& seeker, const Pose& hider, const Eigen::VectorXd& belief) const;
  // Throws std::invalid_argument for watch settings out of range, or a map or horizon too large
  // for search_watch's state keys.
  void check_watch_config() const;
  // Throws std::invalid_argument for a map or horizon too large for the exact-state search's
  // state keys (64 bits).
  void check_exact_limits() const;
  // The hider's predicted poses under a strategy along a branch's seeker poses (depth 0 .. end),
  // predict() step by step from `hider`, which remembers no seeker at the root.
  void walk_predicted(int strategy, const Pose& hider, const std::vector<Pose>& seekers,
                      std::vector<Pose>& out) const;
  // predict() given what the hider sees of the seeker (nothing, or its pose).
  PredictedHider respond(int strategy, const PredictedHider& hider,
                         const std::optional<Pose>& seen) const;
  // Does the seeker at `seeker` stand in the cone of a hider at `hider` that approaches a CDP?
  bool draws_penalty(const Context& ctx, const Pose& hider, const Pose& seeker) const;
  // The hider's predicted poses under a strategy along a branch's seeker poses (depth 0 .. end),
  // the tree walks with predict(), the merged search with the same rules on node numbers.
  using HiderWalk =
      std::function<void(int strategy, const std::vector<Pose>& seekers, std::vector<Pose>& hider)>;
  // The plan from each strategy's best branch under each first action: Alg. 1, line 25, the
  // queue, and the bounded tree for the inspector.
  Plan finish(Plan plan, const Context& ctx, const detail::WatchTerms& watch, const Pose& seeker,
              const Pose& hider, const Eigen::VectorXd& belief,
              const std::vector<std::vector<CostParts>>& first_action_parts,
              const std::vector<std::vector<std::vector<Action>>>& first_action_paths,
              const HiderWalk& walk_hider) const;

  const PolicyBank& bank_;
  const CdpMap& cdp_;
  RhpConfig config_;
};

}  // namespace cdp
