#pragma once
// The three seekers of the paper's study (IV.C), each behind SeekerController:
//
// - `cdp` (our method): whenever the hider is visible, RHP towards Critical Decision Points
//   (rhp_planner.hpp) with the Bayesian update of Eq. 3.
// - `distance` (Baseline 2): the same RHP minimising only the distance to the hider, with the
//   Bayesian update.
// - `random` (Baseline 1): random exploration, with the Bayesian update whenever the hider is
//   visible (the belief does not steer it).
// - `cdp-watch` (ours, beside the paper's): `cdp` with the terms of what IV.D says its seeker
//   did, watching the hider decide at a CDP unseen and intercepting a learned strategy
//   (RhpConfig::watch; docs/method.md, "cdp-watch").
//
// The two planning seekers share what they do while the hider is out of view (IV.B): if it was
// seen within the last D-1 steps they play the stored action queue of the last plan; after that,
// the default exploration: go to the hiding spot of the most likely strategy ("the seeker
// chooses an object on the map according to the policy it is following and navigates toward
// it"). Our addition: a spot reached without finding the hider is set aside and the next most
// likely one taken, until the hider is seen again or all were tried; otherwise the seeker would
// wait at an empty spot for the rest of the game.
//
// Among equally likely spots (every spot, under the uniform belief at the start) the paper
// names no order. Taking them in the map file's order made every study's per-strategy means
// rise with the spot's place in the file, the same for both planning seekers, which drowned
// any difference between them. The default takes the nearest by path from the seeker (what a
// searcher does, and the same on any file order); a seeded draw and the file's order remain
// as options (ExploreTies).

#include <memory>
#include <string>
#include <vector>

#include "cdp/inference/belief.hpp"
#include "cdp/planning/random_exploration.hpp"
#include "cdp/planning/rhp_planner.hpp"

namespace cdp {

// The RHP search: the merged tree (states merged by what the planner predicts, the default) or
// the plain tree of every branch (rhp_planner.hpp).
enum class SearchKind { Merged, Tree };
std::string_view search_kind_name(SearchKind k);  // "merged", "tree"
// Throws std::invalid_argument naming the value and the choices.
SearchKind parse_search_kind(std::string_view name);
// The plan the search `kind` makes: the one place that picks between the two, for the seeker, a
// decision case planned again and the debugger.
Plan search(const RhpPlanner& planner, SearchKind kind, const Pose& seeker, const Pose& hider,
            const Eigen::VectorXd& belief);

// How the default exploration chooses among equally likely hiding spots.
enum class ExploreTies {
  Nearest,  // the nearest by path from the seeker, then the first in the map's order
  Random,   // drawn uniformly, from the seeker's generator
  Order,    // the first in the map's order, chosen anew every step (the rule before these)
};
std::string_view explore_ties_name(ExploreTies t);  // "nearest", "random", "order"
// Throws std::invalid_argument naming the value and the choices.
ExploreTies parse_explore_ties(std::string_view name);

struct SeekerConfig {
  RhpConfig rhp;
  BeliefConfig belief;
  SearchKind search = SearchKind::Merged;
  ExploreTies explore_ties = ExploreTies::Nearest;
};

class PlanningSeeker final : public SeekerController {
 public:
  // config.rhp picks the method (apply_method).
  PlanningSeeker(const PolicyBank& bank, const CdpMap& cdp, const SeekerConfig& config);
  std::string_view name() const override;
  Action act(const SeekerObservation& obs, Rng& rng) override;
  const Belief* belief() const override { return &belief_; }
  const Plan* last_plan() const override { return planned_ ? &plan_ : nullptr; }
  std::string_view last_mode() const override { return mode_; }

 private:
  Action explore(const Cell& at, Rng& rng);
  // The spot to explore towards: the current target while it is untried and still among the
  // most likely, else the most likely untried spot, ties broken as config_.explore_ties says
  // (so a drawn target is kept until reached); with Order, the first most likely untried spot
  // every step. -1 when every spot was tried.
  int next_spot(const Cell& at, Rng& rng);
  int choose_among(const std::vector<int>& tied, const Cell& at, Rng& rng) const;
  const PolicyBank& bank_;
  RhpPlanner planner_;
  SeekerConfig config_;
  Belief belief_;
  std::optional<Pose> previous_;  // the hider's pose at the last step, if it was seen then
  int last_seen_step_ = -1000;
  std::vector<Action> queue_;
  std::vector<bool> tried_;  // spots reached without finding the hider
  int target_ = -1;          // the spot the exploration is heading for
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
// say exactly what produced their numbers: the fields of seeker_settings.hpp under their keys.
std::string seeker_config_json(const SeekerConfig& config);
// The settings read back from seeker_config_json's text; a field an older log lacks takes the
// value the seeker then had (SeekerSetting::before_logged). Throws std::invalid_argument naming
// the field and what it must be, e.g. "rhp.horizon" must be an integer between 1 and 12, not 13.
SeekerConfig seeker_config_from_json(const std::string& config_json);

// The method names, as the command line and the server take them.
inline const std::vector<std::string>& seeker_methods() {
  static const std::vector<std::string> methods{"cdp", "distance", "random", "cdp-watch"};
  return methods;
}

// Sets what a planning method's name decides in its settings: the CDP term (cdp, cdp-watch)
// and the watch terms (cdp-watch). Throws std::invalid_argument for a name that is not a method.
void apply_method(const std::string& method, SeekerConfig& config);

// Makes a seeker by method name; throws std::invalid_argument naming the value and the choices.
std::unique_ptr<SeekerController> make_seeker(const std::string& method, const PolicyBank& bank,
                                              const CdpMap& cdp, const SeekerConfig& config = {});

}  // namespace cdp
