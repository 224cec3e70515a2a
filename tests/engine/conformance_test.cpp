// One test that every hider strategy and every seeker controller must pass, on every shipped
// map: legal moves only, one seed one game, and the game ends within the step limit. The seekers
// are the study's methods (cdp, distance, random, cdp-watch), made by name as the command line
// makes them.

#include <gtest/gtest.h>

#include <map>

#include "cdp/hider/strategy.hpp"
#include "cdp/inference/environment.hpp"
#include "cdp/io/map_file.hpp"
#include "cdp/planning/seekers.hpp"

namespace cdp {
namespace {

struct Trace {
  std::vector<Action> hider, seeker;
  std::vector<std::string> modes;
  MatchState end;
};

// Each map's environment (world, policy bank, CDP map), built once for the test program.
const Environment& environment(const std::filesystem::path& file) {
  static std::map<std::filesystem::path, std::shared_ptr<const Environment>> cache;
  auto& env = cache[file];
  if (!env) env = Environment::build(load_map_file(file));
  return *env;
}

Trace play(const Environment& env, int strategy, const std::string& method, std::uint64_t seed) {
  const auto& w = env.world;
  Rng rng(seed);
  Match m = Match::random_start(w, rng);
  SimulatedHider hider(HiderStrategy(w, strategy));
  auto seeker = make_seeker(method, *env.bank, *env.cdp);
  EXPECT_EQ(seeker->name(), method);
  Trace t;
  while (!m.over()) {
    const SeekerObservation seen = m.seeker_observation();
    const Action ha = hider.act(m.hider_observation());
    const Action sa = seeker->act(seen, rng);
    EXPECT_TRUE(w->grid().is_legal(m.state().hider.cell, ha)) << "hider, step " << m.state().step;
    EXPECT_TRUE(w->grid().is_legal(m.state().seeker.cell, sa))
        << method << ", step " << m.state().step;
    // Every seeker keeps a belief over the bank, and it stays a distribution.
    const Belief* b = seeker->belief();
    EXPECT_NE(b, nullptr) << method;
    if (b) {
      EXPECT_NEAR(b->probabilities().sum(), 1.0, 1e-9) << method << ", step " << m.state().step;
      EXPECT_TRUE(b->probabilities().allFinite()) << method << ", step " << m.state().step;
    }
    // A planning seeker plans exactly on the steps it sees the hider.
    if (method != "random") {
      EXPECT_EQ(seeker->last_plan() != nullptr, seen.hider.has_value())
          << method << ", step " << m.state().step;
      if (seeker->last_plan()) {
        EXPECT_EQ(seeker->last_plan()->action, sa);
      }
    }
    t.hider.push_back(ha);
    t.seeker.push_back(sa);
    t.modes.emplace_back(seeker->last_mode());
    m.step(ha, sa);
  }
  t.end = m.state();
  return t;
}

class Conformance : public ::testing::TestWithParam<std::string> {};

TEST_P(Conformance, EveryStrategyAndSeekerPlaysLegalDeterministicBoundedGames) {
  std::map<std::string, int> modes;  // how the seeker decided, over all games
  for (const auto& file : list_map_files(CDP_MAPS_DIR)) {
    const Environment& env = environment(file);
    const auto& w = env.world;
    for (int k = 0; k < static_cast<int>(w->map().hiding_spots.size()); ++k) {
      for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
        SCOPED_TRACE(file.stem().string() + " strategy " + std::to_string(k) + " seed " +
                     std::to_string(seed));
        const Trace a = play(env, k, GetParam(), seed);
        const Trace b = play(env, k, GetParam(), seed);
        EXPECT_EQ(a.hider, b.hider);
        EXPECT_EQ(a.seeker, b.seeker);
        EXPECT_EQ(a.modes, b.modes);
        EXPECT_EQ(static_cast<int>(a.seeker.size()), a.end.step);
        EXPECT_EQ(a.end.step, b.end.step);
        EXPECT_LE(a.end.step, kPaperStepLimit);
        EXPECT_NE(a.end.outcome, Outcome::Running);
        EXPECT_EQ(a.end.outcome == Outcome::Escaped, a.end.step == kPaperStepLimit);
        for (const auto& mode : a.modes) ++modes[mode];
      }
    }
  }
  // The games went through every way the seeker decides, or they tested little.
  if (GetParam() == "random") {
    EXPECT_EQ(modes.size(), 1u);
    EXPECT_GT(modes["random"], 0);
  } else {
    EXPECT_GT(modes["plan"], 0);
    EXPECT_GT(modes["queue"], 0);
    EXPECT_GT(modes["explore"], 0);
    EXPECT_EQ(modes.size(), 3u);
  }
}

INSTANTIATE_TEST_SUITE_P(Seekers, Conformance, ::testing::ValuesIn(seeker_methods()));

// The list the suite runs over is the study's three methods.
TEST(ConformanceMethods, AreTheThreeOfTheStudy) {
  EXPECT_EQ(seeker_methods(), (std::vector<std::string>{"cdp", "distance", "random", "cdp-watch"}));
}

}  // namespace
}  // namespace cdp
