// One episode of the study on a shipped map: the mechanism's counts hold together.

#include "cdp/study/episode.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "cdp/io/map_file.hpp"

namespace cdp {
namespace {

const Environment& small_room() {
  static const std::shared_ptr<const Environment> env = [] {
    PolicyBankConfig bank;
    bank.rollouts_per_strategy = 40;  // enough for a belief, and quick
    return Environment::build(
        load_map_file(std::filesystem::path(CDP_MAPS_DIR) / "small-dense-room.yaml"), bank);
  }();
  return *env;
}

// Sums of a method's episodes over a few strategies and seeds.
EpisodeResult play(const std::string& method) {
  EpisodeResult sum;
  for (int strategy = 0; strategy < 3; ++strategy) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      const EpisodeResult r =
          run_episode(small_room(), method, strategy, seed, {}, study_design(60));
      SCOPED_TRACE(method + " strategy " + std::to_string(strategy) + " seed " +
                   std::to_string(seed));
      EXPECT_GE(r.changed_plans, 0);
      EXPECT_LE(r.changed_plans, r.plans);
      EXPECT_LE(r.unseen_sightings, r.sightings);
      EXPECT_EQ(r.cdp_sightings + r.other_sightings, r.sightings);
      if (r.cdp_sightings == 0) {
        EXPECT_EQ(r.cdp_entropy_drop, 0);
      }
      sum.plans += r.plans;
      sum.changed_plans += r.changed_plans;
      sum.sightings += r.sightings;
      sum.cdp_sightings += r.cdp_sightings;
    }
  }
  return sum;
}

TEST(Episode, CdpPlansAreComparedWithBaselineTwo) {
  const EpisodeResult cdp = play("cdp");
  EXPECT_GT(cdp.plans, 0);
  EXPECT_EQ(cdp.plans, cdp.sightings);  // a planning seeker plans on every sighting
}

TEST(Episode, BaselineTwoChangesNothing) {
  const EpisodeResult distance = play("distance");
  EXPECT_GT(distance.plans, 0);
  EXPECT_EQ(distance.changed_plans, 0);
}

TEST(Episode, TheRandomSeekerCountsSightingsWithoutPlans) {
  const EpisodeResult random = play("random");
  EXPECT_EQ(random.plans, 0);
  EXPECT_EQ(random.changed_plans, 0);
}

TEST(Episode, OnlyTheCdpTermsArePlannedAgainstBaselineTwo) {
  EXPECT_TRUE(plans_with_cdp_term("cdp"));
  EXPECT_TRUE(plans_with_cdp_term("cdp-watch"));
  EXPECT_FALSE(plans_with_cdp_term("distance"));
  EXPECT_FALSE(plans_with_cdp_term("random"));
  EXPECT_FALSE(plans_with_cdp_term("no-such-method"));
}

}  // namespace
}  // namespace cdp
