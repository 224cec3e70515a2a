// The three seekers of the study (IV.C): `cdp`, `distance` and `random`. The planning seekers
// plan when they see the hider, play the plan's queue for up to D-1 steps out of sight, then
// explore towards the most likely strategy's spot (IV.B); every seeker keeps the belief of Eq. 3,
// updated on the steps with a sighting.

#include "cdp/planning/seekers.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "cdp/inference/environment.hpp"
#include "cdp/io/map_file.hpp"
#include "cdp/study/episode.hpp"
#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::tiny_world;

// An open room with three spots: west (3,0), east (3,13), north-east corner (0,13).
const std::vector<std::string> kRoom{
    "..............", "..............", "..............", "..............",
    "..............", "..............", "..............",
};

std::shared_ptr<const Environment> room_env(const std::vector<testing::TinySpot>& spots) {
  PolicyBankConfig c;
  c.rollouts_per_strategy = 40;
  c.rollout_steps = 40;
  auto env = std::make_shared<Environment>();
  env->world = tiny_world(kRoom, spots);
  env->bank = std::make_shared<const PolicyBank>(env->world, c);
  env->cdp = std::make_shared<const CdpMap>(*env->bank);
  return env;
}

const Environment& shared_room() {
  static const auto env = room_env({{"west", 3, 0}, {"east", 3, 13}, {"corner", 0, 13}});
  return *env;
}

// The same room with both spots in the east corners. A seeker at (3,0) facing east sees a hider
// at (3,7) facing east, and cannot catch it within 5 steps whatever its strategy: the hider
// walks away from it, and reaches either spot only after 6 steps.
const Environment& east_room() {
  static const auto env = room_env({{"north-east", 0, 13}, {"south-east", 6, 13}});
  return *env;
}
const Pose kEastSeeker{{3, 0}, Heading::E};
const Pose kEastHider{{3, 7}, Heading::E};

TEST(Seekers, MadeByName) {
  const Environment& env = shared_room();
  EXPECT_EQ(seeker_methods(), (std::vector<std::string>{"cdp", "distance", "random", "cdp-watch"}));
  for (const std::string& m : seeker_methods()) {
    const auto s = make_seeker(m, *env.bank, *env.cdp);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->name(), m);
    ASSERT_NE(s->belief(), nullptr);
    EXPECT_EQ(s->belief()->size(), env.bank->size());
    EXPECT_EQ(s->last_plan(), nullptr);  // nothing planned yet
  }
  // The method name picks the planner's objective, whatever the config says.
  SeekerConfig c;
  c.rhp.influence = false;
  EXPECT_EQ(make_seeker("cdp", *env.bank, *env.cdp, c)->name(), "cdp");
  c.rhp.influence = true;
  EXPECT_EQ(make_seeker("distance", *env.bank, *env.cdp, c)->name(), "distance");
}

TEST(Seekers, AnUnknownMethodIsRejectedWithTheChoices) {
  const Environment& env = shared_room();
  for (const std::string bad : {"CDP", "", "tree", "random ", "baseline1"}) {
    try {
      make_seeker(bad, *env.bank, *env.cdp);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("'" + bad + "'"), std::string::npos) << what;
      EXPECT_NE(what.find("cdp, distance, random, cdp-watch"), std::string::npos) << what;
    }
  }
}

// A planning seeker driven by hand-made observations, its own pose following its actions.
struct Drive {
  const World& w;
  SeekerController& seeker;
  Pose self;
  int step = 0;
  Rng rng{1};
  Action act(std::optional<Pose> hider) {
    const Action a = seeker.act({self, hider, step}, rng);
    EXPECT_TRUE(w.grid().is_legal(self.cell, a)) << "step " << step;
    self = Grid::apply(self, a);
    ++step;
    return a;
  }
};

TEST(Seekers, PlanThenQueueThenExplore) {
  const Environment& env = east_room();
  const World& w = *env.world;
  for (const char* method : {"cdp", "distance"}) {
    for (int D : {1, 2, 3, 5}) {
      SCOPED_TRACE(std::string(method) + " D " + std::to_string(D));
      SeekerConfig cfg;
      cfg.rhp.horizon = D;
      const auto seeker = make_seeker(method, *env.bank, *env.cdp, cfg);
      Drive drive{w, *seeker, kEastSeeker};
      const Pose hider = kEastHider;
      ASSERT_TRUE(w.sees(drive.self, hider.cell));
      const Action first = drive.act(hider);
      EXPECT_EQ(seeker->last_mode(), "plan");
      ASSERT_NE(seeker->last_plan(), nullptr);
      const Plan plan = *seeker->last_plan();  // a copy: the next act() may replace it
      EXPECT_EQ(first, plan.action);
      ASSERT_EQ(static_cast<int>(plan.queue.size()), D - 1);
      EXPECT_EQ(plan.strategies[static_cast<std::size_t>(plan.strategy)].parts.caught, false);
      // Out of sight: the queued actions, one a step, for D-1 steps.
      for (int k = 0; k < D - 1; ++k) {
        const Action a = drive.act(std::nullopt);
        EXPECT_EQ(seeker->last_mode(), "queue") << "step " << k + 1;
        EXPECT_EQ(seeker->last_plan(), nullptr);
        EXPECT_EQ(a, plan.queue[static_cast<std::size_t>(k)]) << "step " << k + 1;
      }
      // Then: towards the spot of the most likely strategy.
      for (int k = 0; k < 4; ++k) {
        const Cell at = drive.self.cell;
        const int best = seeker->belief()->most_likely();
        const Action a = drive.act(std::nullopt);
        EXPECT_EQ(seeker->last_mode(), "explore");
        EXPECT_EQ(seeker->last_plan(), nullptr);
        EXPECT_EQ(a, w.step_towards(at, env.bank->strategy(best).spot().cell));
      }
      // A new sighting plans again.
      drive.act(hider);
      EXPECT_EQ(seeker->last_mode(), "plan");
      EXPECT_NE(seeker->last_plan(), nullptr);
    }
  }
}

TEST(Seekers, ASightingInTheMiddleOfTheQueueReplans) {
  const Environment& env = east_room();
  const World& w = *env.world;
  SeekerConfig cfg;
  cfg.rhp.horizon = 5;
  const auto seeker = make_seeker("cdp", *env.bank, *env.cdp, cfg);
  Drive drive{w, *seeker, kEastSeeker};
  drive.act(kEastHider);
  drive.act(std::nullopt);
  EXPECT_EQ(seeker->last_mode(), "queue");
  drive.act(Pose{{3, 9}, Heading::E});
  EXPECT_EQ(seeker->last_mode(), "plan");
  // The queue is the new plan's: four more queued steps.
  const Plan plan = *seeker->last_plan();
  ASSERT_EQ(plan.queue.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(drive.act(std::nullopt), plan.queue[static_cast<std::size_t>(k)]);
    EXPECT_EQ(seeker->last_mode(), "queue");
  }
  drive.act(std::nullopt);
  EXPECT_EQ(seeker->last_mode(), "explore");
}

TEST(Seekers, WithoutASightingTheSeekerExploresFromTheStart) {
  const Environment& env = shared_room();
  const World& w = *env.world;
  const auto seeker = make_seeker("cdp", *env.bank, *env.cdp);
  Drive drive{w, *seeker, {{6, 6}, Heading::N}};
  // Uniform belief: the first strategy (west) is the most likely of equals.
  const Action a = drive.act(std::nullopt);
  EXPECT_EQ(seeker->last_mode(), "explore");
  EXPECT_EQ(a, w.step_towards({6, 6}, {3, 0}));
}

TEST(Seekers, ASpotReachedEmptyIsSetAsideForTheNextMostLikely) {
  const Environment& env = shared_room();
  const World& w = *env.world;
  const auto seeker = make_seeker("cdp", *env.bank, *env.cdp);
  Drive drive{w, *seeker, {{3, 3}, Heading::E}};
  // Walk to the west spot (the nearest of equally likely ones) without seeing anyone.
  for (int k = 0; k < 3; ++k) drive.act(std::nullopt);
  ASSERT_EQ(drive.self.cell, (Cell{3, 0}));
  // There, empty: on to the nearest other of equal belief. East and the corner are both 13
  // steps away; the tie goes to the first in the map's order, east.
  ASSERT_EQ(w.distance({3, 0}, {3, 13}), w.distance({3, 0}, {0, 13}));
  const Action a = drive.act(std::nullopt);
  EXPECT_EQ(seeker->last_mode(), "explore");
  EXPECT_EQ(a, w.step_towards({3, 0}, {3, 13}));
  // Walk on east and then, east empty too, to the corner.
  while (drive.self.cell != Cell{3, 13}) {
    ASSERT_LT(drive.step, 40);
    drive.act(std::nullopt);
  }
  EXPECT_EQ(drive.act(std::nullopt), w.step_towards({3, 13}, {0, 13}));
  while (drive.self.cell != Cell{0, 13}) {
    ASSERT_LT(drive.step, 60);
    drive.act(std::nullopt);
  }
  // All three tried: it starts over with the nearest, east.
  EXPECT_EQ(drive.act(std::nullopt), w.step_towards({0, 13}, {3, 13}));
}

TEST(Seekers, TheBeliefUpdatesOnlyOnStepsWithASighting) {
  const Environment& env = shared_room();
  const World& w = *env.world;
  for (const std::string& method : seeker_methods()) {
    for (Likelihood likelihood : {Likelihood::StateVisitation, Likelihood::Action}) {
      SCOPED_TRACE(method + " " + std::string(likelihood_name(likelihood)));
      SeekerConfig cfg;
      cfg.belief.likelihood = likelihood;
      const auto seeker = make_seeker(method, *env.bank, *env.cdp, cfg);
      Belief expected(env.bank->size(), cfg.belief);
      Drive drive{w, *seeker, {{6, 1}, Heading::N}};
      // Seen, seen, seen (walking west along row 0), unseen twice, seen again.
      const std::vector<std::optional<Pose>> sightings{Pose{{0, 9}, Heading::W},
                                                       Pose{{0, 8}, Heading::W},
                                                       Pose{{0, 7}, Heading::W},
                                                       std::nullopt,
                                                       std::nullopt,
                                                       Pose{{0, 5}, Heading::W},
                                                       Pose{{0, 4}, Heading::W}};
      std::optional<Pose> previous;
      for (const auto& seen : sightings) {
        const Eigen::VectorXd before = seeker->belief()->probabilities();
        drive.act(seen);
        expected.step(*env.bank, seen, previous);
        previous = seen;
        if (!seen) {
          EXPECT_EQ(seeker->belief()->probabilities(), before) << "step " << drive.step;
        } else {
          EXPECT_NE(seeker->belief()->probabilities(), before) << "step " << drive.step;
        }
        EXPECT_EQ(seeker->belief()->probabilities(), expected.probabilities())
            << "step " << drive.step;
      }
      // Walking west all the way: the west strategy is the most likely.
      EXPECT_EQ(seeker->belief()->most_likely(), 0);
    }
  }
}

TEST(Seekers, ThePlanUsesTheBeliefAfterThisStepsUpdate) {
  const Environment& env = shared_room();
  const World& w = *env.world;
  SeekerConfig cfg;
  cfg.rhp.horizon = 3;
  const auto seeker = make_seeker("cdp", *env.bank, *env.cdp, cfg);
  Drive drive{w, *seeker, {{6, 1}, Heading::N}};
  const Pose hider{{0, 6}, Heading::W};
  drive.act(hider);
  Belief b(env.bank->size(), cfg.belief);
  b.step(*env.bank, hider, std::nullopt);
  RhpConfig rc = cfg.rhp;
  rc.influence = true;
  const Plan expected = RhpPlanner(*env.bank, *env.cdp, rc)
                            .search_merged({{6, 1}, Heading::N}, hider, b.probabilities());
  ASSERT_NE(seeker->last_plan(), nullptr);
  EXPECT_EQ(seeker->last_plan()->action, expected.action);
  EXPECT_EQ(seeker->last_plan()->strategy, expected.strategy);
  EXPECT_DOUBLE_EQ(seeker->last_plan()->cost, expected.cost);
  EXPECT_EQ(seeker->last_plan()->queue, expected.queue);
}

TEST(Seekers, TheTreeSearchSeekerPlaysTheSameGame) {
  const Environment& env = shared_room();
  for (const char* method : {"cdp", "distance"}) {
    for (int strategy = 0; strategy < env.bank->size(); ++strategy) {
      const auto play = [&](SearchKind kind) {
        SeekerConfig cfg;
        cfg.search = kind;
        cfg.rhp.horizon = 3;
        Rng rng(static_cast<std::uint64_t>(strategy) + 1);
        Match m = Match::random_start(env.world, rng);
        SimulatedHider hider(env.bank->strategy(strategy));
        const auto seeker = make_seeker(method, *env.bank, *env.cdp, cfg);
        std::vector<Action> actions;
        while (!m.over()) {
          const Action ha = hider.act(m.hider_observation());
          actions.push_back(seeker->act(m.seeker_observation(), rng));
          m.step(ha, actions.back());
        }
        return actions;
      };
      EXPECT_EQ(play(SearchKind::Tree), play(SearchKind::Merged))
          << method << " strategy " << strategy;
    }
  }
}

TEST(Seekers, TheRandomSeekerKeepsABeliefButMovesLikeRandomExploration) {
  const Environment& env = shared_room();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng start(seed);
    Match m = Match::random_start(env.world, start);
    SimulatedHider hider(env.bank->strategy(static_cast<int>(seed % 3)));
    const auto seeker = make_seeker("random", *env.bank, *env.cdp);
    RandomExploration twin(env.world);
    Belief expected(env.bank->size());
    Rng rng_a(seed * 100), rng_b(seed * 100);
    std::optional<Pose> previous;
    int sightings = 0;
    while (!m.over()) {
      const SeekerObservation obs = m.seeker_observation();
      const Action a = seeker->act(obs, rng_a);
      ASSERT_EQ(a, twin.act(obs, rng_b)) << "step " << obs.step;
      EXPECT_EQ(seeker->last_mode(), "random");
      EXPECT_EQ(seeker->last_plan(), nullptr);
      expected.step(*env.bank, obs.hider, previous);
      previous = obs.hider;
      sightings += obs.hider.has_value();
      EXPECT_EQ(seeker->belief()->probabilities(), expected.probabilities()) << "step " << obs.step;
      m.step(hider.act(m.hider_observation()), a);
    }
    // The rngs were drawn alike, to the end.
    EXPECT_EQ(rng_a.split(), rng_b.split());
    if (sightings == 0) {
      EXPECT_EQ(seeker->belief()->probabilities(),
                Eigen::VectorXd::Constant(env.bank->size(), 1.0 / env.bank->size()));
    }
  }
}

// A comb: five dead ends hang off one corridor, a spot at the bottom of each, so that a seeker
// sees into one only from its top. A seeker that arrives at a spot before the hider finds it
// empty and goes on; only one that starts its tour again once every spot is tried comes back
// for it. Every exploring seeker keeps searching: whenever it explores it is on its way, reaches
// a spot within the longest way from any cell to a spot (or sees the hider first), from the
// first step to the last, and some games come back to a spot without a sighting in between.
TEST(Seekers, AfterItsTourTheSeekerSearchesAgain) {
  const std::vector<std::string> maze{
      "#####################",  //
      "#...................#",  //
      "#.###.###.###.###.###",  //
      "#.###.###.###.###.###",  //
      "#.###.###.###.###.###",  //
      "#.###.###.###.###.###",  //
      "#.###.###.###.###.###",  //
      "#####################",
  };
  PolicyBankConfig c;
  c.rollouts_per_strategy = 60;
  auto env = std::make_shared<Environment>();
  env->world = tiny_world(maze, {{"tooth-1", 6, 1},
                                 {"tooth-2", 6, 5},
                                 {"tooth-3", 6, 9},
                                 {"tooth-4", 6, 13},
                                 {"tooth-5", 6, 17}});
  env->bank = std::make_shared<const PolicyBank>(env->world, c);
  env->cdp = std::make_shared<const CdpMap>(*env->bank);
  const World& w = *env->world;
  std::vector<Cell> spots;
  for (const HidingSpot& spot : w.map().hiding_spots) spots.push_back(spot.cell);
  int leg = 0;  // the longest way from any cell to a spot: no leg of a tour is longer
  for (const Cell& a : w.nodes()) {
    for (const Cell& b : spots) leg = std::max(leg, w.distance(a, b));
  }
  int revisits = 0, games = 0, caught = 0;
  for (const std::string method : {"cdp", "distance"}) {
    for (int strategy = 0; strategy < env->bank->size(); ++strategy) {
      for (std::uint64_t seed = 1; seed <= 30; ++seed) {
        SCOPED_TRACE(method + " strategy " + std::to_string(strategy) + " seed " +
                     std::to_string(seed));
        // Per spot, the step of its last visit; a revisit counts when the seeker has not seen
        // the hider since (a sighting sets the tour aside as well).
        std::vector<int> visited_at(spots.size(), -1);
        int last_sighting = -1, revisited = 0;
        Cell last{-1, -1};
        int exploring_since = -1;  // the step it began exploring without reaching a spot
        const auto observe = [&](const Match& m, const SimulatedHider&,
                                 const SeekerController& seeker) {
          const int step = m.state().step;
          const Cell at = m.state().seeker.cell;
          if (w.sees(m.state().seeker, m.state().hider.cell)) last_sighting = step;
          const bool exploring = step > 0 && seeker.last_mode() == "explore";
          // An exploring seeker is always on its way somewhere: it never stands still.
          EXPECT_FALSE(exploring && at == last)
              << "stood on (" << at.row << "," << at.col << ") exploring at step " << step;
          bool on_spot = false;
          for (std::size_t k = 0; k < spots.size(); ++k) {
            if (at != spots[k]) continue;
            on_spot = true;
            if (at != last && visited_at[k] >= 0 && last_sighting < visited_at[k]) ++revisited;
            if (at != last) visited_at[k] = step;
          }
          last = at;
          if (!exploring || on_spot) {
            exploring_since = -1;
          } else if (exploring_since < 0) {
            exploring_since = step;
          }
          EXPECT_TRUE(exploring_since < 0 || step - exploring_since <= leg)
              << "explored from step " << exploring_since << " to " << step
              << " without reaching a spot";
        };
        const EpisodeResult r =
            run_episode(*env, method, strategy, seed, SeekerConfig{}, study_design(600), observe);
        caught += r.caught ? 1 : 0;
        revisits += revisited > 0 ? 1 : 0;
        ++games;
      }
    }
  }
  EXPECT_GT(revisits, 0) << "no game needed a second tour, so the test does not test it";
  EXPECT_EQ(games, 2 * 5 * 30);
  // All but two: strategy 4, seed 14, under both methods, where the hider starts at its spot in a
  // pose the bank's rollouts never reached and the seeker, seeing it, waits for it to come
  // (docs/results.md, "A seeker that waits"). That is planning, not the search.
  EXPECT_GE(caught, games - 2);
}

}  // namespace
}  // namespace cdp
