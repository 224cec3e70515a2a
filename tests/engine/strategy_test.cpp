#include "cdp/hider/strategy.hpp"

#include <gtest/gtest.h>

#include "cdp/io/map_file.hpp"
#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::tiny_world;

const std::vector<std::string> kHall{
    "..............", "..............", "..............", "..............",
    "..............", "..............", "..............",
};

std::vector<std::filesystem::path> shipped_maps() { return list_map_files(CDP_MAPS_DIR); }

TEST(Strategy, EachStrategyReachesItsSpotByAShortestPathWhenUnseen) {
  for (const auto& file : shipped_maps()) {
    const auto world = World::build(load_map_file(file));
    for (const HiderStrategy& s : make_strategies(world)) {
      SCOPED_TRACE(file.stem().string() + " / " + s.name());
      for (int start = 0; start < world->node_count(); start += 7) {
        Pose hider{world->cell_of(start), Heading::E};
        HiderMemory memory;
        const int d = world->distance(hider.cell, s.spot().cell);
        for (int t = 0; t < d; ++t) {
          const Action a = s.act({hider, std::nullopt, t}, memory);
          ASSERT_TRUE(world->grid().is_legal(hider.cell, a));
          hider = Grid::apply(hider, a);
        }
        ASSERT_EQ(hider.cell, s.spot().cell);
        // At the spot it stays hidden.
        EXPECT_EQ(s.act({hider, std::nullopt, d}, memory), Action::Stay);
      }
    }
  }
}

TEST(Strategy, TheTreeReadsLikeThePaper) {
  const auto w = tiny_world(kHall, {{"corner", 0, 13}});
  const HiderStrategy s(w, 0);
  EXPECT_EQ(describe(s.tree()),
            "selector: hide at corner\n"
            "  sequence: evade\n"
            "    condition: seeker in view, or still in the cone where it was last seen\n"
            "    action: evasive manoeuvre\n"
            "  sequence: stay hidden\n"
            "    condition: at corner\n"
            "    action: stay hidden\n"
            "  action: go to corner by the shortest path\n");
}

TEST(Strategy, EvasionStartsWhenTheSeekerIsInViewAndLeavesItsCone) {
  const auto w = tiny_world(kHall, {{"east", 3, 13}, {"west", 3, 0}});
  // The hider walks west towards its spot and meets the seeker, who faces it.
  SimulatedHider hider(HiderStrategy(w, 1));
  Pose h{{3, 8}, Heading::W};
  const Pose seeker{{3, 4}, Heading::E};
  ASSERT_TRUE(w->sees(h, seeker.cell));
  ASSERT_TRUE(w->sees(seeker, h.cell));

  const Action first = hider.act({h, seeker, 0});
  EXPECT_TRUE(hider.evading());
  EXPECT_NE(first, w->step_towards(h.cell, {3, 0}));  // not its way to the spot
  EXPECT_GT(w->distance(Grid::apply(h, first).cell, seeker.cell),
            w->distance(h.cell, seeker.cell) - 1);

  // It keeps evading, without seeing the seeker any more, until it is out of the seeker's cone.
  h = Grid::apply(h, first);
  int steps = 1;
  while (w->sees(seeker, h.cell)) {
    ASSERT_LT(steps, 10) << "the hider never left the seeker's cone";
    const Action a =
        hider.act({h, w->sees(h, seeker.cell) ? std::optional<Pose>(seeker) : std::nullopt, steps});
    ASSERT_TRUE(hider.evading());
    h = Grid::apply(h, a);
    ++steps;
  }
  // Out of the cone and not seeing the seeker: it resumes its way to the spot.
  ASSERT_FALSE(w->sees(h, seeker.cell));
  const Action resume = hider.act({h, std::nullopt, steps});
  EXPECT_FALSE(hider.evading());
  EXPECT_EQ(resume, w->step_towards(h.cell, {3, 0}));
}

TEST(Strategy, TheEvasiveManoeuvreIsTheSameForEveryStrategy) {
  const auto w = World::build(load_map_file(std::string(CDP_MAPS_DIR) + "/medium-dense-room.yaml"));
  const auto strategies = make_strategies(w);
  Rng rng(3);
  int checked = 0;
  for (int trial = 0; trial < 2000 && checked < 200; ++trial) {
    const Pose h{w->cell_of(static_cast<int>(rng.uniform_int(0, w->node_count() - 1))), Heading::E};
    const Pose s{w->cell_of(static_cast<int>(rng.uniform_int(0, w->node_count() - 1))),
                 static_cast<Heading>(rng.uniform_int(0, 7))};
    if (h.cell == s.cell) continue;
    HiderMemory m0;
    const Action expected = strategies.front().act({h, s, 0}, m0);
    EXPECT_EQ(expected, evasive_action(*w, h.cell, s));
    for (const auto& st : strategies) {
      HiderMemory m;
      ASSERT_EQ(st.act({h, s, 0}, m), expected);
    }
    ++checked;
  }
  EXPECT_EQ(checked, 200);
}

TEST(Strategy, EvasionPrefersMovesOutOfTheConeThenDistance) {
  // The seeker at the west end looks east along a corridor with a side niche: the only move out
  // of its cone is into the niche below the hider (a diagonal into it would cut a corner).
  const auto w = tiny_world({
      "##########",
      "..........",
      "#####.####",
  });
  const Pose seeker{{1, 0}, Heading::E};
  EXPECT_EQ(evasive_action(*w, {1, 5}, seeker), Action::S);
  // One cell short of the niche no move hides it, so it runs further from the seeker.
  EXPECT_EQ(evasive_action(*w, {1, 4}, seeker), Action::E);
  // In the open, with no hiding move, it runs away.
  const auto open = tiny_world(kHall);
  const Pose s2{{3, 0}, Heading::E};
  const Action a = evasive_action(*open, {3, 2}, s2);
  EXPECT_GT(open->distance(Grid::apply({{3, 2}, Heading::E}, a).cell, s2.cell), 2);
}

TEST(Strategy, EvasionNeverStepsOntoTheSeeker) {
  const auto w = tiny_world({"#####", "#...#", "#####"});
  // Boxed in a corridor next to the seeker: only away, or stay.
  EXPECT_EQ(evasive_action(*w, {1, 2}, {{1, 1}, Heading::E}), Action::E);
  EXPECT_EQ(evasive_action(*w, {1, 3}, {{1, 2}, Heading::E}), Action::Stay);
}

TEST(Strategy, FoundByNameOrIndex) {
  const auto w = tiny_world(kHall, {{"east", 3, 13}, {"west", 3, 0}});
  EXPECT_EQ(find_strategy(*w, "west"), 1);
  EXPECT_EQ(find_strategy(*w, "0"), 0);
  try {
    find_strategy(*w, "north");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'north'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("0 east, 1 west"), std::string::npos);
  }
  EXPECT_THROW(find_strategy(*w, "2"), std::invalid_argument);
  EXPECT_THROW(find_strategy(*w, "-1"), std::invalid_argument);
}

}  // namespace
}  // namespace cdp
