#pragma once
// The RHP tree explorer: the planner's bounded tree (Alg. 1's tree, as Plan::tree keeps it: the
// chosen path and the best alternative first actions, each to full depth), one row per node,
// expanded and collapsed by the user, the chosen path highlighted, with each node's cost and
// its parts (Eq. 2) and the hider's predicted pose under every strategy; for a cdp-watch plan
// also its watch parts, each node's predicted observation and the belief's entropy after it.
// Above it, the plan's summary and each strategy's C_pi.

#include <set>

#include "panels/panel.hpp"

namespace cdp::client {

struct TreePanel {
  std::set<int> expanded;
  int selected = 0;
  const void* shown_plan = nullptr;  // which plan `expanded` belongs to
  int shown_plan_step = -2;
  void draw(Frame& frame, const PanelPlace& place);
};

}  // namespace cdp::client
