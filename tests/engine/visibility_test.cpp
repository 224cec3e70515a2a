#include "cdp/world/visibility.hpp"

#include <gtest/gtest.h>

#include "cdp/game/rules.hpp"
#include "cdp/io/map_file.hpp"
#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::tiny_world;

const std::vector<std::string> kOpen9x14(9, std::string(14, '.'));

TEST(Visibility, SeesAheadNotBehind) {
  const auto w = tiny_world(kOpen9x14);
  EXPECT_TRUE(w->sees({{4, 4}, Heading::E}, {4, 9}));
  EXPECT_FALSE(w->sees({{4, 4}, Heading::W}, {4, 9}));
  EXPECT_FALSE(w->sees({{4, 4}, Heading::N}, {4, 9}));
  EXPECT_TRUE(w->sees({{4, 4}, Heading::W}, {4, 4}));  // its own cell
}

TEST(Visibility, ConeEdgesAreInsideAndJustPastThemIsOutside) {
  const auto w = tiny_world(kOpen9x14);  // 90 degrees, range 8
  const Pose east{{4, 4}, Heading::E};
  EXPECT_TRUE(w->sees(east, {0, 8}));   // exactly 45 degrees off the heading
  EXPECT_TRUE(w->sees(east, {8, 8}));   // -45 degrees
  EXPECT_FALSE(w->sees(east, {0, 7}));  // 53 degrees
  EXPECT_FALSE(w->sees(east, {8, 7}));
  EXPECT_TRUE(w->sees(east, {4, 12}));   // range 8 exactly
  EXPECT_FALSE(w->sees(east, {4, 13}));  // 9 cells away
  EXPECT_FALSE(w->sees(east, {1, 12}));  // inside the angle but sqrt(73) > 8 away

  const Pose north_east{{8, 4}, Heading::NE};
  EXPECT_TRUE(w->sees(north_east, {3, 9}));   // on the diagonal axis
  EXPECT_TRUE(w->sees(north_east, {8, 9}));   // 45 degrees: due east
  EXPECT_TRUE(w->sees(north_east, {3, 4}));   // 45 degrees: due north
  EXPECT_FALSE(w->sees(north_east, {3, 3}));  // just past north
}

TEST(Visibility, ConeArithmeticWithoutWalls) {
  const FieldOfView narrow{30, 5};
  EXPECT_TRUE(in_cone({{0, 0}, Heading::E}, {0, 5}, narrow));
  EXPECT_FALSE(in_cone({{0, 0}, Heading::E}, {1, 3}, narrow));  // 18.4 degrees > 15
  EXPECT_TRUE(in_cone({{0, 0}, Heading::E}, {1, 4}, narrow));   // 14.0 degrees
  const FieldOfView all_round{360, 3};
  EXPECT_TRUE(in_cone({{5, 5}, Heading::E}, {5, 2}, all_round));
  EXPECT_FALSE(in_cone({{5, 5}, Heading::E}, {5, 1}, all_round));
}

TEST(Visibility, WallsAndObjectsBlockSight) {
  const auto w = tiny_world({
      "..........",
      "....#.....",
      "....T.....",
      "..........",
  });
  EXPECT_FALSE(w->sees({{1, 1}, Heading::E}, {1, 7}));  // behind the wall
  EXPECT_FALSE(w->sees({{2, 1}, Heading::E}, {2, 7}));  // behind the table
  EXPECT_TRUE(w->sees({{3, 1}, Heading::E}, {3, 7}));   // the row below is clear
  EXPECT_FALSE(line_of_sight(w->grid(), {1, 3}, {1, 5}));
  EXPECT_TRUE(line_of_sight(w->grid(), {1, 3}, {1, 4}));  // a viewer sees the wall's face
}

TEST(Visibility, NoSeeingAroundCorners) {
  const auto w = tiny_world({
      "......",
      "####..",
      "####..",
      "####..",
  });
  // From the corridor's far end one cannot see down the side passage.
  EXPECT_FALSE(w->sees({{0, 0}, Heading::E}, {3, 5}));
  EXPECT_FALSE(w->sees({{3, 4}, Heading::NW}, {0, 0}));  // in the cone, behind the wall
  EXPECT_TRUE(w->sees({{3, 4}, Heading::N}, {0, 4}));
}

TEST(Visibility, NoSeeingThroughADiagonalGap) {
  // Two walls touching at a corner close the line through that corner...
  const auto w = tiny_world({
      "......",
      "..#...",
      ".#....",
      "......",
  });
  EXPECT_FALSE(line_of_sight(w->grid(), {1, 1}, {2, 2}));
  EXPECT_FALSE(w->sees({{1, 1}, Heading::SE}, {2, 2}));
  EXPECT_FALSE(w->sees({{0, 0}, Heading::SE}, {3, 3}));
  EXPECT_FALSE(w->grid().is_legal({1, 1}, Action::SE));
  // ...but one box corner alone only grazes the ray.
  const auto w2 = tiny_world({
      "......",
      "..#...",
      "......",
      "......",
  });
  EXPECT_TRUE(line_of_sight(w2->grid(), {1, 1}, {2, 2}));
  EXPECT_TRUE(w2->sees({{0, 0}, Heading::SE}, {3, 3}));
}

TEST(Visibility, LineOfSightIsSymmetricOnAShippedMap) {
  const auto w = World::build(load_map_file(std::string(CDP_MAPS_DIR) + "/small-dense-room.yaml"));
  for (const Cell& a : w->nodes()) {
    for (const Cell& b : w->nodes()) {
      ASSERT_EQ(line_of_sight(w->grid(), a, b), line_of_sight(w->grid(), b, a))
          << "(" << a.row << "," << a.col << ") - (" << b.row << "," << b.col << ")";
    }
  }
}

TEST(Visibility, VisibleSetsMatchTheDirectComputation) {
  const auto w = World::build(load_map_file(std::string(CDP_MAPS_DIR) + "/small-dense-room.yaml"));
  const auto& fov = w->map().field_of_view;
  for (int a = 0; a < w->node_count(); ++a) {
    for (int h = 0; h < kHeadingCount; ++h) {
      const Pose viewer{w->cell_of(a), static_cast<Heading>(h)};
      for (int b = 0; b < w->node_count(); ++b) {
        const bool direct = in_cone(viewer, w->cell_of(b), fov) &&
                            line_of_sight(w->grid(), viewer.cell, w->cell_of(b));
        ASSERT_EQ(w->visibility().sees(a, viewer.heading, b), direct);
      }
    }
  }
}

TEST(Visibility, ScoreCountsTheCellsThatSeeACell) {
  const auto open = tiny_world({"...", "...", "..."});
  for (int n = 0; n < open->node_count(); ++n) EXPECT_EQ(open->visibility().score(n), 8);
  // A cell tucked behind a wall is seen by fewer cells than one in the open.
  const auto w = tiny_world({
      ".......",
      ".....#.",
      ".....#.",
      ".......",
  });
  EXPECT_LT(w->visibility().score(w->node_of({1, 6})), w->visibility().score(w->node_of({3, 3})));
}

// The table keeps each node's window; what it answers is still the direct computation, on
// every shipped map, with the maps' own range and with the paper's unlimited one, and so are
// the lists of visible nodes and the runs the planner reads.
TEST(Visibility, WindowedTableMatchesTheDirectComputationOnEveryMap) {
  for (const auto& file : list_map_files(CDP_MAPS_DIR)) {
    for (const double range : {-1.0, kUnlimitedRange}) {
      Map map = load_map_file(file);
      if (range > 0) map.field_of_view.range_cells = range;
      SCOPED_TRACE(file.stem().string() + " range " +
                   std::to_string(map.field_of_view.range_cells));
      const World w(map);
      const auto& fov = w.map().field_of_view;
      for (int a = 0; a < w.node_count(); a += 5) {
        for (int h = 0; h < kHeadingCount; h += 3) {
          const Pose viewer{w.cell_of(a), static_cast<Heading>(h)};
          std::vector<int> direct;
          for (int b = 0; b < w.node_count(); ++b) {
            if (in_cone(viewer, w.cell_of(b), fov) &&
                (a == b || line_of_sight(w.grid(), viewer.cell, w.cell_of(b))))
              direct.push_back(b);
          }
          const NodeSet seen = w.visibility().visible(a, viewer.heading);
          ASSERT_EQ(seen.nodes(), direct) << "viewer node " << a << " heading " << h;
          ASSERT_EQ(seen.count(), static_cast<int>(direct.size()));
          // A run of seven cells of a row through the viewer and two rows below.
          for (int dr : {0, 2}) {
            const int row = viewer.cell.row + dr, col0 = viewer.cell.col - 3;
            const std::uint64_t run = w.visibility().sees_run(a, viewer.heading, row, col0, 7);
            for (int k = 0; k < 7; ++k) {
              const int b = w.node_of({row, col0 + k});
              ASSERT_EQ((run >> k) & 1u, b >= 0 && seen.contains(b) ? 1u : 0u) << k;
            }
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace cdp
