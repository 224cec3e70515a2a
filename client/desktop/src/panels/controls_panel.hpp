#pragma once
// The room: the connection, the status and step, the outcome, the latest errors, and for the
// inspector the `control` commands: pause (after the step in progress), a single step while
// paused, resume.

#include "panels/panel.hpp"

namespace cdp::client {

struct ControlsPanel {
  void draw(Frame& frame, const PanelPlace& place);
};

}  // namespace cdp::client
