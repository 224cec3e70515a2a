// What the hider is sent (role_views.hpp): the anti-cheat rule, on a shipped map.

#include "cdp/session/role_views.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>
#include <string>

#include "cdp/world/visibility.hpp"
#include "test_environment.hpp"

namespace cdp::session {
namespace {

using test::environment;

// Two playable poses on the map: one that sees the other's cell, and a seeker behind it.
struct Poses {
  Pose hider;
  Pose seen;
  Pose unseen;
};

Poses poses_on(const World& world) {
  for (int h = 0; h < world.node_count(); ++h) {
    for (int k = 0; k < kHeadingCount; ++k) {
      const Pose hider{world.cell_of(h), static_cast<Heading>(k)};
      std::optional<Pose> seen, unseen;
      for (int s = 0; s < world.node_count(); ++s) {
        if (s == h) continue;
        const Pose p{world.cell_of(s), Heading::N};
        (world.sees(hider, p.cell) ? seen : unseen) = p;
      }
      if (seen && unseen) return {hider, *seen, *unseen};
    }
  }
  ADD_FAILURE() << "no pose sees one cell and not another";
  return {};
}

TEST(HiderState, SendsTheSeekerOnlyWhileTheHiderSeesIt) {
  const World& world = *environment("small-dense-room")->world;
  const Poses p = poses_on(world);
  const StateMessage in_view = hider_state(world, p.hider, p.seen, 3, 100, true, "running");
  ASSERT_TRUE(in_view.seeker);
  EXPECT_EQ(*in_view.seeker, p.seen);
  const StateMessage hidden = hider_state(world, p.hider, p.unseen, 3, 100, true, "running");
  EXPECT_FALSE(hidden.seeker);
  EXPECT_EQ(hidden.step, 3);
  EXPECT_EQ(hidden.step_limit, 100);
  EXPECT_EQ(hidden.hider, p.hider);
  EXPECT_EQ(hidden.status, "running");
}

TEST(HiderState, TheViewIsThePlayableCellsOfTheCone) {
  const World& world = *environment("crossroad")->world;
  const Poses p = poses_on(world);
  const StateMessage m = hider_state(world, p.hider, p.unseen, 0, 100, true, "running");
  ASSERT_FALSE(m.view.empty());
  EXPECT_NE(std::find(m.view.begin(), m.view.end(), p.hider.cell), m.view.end());
  int seen = 0;
  for (int n = 0; n < world.node_count(); ++n) seen += world.sees(p.hider, world.cell_of(n));
  for (const Cell& c : m.view) EXPECT_TRUE(world.playable(c));
  // Its own cell, and every cell it sees.
  EXPECT_GE(static_cast<int>(m.view.size()), seen);
  EXPECT_LE(static_cast<int>(m.view.size()), seen + 1);
}

TEST(HiderState, WithoutTheLayoutItAddsOnlyBlockedCellsInSight) {
  const World& world = *environment("small-dense-room")->world;
  const Poses p = poses_on(world);
  EXPECT_FALSE(hider_state(world, p.hider, p.seen, 0, 100, true, "running").blocked_in_view);
  const StateMessage m = hider_state(world, p.hider, p.unseen, 0, 100, false, "running");
  ASSERT_TRUE(m.blocked_in_view);
  EXPECT_FALSE(m.blocked_in_view->empty());
  EXPECT_FALSE(m.seeker);
  const FieldOfView& fov = world.map().field_of_view;
  for (const auto& [cell, symbol] : *m.blocked_in_view) {
    EXPECT_TRUE(world.grid().blocked(cell));
    EXPECT_TRUE(in_cone(p.hider, cell, fov));
    EXPECT_TRUE(line_of_sight(world.grid(), p.hider.cell, cell));
    EXPECT_EQ(symbol, map_symbol(world.map(), cell));
  }
}

}  // namespace
}  // namespace cdp::session
