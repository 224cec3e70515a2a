#pragma once
// One episode of the paper's simulation study (IV.C): a simulated hider following one strategy
// of the bank against one seeker method, from seeded random starts, until the catch or the step
// limit. The rules (catch, evasion, view) are the environment's (env.rules()); how starts are
// drawn, how the simulated hider departs from the bank and how noisy the simulated sensors are
// is the study's design (EpisodeDesign).

#include <cstdint>
#include <functional>
#include <string>

#include "cdp/inference/environment.hpp"
#include "cdp/planning/seekers.hpp"

namespace cdp {

// The least path distance between the two starts of a study's episode, in steps: twice the
// paper's horizon (D = 5), so that no start lets the seeker reach the hider within its first
// plan unless the hider walks towards it.
inline constexpr int kStudyMinStartDistance = 10;

struct EpisodeDesign {
  int step_limit = kPaperStepLimit;
  StartRule start;   // the game's own rule by default; a study draws over the whole map
  HiderModel hider;  // the paper's hider by default: one strategy of the bank, exactly
  // The simulated sensors: the probability that an observed pose is one cell off, for both
  // sides (observed_pose, rules.hpp). 0: exact, as in the paper's simulation.
  double observation_noise = 0;
  friend bool operator==(const EpisodeDesign&, const EpisodeDesign&) = default;
};

// The study's design: starts anywhere on the playable area, kStudyMinStartDistance apart.
EpisodeDesign study_design(int step_limit = kPaperStepLimit);
// The design as a JSON object (text), for the settings files of a study.
std::string episode_design_json(const EpisodeDesign& design);

struct EpisodeResult {
  int steps = 0;  // steps played
  bool caught = false;
  // The step from which the belief's most likely strategy was the hider's (the one it
  // follows at that step, for a switching hider) and stayed so to the end; -1 when it never
  // settled on it.
  int identified_step = -1;
  int sightings = 0;  // steps on which the seeker saw the hider
  int plans = 0;      // planning decisions made
  // Plans whose action differs from the one Baseline 2's planner (the same settings without
  // the CDP term) chooses on the same state: the seeker's pose, the observed hider pose and
  // the belief after this step's update. Measured only for the methods that plan with the CDP
  // term (plans_with_cdp_term); 0 for the others.
  int changed_plans = 0;
  int unseen_sightings = 0;  // sightings on which the hider did not see the seeker
  // Sightings split by whether the observed hider cell is a Critical Decision Point, with the
  // sum over them of the belief's entropy before the seeker's step minus after it (nats). The
  // belief's step includes its transition, which raises the entropy a little when it allows
  // switching (BeliefConfig::switching).
  int cdp_sightings = 0;
  double cdp_entropy_drop = 0;
  int other_sightings = 0;
  double other_entropy_drop = 0;
  double planning_ms = 0;  // total time spent planning
};

// Does the method plan with the CDP term (cdp, cdp-watch)? Those are the methods whose plans
// are compared with Baseline 2's (changed_plans). False for a name that is not a method.
bool plans_with_cdp_term(const std::string& method);

// Called after every step (and once before the first) with the match and the seeker.
using EpisodeObserver =
    std::function<void(const Match&, const SimulatedHider&, const SeekerController&)>;

// Randomness, all from `seed`: the start and then the seeker's own draws from one generator
// (so the same seed gives every method the same start), and the hider's and the observation
// noise's draws from generators of their own, so that they do not shift with the seeker's.
EpisodeResult run_episode(const Environment& env, const std::string& method, int strategy,
                          std::uint64_t seed, const SeekerConfig& config,
                          const EpisodeDesign& design, const EpisodeObserver& observer = {});
// The same with the game's own start rule and the paper's hider.
EpisodeResult run_episode(const Environment& env, const std::string& method, int strategy,
                          std::uint64_t seed, const SeekerConfig& config = {},
                          int step_limit = kPaperStepLimit, const EpisodeObserver& observer = {});

}  // namespace cdp
