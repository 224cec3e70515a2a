// One test that every hider strategy and every seeker controller must pass, on every shipped
// map: legal moves only, one seed one game, and the game ends within the step limit.

#include <gtest/gtest.h>

#include "cdp/hider/strategy.hpp"
#include "cdp/io/map_file.hpp"
#include "cdp/planning/random_exploration.hpp"

namespace cdp {
namespace {

struct Trace {
  std::vector<Action> hider, seeker;
  MatchState end;
};

std::unique_ptr<SeekerController> make_seeker(const std::string& method, std::shared_ptr<const World> w) {
  if (method == "random") return std::make_unique<RandomExploration>(std::move(w));
  throw std::invalid_argument("unknown seeker " + method);
}

Trace play(const std::shared_ptr<const World>& w, int strategy, const std::string& method, std::uint64_t seed) {
  Rng rng(seed);
  Match m = Match::random_start(w, rng);
  SimulatedHider hider(HiderStrategy(w, strategy));
  auto seeker = make_seeker(method, w);
  Trace t;
  while (!m.over()) {
    const Action ha = hider.act(m.hider_observation());
    const Action sa = seeker->act(m.seeker_observation(), rng);
    EXPECT_TRUE(w->grid().is_legal(m.state().hider.cell, ha)) << "hider, step " << m.state().step;
    EXPECT_TRUE(w->grid().is_legal(m.state().seeker.cell, sa)) << method << ", step " << m.state().step;
    t.hider.push_back(ha);
    t.seeker.push_back(sa);
    m.step(ha, sa);
  }
  t.end = m.state();
  return t;
}

class Conformance : public ::testing::TestWithParam<std::string> {};

TEST_P(Conformance, EveryStrategyAndSeekerPlaysLegalDeterministicBoundedGames) {
  for (const auto& file : list_map_files(CDP_MAPS_DIR)) {
    const auto w = World::build(load_map_file(file));
    for (int k = 0; k < static_cast<int>(w->map().hiding_spots.size()); ++k) {
      for (std::uint64_t seed : {1u, 2u, 3u}) {
        SCOPED_TRACE(file.stem().string() + " strategy " + std::to_string(k) + " seed " + std::to_string(seed));
        const Trace a = play(w, k, GetParam(), seed);
        const Trace b = play(w, k, GetParam(), seed);
        EXPECT_EQ(a.hider, b.hider);
        EXPECT_EQ(a.seeker, b.seeker);
        EXPECT_EQ(a.end.step, b.end.step);
        EXPECT_LE(a.end.step, kPaperStepLimit);
        EXPECT_NE(a.end.outcome, Outcome::Running);
        EXPECT_EQ(a.end.outcome == Outcome::Escaped, a.end.step == kPaperStepLimit);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Seekers, Conformance, ::testing::Values("random"));

}  // namespace
}  // namespace cdp
