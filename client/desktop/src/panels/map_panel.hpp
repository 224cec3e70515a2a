#pragma once
// The map: the layout, both agents with their cones, the CDP heatmap overlay (Eq. 1's
// divergence, the CDPs outlined) and, for the inspector, the chosen plan: the seeker's planned
// path and the hider's predicted path under the strategy the plan is for.

#include "panels/panel.hpp"

namespace cdp::client {

struct MapPanel {
  bool show_heatmap = true;
  bool show_plan = true;
  bool show_cones = true;
  void draw(Frame& frame, const PanelPlace& place);
};

}  // namespace cdp::client
