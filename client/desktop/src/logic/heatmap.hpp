#pragma once
// The CDP heatmap's colours: each playable cell's strategy divergence (Eq. 1) on a ramp from
// clear (no divergence) through blue and yellow to red at the strongest, and the Critical
// Decision Points (divergence >= theta) from orange to red, apart from every other cell (blue to
// yellow), so that the cells the planner
// steers towards stand out from the rest.

#include <cstdint>

#include "model/rgba.hpp"

namespace cdp::client {

// `max_divergence` is the map's largest (at least 1); `theta` the CDP threshold.
Rgba heat_colour(int divergence, int max_divergence, int theta);

// The ramp itself, t in [0, 1] (clamped): dark blue, cyan, yellow, red.
Rgba heat_ramp(double t);

// As ImGui's packed colour (IM_COL32: a << 24 | b << 16 | g << 8 | r).
inline std::uint32_t pack(const Rgba& c) {
  return static_cast<std::uint32_t>(c.a) << 24 | static_cast<std::uint32_t>(c.b) << 16 |
         static_cast<std::uint32_t>(c.g) << 8 | c.r;
}

}  // namespace cdp::client
