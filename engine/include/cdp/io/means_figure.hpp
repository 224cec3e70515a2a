#pragma once
// A bar chart of means with their standard errors, drawn with OpenCV: one bar per group (e.g.
// a study's seekers), its height the mean, a whisker of ± one standard error, the mean ± SE and
// the count written above it, the value axis from 0 with ticks and its label. For figures whose
// numbers a reader compares at a glance: the human study's steps to catch per condition.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace cdp {

struct MeanBar {
  std::string label;
  double mean = 0;
  double se = 0;  // standard error; 0 when one value
  int n = 0;      // how many values the mean is of
};

struct MeansFigureOptions {
  std::string title;
  std::string value_label;  // the value axis, e.g. "steps to catch"
  std::string caption;      // one line under the chart; empty: none
  double max_value = 0;     // the axis' top; 0: from the bars (mean + SE, rounded up)
};

// The chart as a BGR image. Throws std::invalid_argument for no bars, or a mean or SE that is
// not finite or is negative (naming the bar).
cv::Mat render_means_figure(const std::vector<MeanBar>& bars, const MeansFigureOptions& options);

}  // namespace cdp
