#pragma once
// The study's rows in tests: made by hand, and compared field by field (the planning time only
// when asked, since it is wall-clock in rows that were played).

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "cdp/study/experiment.hpp"

namespace cdp::testing {

// A row of strategy "spotK" whose seed is the study's for base seed 1.
inline EpisodeRow episode_row(std::string map, std::string method, int strategy, int episode,
                              int steps, bool caught, int identified = -1, int plans = 0,
                              double ms = 0) {
  EpisodeRow r;
  r.map = std::move(map);
  r.method = std::move(method);
  r.strategy = strategy;
  r.strategy_name = "spot" + std::to_string(strategy);
  r.episode = episode;
  r.seed = episode_seed(1, r.map, strategy, episode);
  r.result.steps = steps;
  r.result.caught = caught;
  r.result.identified_step = identified;
  r.result.plans = plans;
  r.result.planning_ms = ms;
  return r;
}

inline void expect_same_rows(const std::vector<EpisodeRow>& a, const std::vector<EpisodeRow>& b,
                             bool with_planning_ms = false) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_EQ(a[i].map, b[i].map);
    EXPECT_EQ(a[i].method, b[i].method);
    EXPECT_EQ(a[i].strategy, b[i].strategy);
    EXPECT_EQ(a[i].strategy_name, b[i].strategy_name);
    EXPECT_EQ(a[i].episode, b[i].episode);
    EXPECT_EQ(a[i].seed, b[i].seed);
    EXPECT_EQ(a[i].result.steps, b[i].result.steps);
    EXPECT_EQ(a[i].result.caught, b[i].result.caught);
    EXPECT_EQ(a[i].result.identified_step, b[i].result.identified_step);
    EXPECT_EQ(a[i].result.sightings, b[i].result.sightings);
    EXPECT_EQ(a[i].result.plans, b[i].result.plans);
    EXPECT_EQ(a[i].result.changed_plans, b[i].result.changed_plans);
    EXPECT_EQ(a[i].result.unseen_sightings, b[i].result.unseen_sightings);
    EXPECT_EQ(a[i].result.cdp_sightings, b[i].result.cdp_sightings);
    EXPECT_EQ(a[i].result.cdp_entropy_drop, b[i].result.cdp_entropy_drop);  // deterministic
    EXPECT_EQ(a[i].result.other_sightings, b[i].result.other_sightings);
    EXPECT_EQ(a[i].result.other_entropy_drop, b[i].result.other_entropy_drop);
    if (with_planning_ms) {
      EXPECT_EQ(a[i].result.planning_ms, b[i].result.planning_ms);
    }
  }
}

}  // namespace cdp::testing
