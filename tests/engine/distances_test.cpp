#include "cdp/world/distances.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "cdp/io/map_file.hpp"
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

// A map too large for the table of all pairs keeps rows on demand: every distance the same as
// the table's, on every shipped map, whether asked pair by pair, by row, or by a few at once.
TEST(Distances, RowsOnDemandAreTheTableOfAllPairs) {
  for (const auto& file : list_map_files(CDP_MAPS_DIR)) {
    SCOPED_TRACE(file.stem().string());
    const Map map = load_map_file(file);
    const World full(map);
    const World rows(map, 0);
    ASSERT_TRUE(full.distances().all_pairs());
    ASSERT_FALSE(rows.distances().all_pairs());
    const int n = full.node_count();
    for (int a = 0; a < n; a += 7) {
      const DistanceRow row = rows.distances().from(a);
      for (int b = 0; b < n; ++b) {
        ASSERT_EQ(row[b], full.distances().between(a, b)) << a << " " << b;
        if (b % 13 == 0) {
          ASSERT_EQ(rows.distances().between(b, a), full.distances().between(b, a));
        }
      }
      const std::vector<int> few{(a * 31) % n, (a * 17 + 5) % n, a};
      std::vector<std::uint16_t> out(few.size());
      rows.distances().to_few(a, few, out);
      for (std::size_t k = 0; k < few.size(); ++k)
        EXPECT_EQ(out[k], full.distances().between(a, few[k]));
    }
  }
}

// Far targets: a search that would pass its budget (a sixteenth of the map, at least 1024
// nodes) takes the whole row instead, with the same answers. A 70 x 70 floor with a long wall.
TEST(Distances, FarTargetsOfAFewTakeTheWholeRow) {
  std::vector<std::string> rows(70, std::string(70, '.'));
  for (int r = 0; r < 66; ++r) rows[static_cast<std::size_t>(r)][35] = '#';
  const Map map = parse_map(testing::tiny_map_yaml(rows, {{"spot", 0, 0}}), "floor.yaml");
  const World full(map);
  const World rows_only(map, 0);
  ASSERT_TRUE(full.distances().all_pairs());
  const int n = full.node_count();
  for (int a = 0; a < n; a += 97) {
    const std::vector<int> far{n - 1, (a + n / 2) % n, (a + 1) % n};
    std::vector<std::uint16_t> out(far.size());
    rows_only.distances().to_few(a, far, out);
    for (std::size_t k = 0; k < far.size(); ++k)
      ASSERT_EQ(out[k], full.distances().between(a, far[k])) << a << " to " << far[k];
    for (int steps : {1, 5, 40, 200})
      ASSERT_EQ(rows_only.distances().closer_than(a, far[0], steps),
                full.distances().between(a, far[0]) < steps);
  }
}

// The cache keeps at most its share of rows, and a row handed out stays whole after the cache
// has let it go; threads asking at once get the same rows.
TEST(Distances, TheRowCacheIsBoundedAndRowsOutliveIt) {
  const Map map = load_map_file(std::string(CDP_MAPS_DIR) + "/depot.yaml");
  const World full(map);
  const auto n = static_cast<std::size_t>(full.node_count());
  // A cache of 16 rows (its least), on a map of hundreds of nodes.
  const DistanceTable rows(
      map.grid, full.nodes(),
      [&] {
        std::vector<int> node_of(static_cast<std::size_t>(map.grid.size()), -1);
        for (std::size_t k = 0; k < n; ++k)
          node_of[static_cast<std::size_t>(map.grid.index(full.nodes()[k]))] = static_cast<int>(k);
        return node_of;
      }(),
      0, 0);
  const DistanceRow first = rows.from(0);
  for (int a = 1; a < 100; ++a) rows.from(a);
  EXPECT_LE(rows.bytes(), 16 * n * sizeof(std::uint16_t) + 16 * n);
  for (int b = 0; b < static_cast<int>(n); ++b) ASSERT_EQ(first[b], full.distances().between(0, b));
  std::vector<std::thread> threads;
  std::vector<int> wrong(2, 0);
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t] {
      for (int a = t; a < 200; a += 2) {
        const DistanceRow row = rows.from(a % static_cast<int>(n));
        for (int b = 0; b < static_cast<int>(n); b += 11)
          wrong[static_cast<std::size_t>(t)] +=
              row[b] != full.distances().between(a % static_cast<int>(n), b);
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(wrong[0] + wrong[1], 0);
}

// A search visits nodes in order of distance, stops where it is told, and costs what it visits.
TEST(Distances, ASearchStopsAtItsRadiusOrWhenToldTo) {
  const auto w = tiny_world({
      ".......",
      ".#####.",
      ".......",
  });
  const int from = w->node_of({0, 0});
  std::vector<std::pair<int, int>> seen;  // (node, distance)
  w->distances().search(std::span<const int>(&from, 1), 2, [&](int v, int d) {
    seen.emplace_back(v, d);
    return true;
  });
  for (const auto& [v, d] : seen) EXPECT_EQ(d, w->distances().between(from, v));
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end(),
                             [](const auto& a, const auto& b) { return a.second < b.second; }));
  // Within 2 steps of (0,0): (0,0..2), (1,0) and (2,0); (2,1) is 3 away, since the step from
  // (1,0) would cut the wall's corner.
  EXPECT_EQ(seen.size(), 5u);
  int visited = 0;
  w->distances().search(std::span<const int>(&from, 1), 100, [&](int, int d) {
    ++visited;
    return d < 1;
  });
  EXPECT_EQ(visited, 2);  // (0,0), then the first node at distance 1, where it is told to stop
  // From two sources at once: each node's distance to the nearer.
  const std::vector<int> two{w->node_of({0, 0}), w->node_of({2, 6})};
  w->distances().search(two, 100, [&](int v, int d) {
    EXPECT_EQ(d, std::min(w->distances().between(two[0], v), w->distances().between(two[1], v)));
    return true;
  });
}

}  // namespace
}  // namespace cdp
