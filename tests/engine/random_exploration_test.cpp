#include "cdp/planning/random_exploration.hpp"

#include <gtest/gtest.h>

#include <set>

#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::tiny_world;

TEST(RandomExploration, WalksShortestPathsToRandomTargetsAndCoversTheMap) {
  const auto w = tiny_world({
      "..........",
      ".####.###.",
      "..........",
      ".###.####.",
      "..........",
  });
  RandomExploration seeker(w);
  Rng rng(11);
  Pose p{{0, 0}, Heading::E};
  std::set<int> visited;
  for (int t = 0; t < 400; ++t) {
    const Action a = seeker.act({p, std::nullopt, t}, rng);
    ASSERT_TRUE(w->grid().is_legal(p.cell, a));
    ASSERT_TRUE(seeker.target().has_value());
    const int before = w->distance(p.cell, *seeker.target());
    p = Grid::apply(p, a);
    ASSERT_EQ(w->distance(p.cell, *seeker.target()), before - 1);  // always on a shortest path
    visited.insert(w->node_of(p.cell));
  }
  // Goals spread over the whole map, unlike a random walk near the start.
  EXPECT_GT(static_cast<int>(visited.size()), w->node_count() * 9 / 10);
}

TEST(RandomExploration, OneSeedOneWalk) {
  const auto w = tiny_world({"........", "..#..#..", "........"});
  auto walk = [&](std::uint64_t seed) {
    RandomExploration seeker(w);
    Rng rng(seed);
    Pose p{{0, 0}, Heading::E};
    std::vector<Action> actions;
    for (int t = 0; t < 50; ++t) {
      actions.push_back(seeker.act({p, std::nullopt, t}, rng));
      p = Grid::apply(p, actions.back());
    }
    return actions;
  };
  EXPECT_EQ(walk(5), walk(5));
  EXPECT_NE(walk(5), walk(6));
}

}  // namespace
}  // namespace cdp
