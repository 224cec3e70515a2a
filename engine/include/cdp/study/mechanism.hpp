#pragma once
// How the seeker methods differ on the way to the catch, per (map, method): the numbers behind
// the paper's claim that steering the hider towards Critical Decision Points makes it give its
// strategy away sooner (Fig. 2). From the episodes' rows (EpisodeResult), pooled over every
// strategy and episode of a (map, method):
//
//   episodes               rows
//   plans                  planning decisions (steps on which the seeker saw the hider and
//                          planned); the denominator of changed_share
//   changed_share          changed_plans / plans: the share of plans whose action differs from
//                          the one Baseline 2's planner (the same settings without the CDP term)
//                          takes on the same state (seeker pose, observed hider pose, belief
//                          after the update). Only for the methods that plan with the CDP term
//                          (plans_with_cdp_term); none for the others (n/a) and when no plans
//   sightings_per_episode  sightings / episodes
//   unseen_share           unseen_sightings / sightings: the share of sightings made while the
//                          hider could not see the seeker (the true state, at the same step)
//   cdp_entropy_drop       mean over the sightings where the observed hider cell is a CDP of
//                          the belief's entropy before the seeker's step minus after it, nats;
//                          none when there were no such sightings. The step includes the
//                          belief's transition, which slightly raises the entropy when the belief
//                          allows switching
//   other_entropy_drop     the same over the other sightings
//   identified_rate        the share of episodes where identified_step is set
//   mean_identified_step,  the mean and the median (the mean of the two middle values for an
//   median_identified_step even count) of identified_step over those episodes; none if none
//
// cdp-sim writes the rows as mechanism.md and mechanism.json (engine/sim/report/mechanism.hpp).

#include <optional>
#include <string>
#include <vector>

#include "cdp/study/experiment.hpp"

namespace cdp {

struct MechanismRow {
  std::string map;
  std::string method;
  int episodes = 0;
  int plans = 0;
  int changed_plans = 0;
  std::optional<double> changed_share;
  int sightings = 0;
  double sightings_per_episode = 0;
  std::optional<double> unseen_share;
  int cdp_sightings = 0;
  std::optional<double> cdp_entropy_drop;
  int other_sightings = 0;
  std::optional<double> other_entropy_drop;
  double identified_rate = 0;
  std::optional<double> mean_identified_step;
  std::optional<double> median_identified_step;
};

// One row per (map, method) present in `rows`, sorted by map then method (as summarize).
std::vector<MechanismRow> mechanism_rows(const std::vector<EpisodeRow>& rows);

}  // namespace cdp
