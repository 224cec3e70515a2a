// The CDP heatmap's colours: clear where the strategies agree, the CDPs apart from the rest, and
// the ramp's ends and the packing into one 32-bit colour.

#include "logic/heatmap.hpp"

#include <gtest/gtest.h>

namespace cdp::client::test {
namespace {

TEST(Heatmap, ClearAtZeroAndCdpsApartFromTheRest) {
  EXPECT_EQ(heat_colour(0, 10, 4).a, 0);
  const int theta = 4, top = 9;
  // Below theta: opacity and red grow with the divergence; a CDP is more opaque than any other.
  for (int d = 1; d < theta - 1; ++d) {
    EXPECT_LT(heat_colour(d, top, theta).a, heat_colour(d + 1, top, theta).a);
    EXPECT_LE(heat_colour(d, top, theta).r, heat_colour(d + 1, top, theta).r);
  }
  for (int d = theta; d <= top; ++d) {
    const Rgba c = heat_colour(d, top, theta);
    EXPECT_GT(c.a, heat_colour(theta - 1, top, theta).a) << d;
    EXPECT_GT(c.r, 200) << d;  // orange to red
    EXPECT_LT(c.b, 60) << d;
  }
  EXPECT_GT(heat_colour(theta - 1, top, theta).g, heat_colour(top, top, theta).g);  // yellow vs red
  // A map whose largest divergence is theta still shows its CDPs as CDPs.
  EXPECT_GT(heat_colour(4, 4, 4).r, 200);
  EXPECT_LT(heat_colour(3, 4, 4).a, heat_colour(4, 4, 4).a);
}

TEST(Heatmap, RampEndsAndPacking) {
  EXPECT_EQ(heat_ramp(0), (Rgba{30, 60, 200, 255}));
  EXPECT_EQ(heat_ramp(1), (Rgba{230, 40, 30, 255}));
  EXPECT_EQ(heat_ramp(-3), heat_ramp(0));
  EXPECT_EQ(heat_ramp(7), heat_ramp(1));
  EXPECT_EQ(pack(Rgba{1, 2, 3, 4}), 0x04030201u);
}

}  // namespace
}  // namespace cdp::client::test
