#pragma once
// The hider's first-person view: a ray-cast pseudo-3D of the walls and objects in front of it,
// across the paper's cone only (its angle on screen, nothing beyond its range), drawn from what
// the server sent the hider (the layout when the room shows it, else the walls and objects it
// has seen). The seeker is drawn only when the server's state says it is in view. Keys and the
// gamepad move the hider (see docs/desktop-client.md).

#include "logic/hider_input.hpp"
#include "panels/panel.hpp"

struct GLFWwindow;

namespace cdp::client {

struct FirstPersonPanel {
  bool relative =
      true;  // keys relative to the hider's heading (W forward), else map directions (W north)
  std::optional<Action> gamepad_held;  // the move the stick or pad holds, sent once per step
  int gamepad_step = -1;
  HeldMove held_key;  // the key held down, and when it repeats (logic/hider_input)
  // The last move sent and its step: a timed step takes a change of mind, not the same move again.
  std::optional<Action> last_sent;
  int last_sent_step = -1;
  void draw(Frame& frame, GLFWwindow* window, const PanelPlace& place);

 private:
  void read_input(Frame& frame, GLFWwindow* window);
  bool send(Frame& frame, Action a);  // false when the step does not take a move now
  void read_keys(Frame& frame);
};

}  // namespace cdp::client
