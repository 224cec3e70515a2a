#include "cdp/world/distances.hpp"

#include <gtest/gtest.h>

#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::tiny_world;

TEST(Distances, DiagonalStepsCostOne) {
  const auto w = tiny_world({".....", ".....", ".....", "....."});
  EXPECT_EQ(w->distance({0, 0}, {0, 0}), 0);
  EXPECT_EQ(w->distance({0, 0}, {3, 3}), 3);  // Chebyshev on open floor
  EXPECT_EQ(w->distance({0, 0}, {1, 4}), 4);
  EXPECT_EQ(w->distance({3, 0}, {0, 2}), 3);
}

TEST(Distances, PathsGoAroundWallsAndAreSymmetric) {
  const auto w = tiny_world({
      ".#...",
      ".#.#.",
      ".#.#.",
      "...#.",
  });
  // (0,0) to (0,2): down the left column, under the wall, up the middle; no diagonal shortcut
  // at the wall's foot, since that would cut its corner.
  EXPECT_EQ(w->distance({0, 0}, {0, 2}), 8);
  EXPECT_EQ(w->distance({0, 2}, {0, 0}), 8);
  // On to the right column over the top of the right wall, and down.
  EXPECT_EQ(w->distance({0, 0}, {3, 4}), 13);
  for (const Cell& a : w->nodes()) {
    for (const Cell& b : w->nodes()) ASSERT_EQ(w->distance(a, b), w->distance(b, a));
  }
}

TEST(Distances, CornerRuleLengthensPaths) {
  // A diagonal past a box corner is forbidden: the box at (0,1) turns one diagonal step from
  // (0,0) to (1,1) into two orthogonal ones, and (0,2) can only be entered from below.
  const auto w = tiny_world({".B.", "...", "..."});
  EXPECT_EQ(w->distance({0, 0}, {1, 1}), 2);
  EXPECT_EQ(w->distance({1, 0}, {0, 2}), 3);  // (1,0) -> (1,1) -> (1,2) -> (0,2)
}

TEST(Distances, FourConnectivityIsManhattanOnOpenFloor) {
  const auto w = tiny_world({"....", "....", "...."}, {}, 90, 8, 4);
  EXPECT_EQ(w->distance({0, 0}, {2, 3}), 5);
}

TEST(Distances, StepTowardsFollowsAShortestPath) {
  const auto w = tiny_world({
      "......",
      ".####.",
      "......",
  });
  Cell at{2, 0};
  const Cell goal{0, 5};
  int steps = 0;
  while (at != goal) {
    const Action a = w->step_towards(at, goal);
    ASSERT_TRUE(w->grid().is_legal(at, a));
    const Cell next = Grid::apply({at, Heading::E}, a).cell;
    ASSERT_EQ(w->distance(next, goal), w->distance(at, goal) - 1);
    at = next;
    ++steps;
  }
  EXPECT_EQ(steps, w->distance({2, 0}, goal));
  EXPECT_EQ(w->step_towards(goal, goal), Action::Stay);
}

}  // namespace
}  // namespace cdp
