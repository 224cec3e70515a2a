#include "logic/heatmap.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace cdp::client {

Rgba heat_ramp(double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  struct Stop {
    double t;
    double r, g, b;
  };
  static constexpr std::array<Stop, 4> stops{
      {{0.0, 30, 60, 200}, {0.35, 40, 200, 220}, {0.7, 250, 220, 40}, {1.0, 230, 40, 30}}};
  std::size_t i = 0;
  while (i + 2 < stops.size() && t > stops[i + 1].t) ++i;
  const Stop& a = stops[i];
  const Stop& b = stops[i + 1];
  const double u = (t - a.t) / (b.t - a.t);
  auto mix = [&](double x, double y) {
    return static_cast<std::uint8_t>(std::lround(x + (y - x) * u));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b), 255};
}

Rgba heat_colour(int divergence, int max_divergence, int theta) {
  if (divergence <= 0) return {0, 0, 0, 0};
  // Below theta the ramp runs from blue to yellow, a CDP from orange to red: the two ranges do
  // not meet, whatever the map's spread.
  double t = 0;
  if (divergence < theta) {
    t = 0.7 * static_cast<double>(divergence) / std::max(1, theta - 1);
  } else {
    const int span = std::max(1, max_divergence - std::max(theta, 1));
    t = 0.85 + 0.15 * std::min(1.0, static_cast<double>(divergence - std::max(theta, 1)) / span);
  }
  Rgba c = heat_ramp(t);
  c.a = static_cast<std::uint8_t>(
      std::lround(divergence < theta ? 50 + 90 * t : 200 + 40 * (t - 0.85) / 0.15));
  return c;
}

}  // namespace cdp::client
