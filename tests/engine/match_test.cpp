#include "cdp/game/match.hpp"

#include <gtest/gtest.h>

#include <set>

#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::tiny_world;

const std::vector<std::string> kRoom{".....", ".....", ".....", "....."};

TEST(Match, CaughtWhenBothEndOnOneCell) {
  Match m(tiny_world(kRoom), {{0, 0}, Heading::E}, {{0, 2}, Heading::W});
  m.step(Action::E, Action::W);
  EXPECT_EQ(m.state().outcome, Outcome::Caught);
  EXPECT_EQ(m.state().step, 1);
  EXPECT_TRUE(m.over());
}

TEST(Match, CaughtWhenTheySwapCells) {
  Match m(tiny_world(kRoom), {{0, 0}, Heading::E}, {{0, 1}, Heading::W});
  m.step(Action::E, Action::W);
  EXPECT_EQ(m.state().outcome, Outcome::Caught);
  EXPECT_EQ(m.state().hider.cell, (Cell{0, 1}));
  EXPECT_EQ(m.state().seeker.cell, (Cell{0, 0}));
}

TEST(Match, CrossingDiagonalsIsNotACatch) {
  // Their paths cross at a grid corner, but they neither share a cell nor swap.
  Match m(tiny_world(kRoom), {{0, 0}, Heading::E}, {{0, 1}, Heading::W});
  m.step(Action::SE, Action::SW);
  EXPECT_EQ(m.state().outcome, Outcome::Running);
}

TEST(Match, EscapesAtTheStepLimit) {
  Match m(tiny_world(kRoom), {{0, 0}, Heading::E}, {{3, 4}, Heading::W}, 3);
  for (int i = 0; i < 3; ++i) {
    ASSERT_FALSE(m.over());
    m.step(Action::Stay, Action::Stay);
  }
  EXPECT_EQ(m.state().outcome, Outcome::Escaped);
  EXPECT_THROW(m.step(Action::Stay, Action::Stay), std::invalid_argument);
}

TEST(Match, RejectsIllegalActionsAndBadStarts) {
  const auto w = tiny_world(kRoom);
  Match m(w, {{0, 0}, Heading::E}, {{3, 4}, Heading::W});
  EXPECT_THROW(m.step(Action::N, Action::Stay), std::invalid_argument);  // off the grid
  EXPECT_THROW(m.step(Action::Stay, Action::SE), std::invalid_argument);
  EXPECT_EQ(m.state().step, 0);  // nothing was played
  EXPECT_THROW(Match(w, {{0, 0}, Heading::E}, {{0, 0}, Heading::W}), std::invalid_argument);
  EXPECT_THROW(Match(w, {{9, 9}, Heading::E}, {{0, 0}, Heading::W}), std::invalid_argument);
}

TEST(Match, EachSideObservesTheOtherOnlyInView) {
  const auto w = tiny_world({"........", "........", "...#....", "........"});
  // The seeker looks east at the hider; the hider looks east, away from the seeker.
  Match m(w, {{0, 5}, Heading::E}, {{0, 1}, Heading::E});
  EXPECT_TRUE(m.seeker_sees_hider());
  EXPECT_FALSE(m.hider_sees_seeker());
  EXPECT_EQ(m.seeker_observation().hider, (Pose{{0, 5}, Heading::E}));
  EXPECT_FALSE(m.hider_observation().seeker.has_value());
  EXPECT_EQ(m.hider_observation().self, (Pose{{0, 5}, Heading::E}));
  // The hider turns to face the seeker by moving west: now both see each other.
  m.step(Action::W, Action::Stay);
  EXPECT_TRUE(m.hider_sees_seeker());
  EXPECT_EQ(m.hider_observation().seeker, (Pose{{0, 1}, Heading::E}));
  EXPECT_EQ(m.hider_observation().step, 1);
  // Behind the wall, out of sight again.
  Match hidden(w, {{2, 5}, Heading::W}, {{2, 1}, Heading::E});
  EXPECT_FALSE(hidden.seeker_sees_hider());
  EXPECT_FALSE(hidden.hider_sees_seeker());
  EXPECT_FALSE(hidden.seeker_observation().hider.has_value());
}

TEST(Match, RandomStartsUseTheSpawnCellsAndReplayUnderASeed) {
  const auto w = tiny_world({
      "hhh.......",
      "hhh.......",
      "....##....",
      ".......sss",
      ".......sss",
  });
  std::set<std::pair<int, int>> starts;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    Rng a(seed), b(seed);
    const Match m1 = Match::random_start(w, a);
    const Match m2 = Match::random_start(w, b);
    EXPECT_EQ(m1.state().hider, m2.state().hider);
    EXPECT_EQ(m1.state().seeker, m2.state().seeker);
    EXPECT_LE(m1.state().hider.cell.row, 1);
    EXPECT_LE(m1.state().hider.cell.col, 2);
    EXPECT_GE(m1.state().seeker.cell.row, 3);
    EXPECT_GE(m1.state().seeker.cell.col, 7);
    EXPECT_FALSE(m1.seeker_sees_hider());
    EXPECT_FALSE(m1.hider_sees_seeker());
    starts.insert(
        {w->grid().index(m1.state().hider.cell), w->grid().index(m1.state().seeker.cell)});
  }
  EXPECT_GT(starts.size(), 10u);  // the seed matters
}

}  // namespace
}  // namespace cdp
