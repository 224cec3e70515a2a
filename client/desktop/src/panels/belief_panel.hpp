#pragma once
// The seeker's belief over the hider's strategies (Eq. 3): a bar per strategy now, and its
// history over the steps, one line per strategy.

#include "panels/panel.hpp"

namespace cdp::client {

struct BeliefPanel {
  void draw(Frame& frame, const PanelPlace& place);
};

}  // namespace cdp::client
