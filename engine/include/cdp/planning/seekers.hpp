#pragma once
// The three seekers of the paper's study (IV.C), each behind SeekerController:
//
// - `cdp` (our method): whenever the hider is visible, RHP towards Critical Decision Points
//   (rhp_planner.hpp) with the Bayesian update of Eq. 3.
// - `distance` (Baseline 2): the same RHP minimising only the distance to the hider, with the
//   Bayesian update.
// - `random` (Baseline 1): random exploration, with the Bayesian update whenever the hider is
//   visible (the belief does not steer it).
//
// The two planning seekers share what they do while the hider is out of view (IV.B): if it was
// seen within the last D-1 steps they play the stored action queue of the last plan; after that,
// the default exploration: go to the hiding spot of the most likely strategy ("the seeker
// chooses an object on the map according to the policy it is following and navigates toward
// it"). Our addition: a spot reached without finding the hider is set aside and the next most
// likely one taken, until the hider is seen again or all were tried; otherwise the seeker would
// wait at an empty spot for the rest of the game.

#include <memory>
#include <string>
#include <vector>

#include "cdp/inference/belief.hpp"
#include "cdp/planning/random_exploration.hpp"
#include "cdp/planning/rhp_planner.hpp"

namespace cdp {

enum class SearchKind { Merged, Tree };

struct SeekerConfig {
  RhpConfig rhp;
  BeliefConfig belief;
  SearchKind search = SearchKind::Merged;
};

class PlanningSeeker final : public SeekerController {
 public:
  // config.rhp.influence picks the method: true for `cdp`, false for `distance`.
  PlanningSeeker(const PolicyBank& bank, const CdpMap& cdp, const SeekerConfig& config);
  std::string_view name() const override { return config_.rhp.influence ? "cdp" : "distance"; }
  Action act(const SeekerObservation& obs, Rng& rng) override;
  const Belief* belief() const override { return &belief_; }
  const Plan* last_plan() const override { return planned_ ? &plan_ : nullptr; }
  std::string_view last_mode() const override { return mode_; }

 private:
  Action explore(const Cell& at);
  const PolicyBank& bank_;
  RhpPlanner planner_;
  SeekerConfig config_;
  Belief belief_;
  std::optional<Pose> previous_;   // the hider's pose at the last step, if it was seen then
  int last_seen_step_ = -1000;
  std::vector<Action> queue_;
  std::vector<bool> tried_;        // spots reached without finding the hider
  Plan plan_;
  bool planned_ = false;
  std::string_view mode_ = "explore";
};

class RandomSeeker final : public SeekerController {
 public:
  RandomSeeker(const PolicyBank& bank, const BeliefConfig& belief);
  std::string_view name() const override { return "random"; }
  Action act(const SeekerObservation& obs, Rng& rng) override;
  const Belief* belief() const override { return &belief_; }

 private:
  const PolicyBank& bank_;
  RandomExploration motion_;
  Belief belief_;
  std::optional<Pose> previous_;
};

// Every setting of a seeker as a JSON object (text), for the logs and study folders that must
// say exactly what produced their numbers.
std::string seeker_config_json(const SeekerConfig& config);

// The method names, as the command line and the server take them.
inline const std::vector<std::string>& seeker_methods() {
  static const std::vector<std::string> methods{"cdp", "distance", "random"};
  return methods;
}

// Makes a seeker by method name; throws std::invalid_argument naming the value and the choices.
std::unique_ptr<SeekerController> make_seeker(const std::string& method, const PolicyBank& bank, const CdpMap& cdp,
                                              const SeekerConfig& config = {});

}  // namespace cdp
