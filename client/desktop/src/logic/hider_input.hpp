#pragma once
// The hider's controls, apart from GLFW: keys and the gamepad's stick and pad to the game's nine
// actions (rows grow downwards: N is up on the screen and in the first-person view's map).

#include <optional>

#include "cdp/world/grid.hpp"

namespace cdp::client {

// A stick's deflection (x right, y down, as GLFW reports it) to one of the eight moves, or
// nothing inside the dead zone.
std::optional<Action> action_from_stick(double x, double y, double dead_zone = 0.5);

// The d-pad's four buttons, as held: two adjacent give a diagonal, none or opposites nothing.
std::optional<Action> action_from_pad(bool up, bool down, bool left, bool right);

// In the first-person view a move is seen from the hider's heading: "forward" is the heading,
// "left" 90 degrees counter-clockwise of it. turn: 0 forward, +1 forward-left, +2 left, ... -1
// forward-right; returns the move in that direction.
Action relative_move(Heading heading, int turn);

}  // namespace cdp::client
