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

// A map whose legend names three kinds: two in the style, one not.
MapLayout three_kinds() {
  MapLayout m;
  m.legend = {{'.', "floor"}, {'#', "wall"}, {'D', "desk"}, {'P', "plant"}, {'Q', "jukebox"}};
  return m;
}

Channels of(const Rgba& c) { return {c.r, c.g, c.b, 255}; }

TEST(Panel, EachSymbolTakesItsKindsColourFromTheStyle) {
  const MapLayout map = three_kinds();
  const Style& st = style();
  EXPECT_EQ(channels(symbol_colour(&map, '#')), of(st.wall.colour));
  EXPECT_EQ(channels(symbol_colour(&map, '.')), of(st.floor.colour));
  EXPECT_EQ(channels(symbol_colour(&map, ' ')), of(st.unknown.colour));
  EXPECT_EQ(channels(symbol_colour(&map, 'D')), of(st.objects.at("desk").colour));
  EXPECT_EQ(channels(symbol_colour(&map, 'P')), of(st.objects.at("plant").colour));
  // A kind the style does not know, and a symbol the map does not name: the default object's.
  EXPECT_EQ(channels(symbol_colour(&map, 'Q')), of(st.object_default.colour));
  EXPECT_EQ(channels(symbol_colour(nullptr, 'D')), of(st.object_default.colour));
}

TEST(Panel, ShadingScalesEachChannelAndClampsIt) {
  const MapLayout map = three_kinds();
  const Channels floor = channels(symbol_colour(&map, '.'));
  const Channels half = channels(symbol_colour(&map, '.', 0.5f));
  EXPECT_EQ(half, (Channels{floor.r / 2, floor.g / 2, floor.b / 2, 255}));
  EXPECT_EQ(channels(symbol_colour(&map, 'D', 0.0f)), (Channels{0, 0, 0, 255}));
  EXPECT_EQ(channels(symbol_colour(&map, '.', 10.0f)), (Channels{255, 255, 255, 255}));
  EXPECT_EQ(channels(packed(Rgba{10, 20, 30, 40})), (Channels{10, 20, 30, 40}));
  EXPECT_EQ(channels(packed(Rgba{10, 20, 30, 40}, 1.0f, 300)), (Channels{10, 20, 30, 255}));
}

// The panels draw with the style in use: another style file changes what they draw.
TEST(Panel, AnotherStyleChangesTheColours) {
  const MapLayout map = three_kinds();
  const unsigned int before = symbol_colour(&map, '#');
  Style other = style();
  other.wall.colour = Rgba{1, 2, 3, 255};
  const Style saved = style();
  use_style(other);
  EXPECT_EQ(channels(symbol_colour(&map, '#')), (Channels{1, 2, 3, 255}));
  EXPECT_NE(symbol_colour(&map, '#'), before);
  use_style(saved);
  EXPECT_EQ(symbol_colour(&map, '#'), before);
}

TEST(Panel, StrategyColoursCycleAndCarryTheirAlpha) {
  std::set<unsigned int> distinct;
  const int n = static_cast<int>(style().strategies.size());
  for (int i = 0; i < n; ++i) {
    distinct.insert(strategy_colour(i));
    EXPECT_EQ(strategy_colour(i + n), strategy_colour(i)) << i;
  }
  EXPECT_EQ(distinct.size(), style().strategies.size());
  EXPECT_GE(n, 8);  // the shipped maps have up to eight strategies
  EXPECT_EQ(strategy_colour(-3), strategy_colour(0));  // no index outside the palette
  const Channels faint = channels(strategy_colour(2, 60));
  const Channels full = channels(strategy_colour(2));
  EXPECT_EQ(faint.a, 60);
  EXPECT_EQ(full.a, 255);
  EXPECT_EQ((Channels{faint.r, faint.g, faint.b, 255}), full);
}

}  // namespace
}  // namespace cdp::client::test
