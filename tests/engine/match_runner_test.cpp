// The match runner: one game's order of random draws and its two half-steps, which the study's
// episodes, the server's rooms and the replay all play through.

#include "cdp/play/match_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <stdexcept>

#include "cdp/io/map_file.hpp"
#include "cdp/study/episode.hpp"

namespace cdp {
namespace {

std::shared_ptr<const Environment> env_of(const std::string& name) {
  static std::map<std::string, std::shared_ptr<const Environment>> built;
  auto& env = built[name];
  if (!env)
    env = Environment::build(load_map_file(std::filesystem::path(CDP_MAPS_DIR) / (name + ".yaml")));
  return env;
}

bool same(const MatchState& a, const MatchState& b) {
  return a.hider == b.hider && a.seeker == b.seeker && a.step == b.step && a.outcome == b.outcome;
}

// The draws, in the order the runner must make them: the start from the seed's generator, then
// the seeker's choices from the same one. A runner that drew in another order, or from another
// generator, would give a logged seed another game than the one played.
TEST(MatchRunner, DrawsTheStartThenTheSeekersChoicesFromTheSeed) {
  const auto env = env_of("small-dense-room");
  for (std::uint64_t seed : {1u, 2u, 99u}) {
    SCOPED_TRACE(seed);
    MatchRunner game(*env, "random", {}, seed, 30);
    Rng rng(seed);
    Match match = Match::random_start(env->world, rng, 30, env->rules());
    auto seeker = make_seeker("random", *env->bank, *env->cdp);
    EXPECT_TRUE(same(game.match().state(), match.state()));
    while (!match.over()) {
      const SeekerDecision d = game.decide();
      EXPECT_EQ(d.action, seeker->act(match.seeker_observation(), rng));
      EXPECT_EQ(d.mode, "random");
      EXPECT_EQ(d.plan, nullptr);
      game.step(Action::Stay, d.action);
      match.step(Action::Stay, d.action);
      ASSERT_TRUE(same(game.match().state(), match.state()));
    }
    EXPECT_TRUE(game.match().over());
  }
}

TEST(MatchRunner, APlanningDecisionCarriesItsPlanAndItsTime) {
  const auto env = env_of("crossroad");
  bool planned = false;
  for (std::uint64_t seed = 1; seed < 40 && !planned; ++seed) {
    MatchRunner game(*env, "cdp", {}, seed, 40, StartRule{true, 0, false});
    while (!game.match().over() && !planned) {
      const SeekerDecision d = game.decide();
      EXPECT_GE(d.planning_ms, 0.0);
      if (d.mode == "plan") {
        ASSERT_NE(d.plan, nullptr);
        EXPECT_EQ(d.plan->action, d.action);
        EXPECT_EQ(d.plan, game.seeker().last_plan());
        planned = true;
      }
      game.step(Action::Stay, d.action);
    }
  }
  EXPECT_TRUE(planned) << "no seed of 1..39 let the cdp seeker see the hider";
}

TEST(MatchRunner, RefusesAnUnknownMethodAndAnIllegalStep) {
  const auto env = env_of("small-dense-room");
  EXPECT_THROW(MatchRunner(*env, "psychic", {}, 1, 10), std::invalid_argument);
  // A start whose hider has a blocked move (a wall or an object beside it), among the first seeds.
  bool refused = false;
  for (std::uint64_t seed = 1; seed < 50 && !refused; ++seed) {
    MatchRunner game(*env, "distance", {}, seed, 10);
    const Cell at = game.match().state().hider.cell;
    for (int a = 0; a < kActionCount && !refused; ++a) {
      if (env->world->grid().is_legal(at, static_cast<Action>(a))) continue;
      const SeekerDecision d = game.decide();
      EXPECT_THROW(game.step(static_cast<Action>(a), d.action), std::invalid_argument);
      refused = true;
    }
  }
  EXPECT_TRUE(refused) << "no start of seeds 1..49 has a blocked move";
}

// The side generator is the seed's own and apart from the game's: a simulated hider's or the
// noise's draws do not move the seeker's.
TEST(MatchRunner, TheSideGeneratorIsApartFromTheGames) {
  Rng a = MatchRunner::side_generator(7);
  Rng b = MatchRunner::side_generator(7);
  Rng game(7);
  const std::uint64_t first = a.split();
  EXPECT_EQ(first, b.split());
  EXPECT_NE(first, game.split());
  EXPECT_NE(MatchRunner::side_generator(8).split(), first);
}

}  // namespace
}  // namespace cdp
