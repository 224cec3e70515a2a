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

// How a held key repeats, as the web's play page does (HeldMove in client/web/src/controls.ts,
// the same numbers; the gamepad keeps its move once a step instead): the press plays one step at
// once; held past the delay it plays another, then one each interval, 5 a second at most. The
// panel sends a move only when the step takes it (one per step in lock-step, never the same one
// twice in a timed step). A tap of any length under the delay is one step. The move is fixed at
// the press, so a relative key held across a turn keeps the direction it meant when it went down,
// and the system's own key repeat is ignored.
inline constexpr double kKeyRepeatDelayMs = 300;
inline constexpr double kKeyRepeatIntervalMs = 200;

class HeldMove {
 public:
  // A key goes down (or the stick leaves its rest): the move to send now.
  Action press(int source, Action a, double now_ms);
  // That key comes up; another key's release changes nothing.
  void release(int source);
  bool holding() const { return held_.has_value(); }
  int source() const { return source_; }  // the key held, when holding()
  // The repeat due at `now_ms`, if any; call repeated() once it was sent.
  std::optional<Action> due(double now_ms) const;
  void repeated(double now_ms) { next_ms_ = now_ms + kKeyRepeatIntervalMs; }

 private:
  int source_ = 0;
  std::optional<Action> held_;
  double next_ms_ = 0;
};

}  // namespace cdp::client
