// The bar chart of means: bars as tall as their means on one scale, whiskers of one standard
// error, a canvas that holds its title, and clear errors for what cannot be drawn.

#include "cdp/io/means_figure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>

namespace cdp {
namespace {

// The rows of column x whose colour is the bars' fill (blue-dominant, not grey).
int bar_pixels(const cv::Mat& img, int x) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y) {
    const auto px = img.at<cv::Vec3b>(y, x);
    if (px[0] > 150 && px[2] < 100) ++n;
  }
  return n;
}

TEST(MeansFigure, BarHeightsAreInProportionToTheirMeans) {
  const cv::Mat img = render_means_figure({{"a", 20, 2, 10}, {"b", 40, 4, 10}, {"c", 80, 0, 1}},
                                          {"title", "steps", "", 0});
  // Bar i is centred at 90 + 150 i + 75 (the layout's left margin and slots); 20 px right of the
  // centre misses the whisker.
  const int a = bar_pixels(img, 90 + 75 + 20), b = bar_pixels(img, 90 + 225 + 20),
            c = bar_pixels(img, 90 + 375 + 20);
  ASSERT_GT(a, 10);
  EXPECT_NEAR(static_cast<double>(b) / a, 2.0, 0.1);
  EXPECT_NEAR(static_cast<double>(c) / a, 4.0, 0.2);
}

TEST(MeansFigure, ALongTitleWidensTheCanvas) {
  const std::string title(120, 'W');
  const cv::Mat img = render_means_figure({{"a", 1, 0, 1}}, {title, "v", "", 0});
  EXPECT_GT(img.cols, 1000);
}

TEST(MeansFigure, WhatCannotBeDrawnIsRefusedByName) {
  EXPECT_THROW(render_means_figure({}, {}), std::invalid_argument);
  try {
    render_means_figure({{"odd", NAN, 0, 1}}, {});
    FAIL() << "drew a NaN";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"odd\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(render_means_figure({{"neg", -1, 0, 1}}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace cdp
