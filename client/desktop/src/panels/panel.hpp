#pragma once
// What every panel gets each frame: the snapshot taken at the frame's sync point (read-only) and
// the list of requests to hand to the network thread at the next one. Each panel keeps its own
// small state struct; none reaches into another.

#include <vector>

#include "model/snapshot.hpp"
#include "net/connection.hpp"

struct ImVec2;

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

// Colours shared by the map and the first-person view: a map symbol's colour (walls grey,
// each object its own hue), and the colour of strategy i in the belief and the plan.
unsigned int symbol_colour(char symbol, float shade = 1.0f);
unsigned int strategy_colour(int i, int alpha = 255);

}  // namespace cdp::client
