// The mechanism of the cdp-watch seeker (RhpConfig::watch; docs/method.md, "cdp-watch") in
// situations on a tiny T-junction where the right move is plain and Baseline 2 (the distance
// seeker) moves otherwise: letting the hider walk up to the Critical Decision Point instead of
// showing itself, and, once the belief is sure, waiting on the hider's way instead of walking
// at it. The paper's rules (unlimited range, a catch on one cell, evasion on the way only).

#include <gtest/gtest.h>

#include "cdp/inference/environment.hpp"
#include "cdp/planning/rhp_planner.hpp"
#include "tiny_map.hpp"

namespace cdp {
namespace {

// A corridor (row 0) with a spot at each end, and a stem (column 5) up to it from the south:
// walking up the stem both strategies move north, and at its top they part (the CDPs are the
// corridor's cells, where the two ways run apart; theta = 2 for two strategies).
const std::vector<std::string> kTee{
    "...........", "#####.#####", "#####.#####", "#####.#####", "#####.#####",
    "#####.#####", "#####.#####", "#####.#####", "#####.#####", "#####.#####",
};

std::shared_ptr<const Environment> tee() {
  PolicyBankConfig c;
  c.rules = paper_rules();
  c.rollouts_per_strategy = 60;
  c.rollout_steps = 40;
  auto env = std::make_shared<Environment>();
  env->world = testing::tiny_world(kTee, {{"west", 0, 0}, {"east", 0, 10}}, 90, kUnlimitedRange);
  env->bank = std::make_shared<const PolicyBank>(env->world, c);
  env->cdp = std::make_shared<const CdpMap>(*env->bank, 2);
  return env;
}

Plan plan(const Environment& env, const std::string& method, const Pose& seeker, const Pose& hider,
          double west) {
  RhpConfig c;
  c.influence = method != "distance";
  c.watch = method == "cdp-watch";
  // One nat weighs as one step, so that the situations show each term at work; the study's
  // lambda3 (16) lets the entropy outweigh both (docs/method.md).
  c.lambda_watch = 1;
  Eigen::VectorXd belief(2);
  belief << west, 1 - west;
  return RhpPlanner(*env.bank, *env.cdp, c).search_merged(seeker, hider, belief);
}

TEST(WatchSeeker, TheCdpsAreTheCorridorAtTheTopOfTheStem) {
  const auto env = tee();
  for (int node : env->cdp->critical_nodes()) EXPECT_EQ(env->world->cell_of(node).row, 0);
  EXPECT_TRUE(env->cdp->critical(env->world->node_of({0, 5})));
  EXPECT_FALSE(env->cdp->critical(env->world->node_of({3, 5})));
}

// The seeker stands at the top of the stem, looking down it at the hider, which faces the stem's
// wall and does not see it; its next move turns it north, up the stem. Baseline 2 walks
// down at it: the hider sees it coming and turns back, away from the CDP. The CDP seekers step
// back out of the stem, so the hider walks on to the corridor, where its next move tells its
// strategy (IV.D: "exited it to observe the hider at the Critical Decision Point").
TEST(WatchSeeker, StepsOutOfTheStemSoTheHiderWalksUpToTheCdp) {
  const auto env = tee();
  const World& w = *env->world;
  const Pose seeker{{1, 5}, Heading::S}, hider{{7, 5}, Heading::E};
  ASSERT_TRUE(w.sees(seeker, hider.cell));
  ASSERT_FALSE(w.sees(hider, seeker.cell));
  const Plan b2 = plan(*env, "distance", seeker, hider, 0.5);
  EXPECT_EQ(b2.action, Action::S);
  // Its predicted hider meets the seeker in the stem and turns back south.
  const StrategyPlan& sp = b2.strategies[static_cast<std::size_t>(b2.strategy)];
  EXPECT_GT(sp.hider.back().cell.row, 3);
  for (const std::string method : {"cdp", "cdp-watch"}) {
    const Plan p = plan(*env, method, seeker, hider, 0.5);
    EXPECT_EQ(p.action, Action::N) << method;
    const StrategyPlan& chosen = p.strategies[static_cast<std::size_t>(p.strategy)];
    EXPECT_LT(chosen.hider.back().cell.row, sp.hider.back().cell.row) << method;  // nearer the CDP
  }
}

// The belief is sure (0.97 west, above the threshold). The seeker is at the top of the stem, the
// hider three cells below, walking up and seeing it. Baseline 2 walks down at the hider, which
// evades back south; cdp-watch intercepts: it stays on the one cell the hider's way to the west
// spot must pass.
TEST(WatchSeeker, WaitsOnTheWayOnceTheBeliefIsSure) {
  const auto env = tee();
  const World& w = *env->world;
  const Pose seeker{{0, 5}, Heading::S}, hider{{3, 5}, Heading::N};
  ASSERT_TRUE(w.sees(hider, seeker.cell));
  const Plan b2 = plan(*env, "distance", seeker, hider, 0.97);
  EXPECT_EQ(b2.action, Action::S);
  const Plan watch = plan(*env, "cdp-watch", seeker, hider, 0.97);
  EXPECT_EQ(watch.strategy, 0);
  EXPECT_EQ(watch.action, Action::Stay);
  EXPECT_TRUE(watch.strategies[0].parts.intercept);
  // Below the threshold it does not intercept.
  const Plan unsure = plan(*env, "cdp-watch", seeker, hider, 0.6);
  for (const StrategyPlan& sp : unsure.strategies) EXPECT_FALSE(sp.parts.intercept);
}

}  // namespace
}  // namespace cdp
