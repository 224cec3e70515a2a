#pragma once
// The planner's timings: each step's decision time (a bar per step, coloured by how the seeker
// decided), the latest and the worst, the overruns of the step period, the search's size.

#include "panels/panel.hpp"

namespace cdp::client {

struct TimingsPanel {
  void draw(Frame& frame, const PanelPlace& place);
};

}  // namespace cdp::client
