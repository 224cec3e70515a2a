#pragma once
// A colour as the style file and the heatmap give it, 8 bits a channel.

#include <cstdint>

namespace cdp::client {

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

}  // namespace cdp::client
