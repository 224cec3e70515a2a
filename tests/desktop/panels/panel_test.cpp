// The colours the panels share (panels/panel): a map symbol's colour, the same in the map and the
// first-person view, shaded without wrapping; and each strategy's colour in the belief and the
// plan. These need imgui's colour packing only, no context and no window.

#include "panels/panel.hpp"

#include <gtest/gtest.h>
#include <imgui.h>

#include <set>

namespace cdp::client::test {
namespace {

struct Channels {
  int r, g, b, a;
  friend bool operator==(const Channels&, const Channels&) = default;
};

Channels channels(unsigned int colour) {
  auto at = [colour](int shift) { return static_cast<int>((colour >> shift) & 0xFF); };
  return {at(IM_COL32_R_SHIFT), at(IM_COL32_G_SHIFT), at(IM_COL32_B_SHIFT), at(IM_COL32_A_SHIFT)};
}

TEST(Panel, WallsFloorUnseenAndEachObjectHaveTheirOwnColour) {
  std::set<unsigned int> seen = {symbol_colour('#'), symbol_colour('.'), symbol_colour(' ')};
  EXPECT_EQ(seen.size(), 3u);
  // Eight objects in a row of letters: eight hues, none a wall's, the floor's or the unseen's.
  for (char object = 'A'; object < 'A' + 8; ++object) {
    EXPECT_TRUE(seen.insert(symbol_colour(object)).second) << object;
    EXPECT_EQ(symbol_colour(object), symbol_colour(object));  // the same in every view
  }
  for (char c : {'#', '.', ' ', 'B'}) EXPECT_EQ(channels(symbol_colour(c)).a, 255) << c;
}

TEST(Panel, ShadingScalesEachChannelAndClampsIt) {
  const Channels floor = channels(symbol_colour('.'));
  const Channels half = channels(symbol_colour('.', 0.5f));
  EXPECT_EQ(half, (Channels{floor.r / 2, floor.g / 2, floor.b / 2, 255}));
  EXPECT_EQ(channels(symbol_colour('B', 0.0f)), (Channels{0, 0, 0, 255}));
  EXPECT_EQ(channels(symbol_colour('.', 10.0f)), (Channels{255, 255, 255, 255}));
  EXPECT_EQ(symbol_colour('#', 1.0f), symbol_colour('#'));
}

TEST(Panel, StrategyColoursCycleAfterEightAndCarryTheirAlpha) {
  std::set<unsigned int> distinct;
  for (int i = 0; i < 8; ++i) {
    distinct.insert(strategy_colour(i));
    EXPECT_EQ(strategy_colour(i + 8), strategy_colour(i)) << i;
  }
  EXPECT_EQ(distinct.size(), 8u);
  EXPECT_EQ(strategy_colour(-3), strategy_colour(0));  // no index outside the palette
  const Channels faint = channels(strategy_colour(2, 60));
  const Channels full = channels(strategy_colour(2));
  EXPECT_EQ(faint.a, 60);
  EXPECT_EQ(full.a, 255);
  EXPECT_EQ((Channels{faint.r, faint.g, faint.b, 255}), full);
}

}  // namespace
}  // namespace cdp::client::test
