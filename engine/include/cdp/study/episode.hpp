#pragma once
// One episode of the paper's simulation study (IV.C): a simulated hider following one strategy
// of the bank against one seeker method, from seeded random starts, until the catch or the step
// limit.

#include <cstdint>
#include <functional>
#include <string>

#include "cdp/inference/environment.hpp"
#include "cdp/planning/seekers.hpp"

namespace cdp {

struct EpisodeResult {
  int steps = 0;             // steps played
  bool caught = false;
  // The step from which the belief's most likely strategy was the true one and stayed so to
  // the end; -1 when it never settled on the truth.
  int identified_step = -1;
  int sightings = 0;         // steps on which the seeker saw the hider
  int plans = 0;             // planning decisions made
  double planning_ms = 0;    // total time spent planning
};

// Called after every step (and once before the first) with the match and the seeker.
using EpisodeObserver = std::function<void(const Match&, const SimulatedHider&, const SeekerController&)>;

EpisodeResult run_episode(const Environment& env, const std::string& method, int strategy, std::uint64_t seed,
                          const SeekerConfig& config = {}, int step_limit = kPaperStepLimit,
                          const EpisodeObserver& observer = {});

}  // namespace cdp
