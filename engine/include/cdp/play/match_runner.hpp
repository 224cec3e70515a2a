#pragma once
// One game between a seeker method and a hider, as the study's episodes (run_episode), the
// server's rooms and the desktop client's replay of a session log all play it. It owns what must
// be the same in all three for a seed to mean one game:
//
// - the order of random draws: the start poses from the game's generator, seeded with the seed,
//   then every random choice of the seeker from that same generator (so the same seed gives every
//   method the same start); whatever else a caller draws (a simulated hider that departs from its
//   strategy, observation noise) comes from side_generator(seed), so it does not shift the
//   seeker's draws;
// - the seeker made from its method's name and settings (make_seeker);
// - the two halves of a step: the seeker's decision on what it observes (timed, since the study
//   and the server report the planning time), then both actions played at once (Match::step).
//
// A room calls the halves apart: the decision on its planning threads, the step on its strand
// when the hider's action is in. The decision touches only the seeker and the generator, the
// step only the match, so the match may be read while the seeker decides.
//
// The runner sits in the engine rather than above it (the session library): it needs nothing of
// the messages or the log, and the study's episodes, which are the engine's, must play through it.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "cdp/inference/environment.hpp"
#include "cdp/planning/seekers.hpp"

namespace cdp {

// What the seeker decided in the first half of a step.
struct SeekerDecision {
  Action action = Action::Stay;
  double planning_ms = 0;      // the time act() took
  std::string_view mode;       // SeekerController::last_mode()
  const Plan* plan = nullptr;  // the plan behind it, when the seeker planned; valid until the
                               // next decision
};

class MatchRunner {
 public:
  // The start is drawn here, under the environment's rules; `start` says where (the game's own
  // spawn areas by default). The environment must outlive the runner. Throws
  // std::invalid_argument for a method that is not one (seeker_methods()).
  MatchRunner(const Environment& env, const std::string& method, const SeekerConfig& config,
              std::uint64_t seed, int step_limit, const StartRule& start = {});

  const Match& match() const { return match_; }
  const SeekerController& seeker() const { return *seeker_; }

  // The first half: the seeker acts on `seen` (its observation of the match now, or a noisy copy
  // of it) with the game's generator.
  SeekerDecision decide(const SeekerObservation& seen);
  SeekerDecision decide() { return decide(match_.seeker_observation()); }

  // The second half: both actions at once. Throws std::invalid_argument as Match::step does.
  void step(Action hider, Action seeker) { match_.step(hider, seeker); }

  // The generator of everything but the start and the seeker, for the seed: split it once per
  // use (the simulated hider's first, then the observation noise's).
  static Rng side_generator(std::uint64_t seed);

 private:
  Rng rng_;
  Match match_;
  std::unique_ptr<SeekerController> seeker_;
};

}  // namespace cdp
