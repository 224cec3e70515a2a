#include "cdp/world/world.hpp"

#include <gtest/gtest.h>

#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::tiny_world;

TEST(World, NodesAreThePlayableCellsInRowMajorOrder) {
  const auto w = tiny_world({"..#", ".T.", "..."});
  EXPECT_EQ(w->node_count(), 7);
  EXPECT_EQ(w->cell_of(0), (Cell{0, 0}));
  EXPECT_EQ(w->node_of({0, 2}), -1);  // wall
  EXPECT_EQ(w->node_of({1, 1}), -1);  // table
  EXPECT_EQ(w->node_of({5, 5}), -1);  // off the grid
  for (int n = 0; n < w->node_count(); ++n) EXPECT_EQ(w->node_of(w->cell_of(n)), n);
}

TEST(World, FloorCutOffFromTheHidingSpotsIsNotPlayable) {
  // The pocket at the right is sealed by walls, including a diagonal gap.
  const auto w = tiny_world({"...#.", "....#", "....."}, {{"spot", 0, 0}});
  EXPECT_FALSE(w->playable({0, 4}));
  EXPECT_TRUE(w->playable({2, 4}));
  EXPECT_EQ(w->node_count(), 12);
}

TEST(World, SpawnDefaultsToEveryPlayableCell) {
  const auto w = tiny_world({"...", "..."});
  EXPECT_EQ(w->hider_spawn().size(), 6u);
  EXPECT_EQ(w->seeker_spawn().size(), 6u);
  const auto marked = tiny_world({"hh.", "..s"});
  EXPECT_EQ(marked->hider_spawn(), (std::vector<Cell>{{0, 0}, {0, 1}}));
  EXPECT_EQ(marked->seeker_spawn(), (std::vector<Cell>{{1, 2}}));
}

}  // namespace
}  // namespace cdp
