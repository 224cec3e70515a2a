#pragma once
// The cost terms of the cdp-watch extension (ours, not the paper's: docs/method.md, "cdp-watch"),
// shared by the literal tree and the exact-state search so that both score a branch alike.
//
// The paper's aim for a Critical Decision Point is to watch the hider decide there: "a robot
// can significantly reduce uncertainty regarding the human's strategy by observing actions at
// these points". For a branch planned against strategy pi_i the extension adds
//
//   lambda3 * sum over the predicted steps d = 1 .. D of H_d / 1000,
//
// H_d the belief's entropy (milli-nats) after that step's predicted observation taken alone
// against the current belief: the entropy after seeing the hider at its predicted pose when
// the seeker sees it there while the hider does not see the seeker (so that, unless it remembers
// an earlier sighting, its next move is its strategy's, not the evasion every strategy shares),
// and the current entropy otherwise; a step that catches ends the branch and is not scored.
// Each step is scored alone so that the term adds up along a branch and the searches stay
// exact; in expectation, for observations independent given the strategy, the summed drops
// bound the drop of them all from above. The observation is scored with the state likelihood
// of the bank (Eq. 3), the filter's default.
//
// Interception: a strategy whose belief is at least `intercept_belief` is taken as learned
// (IV.D: "it then selected actions to intercept the hider quickly once it learned the hider's
// strategy"); its branches end on the time the seeker needs to meet the hider's predicted way
// to its spot instead of the distance to the hider, and without the CDP term (the cone penalty
// stays: a hider that sees the seeker leaves its way).

#include <Eigen/Core>
#include <unordered_map>
#include <vector>

#include "cdp/inference/policy_bank.hpp"
#include "cdp/planning/rhp_planner.hpp"
#include "planner_context.hpp"

namespace cdp::detail {

class WatchTerms {
 public:
  WatchTerms(const PolicyBank& bank, const RhpConfig& config, const Eigen::VectorXd& belief);

  bool on() const { return on_; }
  // The belief's entropy now, in milli-nats.
  int entropy_now() const { return entropy_now_; }
  // The belief's entropy in milli-nats after the hider is seen at `hider`, that alone.
  int entropy_after(const Pose& hider) const;
  // Is the step on which the seeker arrives at `seeker` and the hider at `hider` watched?
  bool watched(const Pose& seeker, const Pose& hider) const;
  // Adds the step's part of the term to a branch's parts (nothing when off).
  void add_step(CostParts& parts, const Pose& seeker, const Pose& hider) const;

  // Is strategy i planned against by interception?
  bool intercepts(int strategy) const {
    return on_ && intercept_[static_cast<std::size_t>(strategy)];
  }
  // The steps after the horizon until a seeker on `seeker` meets a hider on `hider` that
  // follows strategy i's way to its spot: the first k with dist(seeker, p_k) <= k along the
  // way p_0 = hider, p_1, ..., and at the spot (where the hider stays) the seeker's distance.
  int intercept_time(int strategy, int seeker, int hider) const;
  // Strategy i's way from node `hider` to its spot (its nodes, the spot last), as
  // intercept_time follows it.
  const std::vector<int>& way(int strategy, int hider) const;

  // A branch's value: lambda1 * cdp + lambda2 * task + lambda3 * entropy / 1000, 0 for a catch.
  double value(const CostParts& parts) const;

 private:
  const PolicyBank& bank_;
  const RhpConfig& config_;
  bool on_;
  Eigen::VectorXd belief_;
  int entropy_now_ = 0;
  std::vector<bool> intercept_;
  mutable StampedMap<int> entropy_after_;  // state index -> milli-nats
  mutable std::unordered_map<long long, std::vector<int>>
      ways_;  // strategy * nodes + node -> its way
};

}  // namespace cdp::detail
