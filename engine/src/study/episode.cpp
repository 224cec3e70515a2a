#include "cdp/study/episode.hpp"

#include <chrono>

namespace cdp {

EpisodeResult run_episode(const Environment& env, const std::string& method, int strategy, std::uint64_t seed,
                          const SeekerConfig& config, int step_limit, const EpisodeObserver& observer) {
  Rng rng(seed);
  Match match = Match::random_start(env.world, rng, step_limit);
  SimulatedHider hider(env.bank->strategy(strategy));
  auto seeker = make_seeker(method, *env.bank, *env.cdp, config);
  EpisodeResult r;
  if (observer) observer(match, hider, *seeker);
  while (!match.over()) {
    const SeekerObservation seen = match.seeker_observation();
    const Action ha = hider.act(match.hider_observation());
    const auto t0 = std::chrono::steady_clock::now();
    const Action sa = seeker->act(seen, rng);
    const auto t1 = std::chrono::steady_clock::now();
    if (seen.hider) ++r.sightings;
    if (seeker->last_plan()) {
      ++r.plans;
      r.planning_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
    }
    // The belief after this step's update: does its top strategy match the truth?
    // A tie (as at the uniform start) does not count as identified.
    const Belief* bel = seeker->belief();
    bool top = false;
    if (bel) {
      const Eigen::VectorXd p = bel->probabilities();
      top = true;
      for (int i = 0; i < p.size(); ++i) top = top && (i == strategy || p(i) < p(strategy));
    }
    if (top) {
      if (r.identified_step < 0) r.identified_step = match.state().step;
    } else {
      r.identified_step = -1;
    }
    match.step(ha, sa);
    if (observer) observer(match, hider, *seeker);
  }
  r.steps = match.state().step;
  r.caught = match.state().outcome == Outcome::Caught;
  return r;
}

}  // namespace cdp
