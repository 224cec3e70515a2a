#include "logic/hider_input.hpp"

#include <cmath>
#include <numbers>

namespace cdp::client {

namespace {

// Heading h's move: the actions after Stay are E, NE, N, ... in the headings' order.
Action move_at(int heading) {
  return static_cast<Action>(1 + ((heading % kHeadingCount) + kHeadingCount) % kHeadingCount);
}

}  // namespace

std::optional<Action> action_from_stick(double x, double y, double dead_zone) {
  if (!std::isfinite(x) || !std::isfinite(y) || std::hypot(x, y) < dead_zone) return std::nullopt;
  const double angle = std::atan2(-y, x);  // counter-clockwise from east, up positive
  const int sector = static_cast<int>(std::lround(angle / (std::numbers::pi / 4)));
  return move_at(sector);
}

std::optional<Action> action_from_pad(bool up, bool down, bool left, bool right) {
  const int dx = (right ? 1 : 0) - (left ? 1 : 0);
  const int dy = (up ? 1 : 0) - (down ? 1 : 0);
  if (dx == 0 && dy == 0) return std::nullopt;
  return action_from_stick(dx, -dy, 0.1);
}

Action relative_move(Heading heading, int turn) {
  return move_at(static_cast<int>(heading) + turn);
}

Action HeldMove::press(int source, Action a, double now_ms) {
  source_ = source;
  held_ = a;
  next_ms_ = now_ms + kKeyRepeatDelayMs;
  return a;
}

void HeldMove::release(int source) {
  if (source == source_) held_.reset();
}

std::optional<Action> HeldMove::due(double now_ms) const {
  if (held_ && now_ms >= next_ms_) return held_;
  return std::nullopt;
}

}  // namespace cdp::client
