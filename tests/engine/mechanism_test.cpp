// The mechanism's rows: pooling of the episodes' counts into shares and means per (map, method).
// Their table and JSON are tests/sim/report/mechanism_test.cpp's.

#include "cdp/study/mechanism.hpp"

#include <gtest/gtest.h>

namespace cdp {
namespace {

struct Counts {
  int plans = 0, changed = 0, sightings = 0, unseen = 0;
  int cdp = 0;
  double cdp_drop = 0;
  int other = 0;
  double other_drop = 0;
  int identified = -1;
};

EpisodeRow row(const std::string& map, const std::string& method, int episode, const Counts& c) {
  EpisodeRow r;
  r.map = map;
  r.method = method;
  r.episode = episode;
  r.result.plans = c.plans;
  r.result.changed_plans = c.changed;
  r.result.sightings = c.sightings;
  r.result.unseen_sightings = c.unseen;
  r.result.cdp_sightings = c.cdp;
  r.result.cdp_entropy_drop = c.cdp_drop;
  r.result.other_sightings = c.other;
  r.result.other_entropy_drop = c.other_drop;
  r.result.identified_step = c.identified;
  return r;
}

const std::vector<EpisodeRow> kRows{
    row("m1", "cdp", 0, {4, 1, 5, 2, 2, 0.5, 3, 0.3, 4}),
    row("m1", "cdp", 1, {6, 2, 5, 3, 1, 0.25, 4, 0.1, -1}),
    row("m1", "cdp", 2, {0, 0, 0, 0, 0, 0, 0, 0, 12}),
    row("m1", "cdp", 3, {0, 0, 0, 0, 0, 0, 0, 0, 5}),
    row("m1", "distance", 0, {3, 0, 3, 1, 0, 0, 3, 0.6, 6}),
    row("m1", "distance", 1, {1, 0, 1, 0, 0, 0, 1, 0.2, 9}),
    row("m1", "random", 0, {0, 0, 2, 2, 1, 0.125, 1, 0.0, -1}),
    row("m0", "cdp-watch", 0, {}),
};

TEST(Mechanism, RowsPoolEveryEpisodeOfAMapAndMethod) {
  const auto m = mechanism_rows(kRows);
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[0].map, "m0");  // sorted by map, then method
  EXPECT_EQ(m[1].method, "cdp");
  EXPECT_EQ(m[2].method, "distance");
  EXPECT_EQ(m[3].method, "random");

  const MechanismRow& c = m[1];
  EXPECT_EQ(c.episodes, 4);
  EXPECT_EQ(c.plans, 10);
  EXPECT_EQ(c.changed_plans, 3);
  ASSERT_TRUE(c.changed_share);
  EXPECT_DOUBLE_EQ(*c.changed_share, 0.3);
  EXPECT_DOUBLE_EQ(c.sightings_per_episode, 2.5);
  ASSERT_TRUE(c.unseen_share);
  EXPECT_DOUBLE_EQ(*c.unseen_share, 0.5);
  EXPECT_EQ(c.cdp_sightings, 3);
  ASSERT_TRUE(c.cdp_entropy_drop);
  EXPECT_DOUBLE_EQ(*c.cdp_entropy_drop, 0.25);  // (0.5 + 0.25) / 3, per sighting
  EXPECT_EQ(c.other_sightings, 7);
  ASSERT_TRUE(c.other_entropy_drop);
  EXPECT_DOUBLE_EQ(*c.other_entropy_drop, 0.4 / 7);
  EXPECT_DOUBLE_EQ(c.identified_rate, 0.75);
  ASSERT_TRUE(c.mean_identified_step && c.median_identified_step);
  EXPECT_DOUBLE_EQ(*c.mean_identified_step, 7);    // (4 + 12 + 5) / 3
  EXPECT_DOUBLE_EQ(*c.median_identified_step, 5);  // of 4, 5, 12
}

TEST(Mechanism, WhatIsNotMeasuredIsNotSet) {
  const auto m = mechanism_rows(kRows);
  const MechanismRow& d = m[2];  // distance: no CDP term, so no changed share
  EXPECT_FALSE(d.changed_share);
  EXPECT_FALSE(d.cdp_entropy_drop);  // never seen at a CDP
  ASSERT_TRUE(d.other_entropy_drop);
  EXPECT_DOUBLE_EQ(*d.other_entropy_drop, 0.2);
  ASSERT_TRUE(d.median_identified_step);
  EXPECT_DOUBLE_EQ(*d.median_identified_step, 7.5);  // an even count: the middle two's mean

  const MechanismRow& r = m[3];  // random: a belief, but no plans
  EXPECT_FALSE(r.changed_share);
  ASSERT_TRUE(r.unseen_share);
  EXPECT_DOUBLE_EQ(*r.unseen_share, 1);
  ASSERT_TRUE(r.cdp_entropy_drop);
  EXPECT_DOUBLE_EQ(*r.cdp_entropy_drop, 0.125);
  EXPECT_EQ(r.identified_rate, 0);
  EXPECT_FALSE(r.mean_identified_step);
  EXPECT_FALSE(r.median_identified_step);

  const MechanismRow& w = m[0];  // cdp-watch that never planned: nothing to share out
  EXPECT_FALSE(w.changed_share);
  EXPECT_FALSE(w.unseen_share);
  EXPECT_FALSE(w.other_entropy_drop);
}

}  // namespace
}  // namespace cdp
