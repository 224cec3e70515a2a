#pragma once
// What every panel gets each frame: the snapshot taken at the frame's sync point (read-only) and
// the list of requests to hand to the network thread at the next one. Each panel keeps its own
// small state struct; none reaches into another.

#include <vector>

#include "model/snapshot.hpp"
#include "model/style.hpp"
#include "net/connection.hpp"

struct ImVec2;
struct ImDrawList;
struct ImFont;

namespace cdp::client {

struct Frame {
  const Snapshot& snapshot;
  std::vector<Request>& requests;
  bool live = true;  // false in replay: no requests go anywhere
};

// Where a panel sits at first (the user may move it; nothing is saved between runs, so a
// screenshot always shows the same layout).
struct PanelPlace {
  float x = 0, y = 0, w = 400, h = 300;
};
void place_next_window(const PanelPlace& place);

// The style's colours (model/style.hpp, assets/style.json) packed for imgui: shaded by `shade`
// (clamped, never wrapping), with the colour's own alpha unless `alpha` is given.
unsigned int packed(const Rgba& c, float shade = 1.0f, int alpha = -1);
// A map symbol's colour on this map, the same in the map and the first-person view.
unsigned int symbol_colour(const MapLayout* map, char symbol, float shade = 1.0f);
// Strategy i's colour in the belief, the tree and the plan.
unsigned int strategy_colour(int i, int alpha = 255);

// The fonts of assets/ (style.json's "fonts"), loaded at start-up by the app: the text font, and
// a larger bold one for the cues a participant must not miss. Either falls back to imgui's.
struct UiFonts {
  ImFont* text = nullptr;
  ImFont* bold = nullptr;
};
void set_ui_fonts(UiFonts fonts);
ImFont* bold_font();

// Draws an icon or sprite (unit-box shapes) into the box at `corner` of `size`; shapes without a
// colour take `ink`. Shapes marked `facing` are drawn only when `facing` is true.
void draw_shapes(ImDrawList* dl, const Drawing& shapes, const ImVec2& corner, const ImVec2& size,
                 const Rgba& ink, bool facing = true);

}  // namespace cdp::client
