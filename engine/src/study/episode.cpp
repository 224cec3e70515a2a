#include "cdp/study/episode.hpp"

#include <chrono>

#include <nlohmann/json.hpp>

namespace cdp {

EpisodeDesign study_design(int step_limit) {
  EpisodeDesign d;
  d.step_limit = step_limit;
  d.start.whole_map = true;
  d.start.min_distance = kStudyMinStartDistance;
  return d;
}

std::string episode_design_json(const EpisodeDesign& d) {
  const nlohmann::json j = {{"step_limit", d.step_limit},
                            {"starts", d.start.whole_map ? "map" : "spawn"},
                            {"min_start_distance", d.start.min_distance},
                            {"hider_switch", d.hider.switch_probability},
                            {"hider_random", d.hider.random_moves},
                            {"observation_noise", d.observation_noise}};
  return j.dump();
}

namespace {

// Does the belief's most likely strategy name the truth? A tie (as at the uniform start) does
// not count.
bool leads(const Belief* bel, int truth) {
  if (!bel) return false;
  const Eigen::VectorXd p = bel->probabilities();
  for (int i = 0; i < p.size(); ++i) {
    if (i != truth && p(i) >= p(truth)) return false;
  }
  return true;
}

}  // namespace

EpisodeResult run_episode(const Environment& env, const std::string& method, int strategy, std::uint64_t seed,
                          const SeekerConfig& config, const EpisodeDesign& design, const EpisodeObserver& observer) {
  Rng rng(seed);
  const Rules& rules = env.rules();
  Match match = Match::random_start(env.world, rng, design.step_limit, rules, design.start);
  Rng streams(seed ^ 0x9e3779b97f4a7c15ULL);
  SimulatedHider hider(env.bank->strategies(), strategy, design.hider, streams.split());
  Rng noise(streams.split());
  auto seeker = make_seeker(method, *env.bank, *env.cdp, config);
  const World& world = *env.world;
  EpisodeResult r;
  if (observer) observer(match, hider, *seeker);
  while (!match.over()) {
    SeekerObservation seen = match.seeker_observation();
    HiderObservation hider_seen = match.hider_observation();
    const double p = design.observation_noise;
    if (seen.hider) seen.hider = observed_pose(world, p, *seen.hider, seen.self.cell, noise);
    if (hider_seen.seeker) {
      hider_seen.seeker = observed_pose(world, p, *hider_seen.seeker, hider_seen.self.cell, noise);
    }
    const Action ha = hider.act(hider_seen);
    const auto t0 = std::chrono::steady_clock::now();
    const Action sa = seeker->act(seen, rng);
    const auto t1 = std::chrono::steady_clock::now();
    if (seen.hider) ++r.sightings;
    if (seeker->last_plan()) {
      ++r.plans;
      r.planning_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
    }
    // The belief after this step's update, against the strategy the hider follows now.
    if (leads(seeker->belief(), hider.strategy_index())) {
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

EpisodeResult run_episode(const Environment& env, const std::string& method, int strategy, std::uint64_t seed,
                          const SeekerConfig& config, int step_limit, const EpisodeObserver& observer) {
  EpisodeDesign design;
  design.step_limit = step_limit;
  return run_episode(env, method, strategy, seed, config, design, observer);
}

}  // namespace cdp
