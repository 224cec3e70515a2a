#include "cdp/world/grid.hpp"

#include <gtest/gtest.h>

#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::tiny_world;

TEST(Grid, MovesGoToTheEightNeighboursAndFaceTheMove) {
  const auto w = tiny_world({".....", ".....", "....."});
  const Pose start{{1, 2}, Heading::W};
  EXPECT_EQ(Grid::apply(start, Action::N), (Pose{{0, 2}, Heading::N}));
  EXPECT_EQ(Grid::apply(start, Action::SE), (Pose{{2, 3}, Heading::SE}));
  EXPECT_EQ(Grid::apply(start, Action::NW), (Pose{{0, 1}, Heading::NW}));
  // Stay keeps the heading.
  EXPECT_EQ(Grid::apply(start, Action::Stay), start);
  EXPECT_EQ(w->grid().legal_actions({1, 2}).size(), 9u);
}

TEST(Grid, NoMoveOntoWallsObjectsOrOffTheGrid) {
  const auto w = tiny_world({"..#", ".T.", "..."});
  const Grid& g = w->grid();
  EXPECT_FALSE(g.is_legal({0, 1}, Action::E));  // wall
  EXPECT_FALSE(g.is_legal({1, 0}, Action::E));  // table
  EXPECT_FALSE(g.is_legal({0, 0}, Action::N));  // off the grid
  EXPECT_FALSE(g.is_legal({0, 0}, Action::W));
  EXPECT_TRUE(g.is_legal({0, 0}, Action::S));
  EXPECT_TRUE(g.is_legal({0, 0}, Action::Stay));
}

TEST(Grid, DiagonalMovesDoNotCutABlockedCorner) {
  // From (1,1) going NE passes (0,1) and (1,2); one blocked is enough to forbid it.
  const auto w = tiny_world({"..#", "...", "..."});
  const Grid& g = w->grid();
  EXPECT_FALSE(g.is_legal({1, 1}, Action::NE));
  EXPECT_TRUE(g.is_legal({1, 1}, Action::NW));
  EXPECT_TRUE(g.is_legal({1, 1}, Action::SE));
  const auto w2 = tiny_world({"...", ".T.", "..."});
  EXPECT_FALSE(w2->grid().is_legal({0, 0}, Action::SE));  // would pass through the table's corner
  EXPECT_FALSE(w2->grid().is_legal({0, 1}, Action::SE));  // passes the table at (1,1)
  EXPECT_FALSE(w2->grid().is_legal({0, 1}, Action::S));
  EXPECT_TRUE(w2->grid().is_legal({0, 1}, Action::E));
}

TEST(Grid, FourConnectivityAllowsOnlyOrthogonalMoves) {
  const auto w = tiny_world({"...", "...", "..."}, {}, 90, 8, 4);
  const Grid& g = w->grid();
  EXPECT_EQ(g.connectivity(), Connectivity::Four);
  EXPECT_TRUE(g.is_legal({1, 1}, Action::N));
  EXPECT_FALSE(g.is_legal({1, 1}, Action::NE));
  EXPECT_FALSE(g.is_legal({1, 1}, Action::SW));
  EXPECT_EQ(g.legal_actions({1, 1}).size(), 5u);
}

TEST(Grid, ObjectsAreNamedAndListed) {
  const auto w = tiny_world({"TT.", "..B", "..B"});
  const Grid& g = w->grid();
  EXPECT_EQ(g.object_at({0, 1}), "table");
  EXPECT_EQ(g.object_at({2, 2}), "box");
  EXPECT_FALSE(g.object_at({1, 1}).has_value());
  EXPECT_EQ(g.object_cells("box"), (std::vector<Cell>{{1, 2}, {2, 2}}));
  EXPECT_EQ(g.kind({0, 0}), CellKind::Object);
  EXPECT_TRUE(g.blocked({0, 0}));
  EXPECT_TRUE(g.blocked({-1, 0}));
}

TEST(Grid, ActionNamesRoundTrip) {
  for (Action a : kAllActions) EXPECT_EQ(parse_action(action_name(a)), a);
  EXPECT_FALSE(parse_action("jump").has_value());
  for (int h = 0; h < kHeadingCount; ++h) {
    EXPECT_EQ(action_heading(move_towards(static_cast<Heading>(h))), static_cast<Heading>(h));
  }
}

}  // namespace
}  // namespace cdp
