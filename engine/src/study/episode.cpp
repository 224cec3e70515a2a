#include "cdp/study/episode.hpp"

#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cdp/play/match_runner.hpp"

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

// The planner Baseline 2 would use in the seeker's place, for the methods whose plans are
// compared with it; null for the others.
std::unique_ptr<RhpPlanner> baseline_planner(const Environment& env, const std::string& method,
                                             const SeekerConfig& config) {
  if (!plans_with_cdp_term(method)) return nullptr;
  SeekerConfig c = config;
  apply_method("distance", c);
  return std::make_unique<RhpPlanner>(*env.bank, *env.cdp, c.rhp);
}

// Counts one sighting: whether the hider saw the seeker at the same moment (the true state,
// as the observation was made before the step), and the belief's entropy drop by where the
// hider was seen.
void count_sighting(const Environment& env, const Match& match, const Cell& observed,
                    double entropy_drop, EpisodeResult& r) {
  ++r.sightings;
  if (!match.hider_sees_seeker()) ++r.unseen_sightings;
  const int node = env.world->node_of(observed);
  if (node >= 0 && env.cdp->critical(node)) {
    ++r.cdp_sightings;
    r.cdp_entropy_drop += entropy_drop;
  } else {
    ++r.other_sightings;
    r.other_entropy_drop += entropy_drop;
  }
}

// Would Baseline 2 have acted otherwise on the state the seeker just planned on? A seeker
// plans only on a sighting, so seen.hider is set, and its belief is already updated for it.
bool changed_against(const RhpPlanner& baseline, const SeekerObservation& seen,
                     const SeekerController& seeker, const Plan& plan) {
  const Eigen::VectorXd belief = seeker.belief()->probabilities();
  return baseline.search_merged(seen.self, *seen.hider, belief).action != plan.action;
}

double entropy_of(const SeekerController& seeker) {
  return seeker.belief() ? seeker.belief()->entropy() : 0.0;
}

}  // namespace

bool plans_with_cdp_term(const std::string& method) {
  SeekerConfig c;
  try {
    apply_method(method, c);
  } catch (const std::invalid_argument&) {
    return false;
  }
  return c.rhp.influence;
}

EpisodeResult run_episode(const Environment& env, const std::string& method, int strategy,
                          std::uint64_t seed, const SeekerConfig& config,
                          const EpisodeDesign& design, const EpisodeObserver& observer) {
  MatchRunner game(env, method, config, seed, design.step_limit, design.start);
  Rng streams = MatchRunner::side_generator(seed);
  SimulatedHider hider(env.bank->strategies(), strategy, design.hider, streams.split());
  Rng noise(streams.split());
  const Match& match = game.match();
  const SeekerController& seeker = game.seeker();
  const auto baseline = baseline_planner(env, method, config);
  const World& world = *env.world;
  EpisodeResult r;
  if (observer) observer(match, hider, seeker);
  while (!match.over()) {
    SeekerObservation seen = match.seeker_observation();
    HiderObservation hider_seen = match.hider_observation();
    const double p = design.observation_noise;
    if (seen.hider) seen.hider = observed_pose(world, p, *seen.hider, seen.self.cell, noise);
    if (hider_seen.seeker) {
      hider_seen.seeker = observed_pose(world, p, *hider_seen.seeker, hider_seen.self.cell, noise);
    }
    const Action ha = hider.act(hider_seen);
    const double entropy_before = seen.hider ? entropy_of(seeker) : 0.0;
    const SeekerDecision d = game.decide(seen);
    if (seen.hider)
      count_sighting(env, match, seen.hider->cell, entropy_before - entropy_of(seeker), r);
    if (d.plan) {
      ++r.plans;
      r.planning_ms += d.planning_ms;
      if (baseline && changed_against(*baseline, seen, seeker, *d.plan)) ++r.changed_plans;
    }
    // The belief after this step's update, against the strategy the hider follows now.
    if (leads(seeker.belief(), hider.strategy_index())) {
      if (r.identified_step < 0) r.identified_step = match.state().step;
    } else {
      r.identified_step = -1;
    }
    game.step(ha, d.action);
    if (observer) observer(match, hider, seeker);
  }
  r.steps = match.state().step;
  r.caught = match.state().outcome == Outcome::Caught;
  return r;
}

EpisodeResult run_episode(const Environment& env, const std::string& method, int strategy,
                          std::uint64_t seed, const SeekerConfig& config, int step_limit,
                          const EpisodeObserver& observer) {
  EpisodeDesign design;
  design.step_limit = step_limit;
  return run_episode(env, method, strategy, seed, config, design, observer);
}

}  // namespace cdp
