#include "cdp/play/match_runner.hpp"

#include <chrono>

namespace cdp {

MatchRunner::MatchRunner(const Environment& env, const std::string& method,
                         const SeekerConfig& config, std::uint64_t seed, int step_limit,
                         const StartRule& start)
    : rng_(seed),
      match_(Match::random_start(env.world, rng_, step_limit, env.rules(), start)),
      seeker_(make_seeker(method, *env.bank, *env.cdp, config)) {}

SeekerDecision MatchRunner::decide(const SeekerObservation& seen) {
  const auto t0 = std::chrono::steady_clock::now();
  SeekerDecision d;
  d.action = seeker_->act(seen, rng_);
  d.planning_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  d.mode = seeker_->last_mode();
  d.plan = seeker_->last_plan();
  return d;
}

Rng MatchRunner::side_generator(std::uint64_t seed) { return Rng(seed ^ 0x9e3779b97f4a7c15ULL); }

}  // namespace cdp
