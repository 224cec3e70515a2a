#pragma once
// Replay: a timeline over a logged session. The slider picks the step; the other panels show
// what the inspector was shown after it (replay/replay.hpp says how the plans are rebuilt).

#include "panels/panel.hpp"
#include "replay/replay.hpp"

namespace cdp::client {

struct ReplayPanel {
  int frame = 0;
  bool playing = false;
  double steps_per_second = 4;
  double carry = 0;  // the part of a step the playback has run through
  // Draws the timeline; returns true when the frame changed.
  bool draw(const Replay& replay, double dt, const PanelPlace& place);
};

}  // namespace cdp::client
