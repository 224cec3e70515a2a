#pragma once
// The seeker's decision maker. Every seeker method (the paper's CDP planner and its two
// baselines) sits behind this one interface, so that the experiment runner, the game server and
// the conformance test treat them alike.
//
// Contract: act() is called once per step with what the seeker observes after the previous step
// (and before the first step, with the start observation). It returns an action that is legal
// from obs.self.cell. Every random choice draws from the rng passed in, so the same seed and
// the same observations give the same actions.

#include <string_view>

#include "cdp/game/match.hpp"
#include "cdp/util/rng.hpp"

namespace cdp {

class Belief;
struct Plan;

class SeekerController {
 public:
  virtual ~SeekerController() = default;
  virtual std::string_view name() const = 0;
  virtual Action act(const SeekerObservation& obs, Rng& rng) = 0;

  // The belief over the policy bank after the last act(), for seekers that keep one.
  virtual const Belief* belief() const { return nullptr; }
  // The plan behind the last act(), when that act() planned (the hider was in view).
  virtual const Plan* last_plan() const { return nullptr; }
  // How the last act() decided, in a word: "plan", "queue", "explore", "random".
  virtual std::string_view last_mode() const { return "random"; }
};

}  // namespace cdp
