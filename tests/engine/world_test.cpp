#include "cdp/world/world.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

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

// A large map whose cells lie farther apart than its 16-bit distances count is refused with
// the distance and what to do: a corridor of 33 000 cells.
TEST(World, PathsLongerThanDistancesCountAreRefused) {
  const std::vector<std::string> rows{std::string(33'000, '.')};
  try {
    tiny_world(rows);
    FAIL() << "a 33 000-step corridor was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("has a cell 32999 steps from its first one, more than half (32767) of the "
                        "65534 steps distances count to"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("larger cells"), std::string::npos) << what;
  }
  // 30 000 cells pass.
  EXPECT_EQ(tiny_world({std::string(30'000, '.')})->node_count(), 30'000);
}

// A view range with no end on a large map would fill the memory with visibility windows: it is
// refused before, naming the range, the cells and the memory.
TEST(World, AnUnlimitedViewOverAVeryLargeMapIsRefused) {
  const std::vector<std::string> rows(400, std::string(400, '.'));
  try {
    tiny_world(rows, {}, 90, 1e6);
    FAIL() << "an unlimited view over 160 000 cells was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("over 160000 playable cells would need"), std::string::npos) << what;
    EXPECT_NE(what.find("use a shorter range or larger cells"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace cdp
