#include "cdp/io/means_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace cdp {

namespace {

constexpr int kFace = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225), kBar(196, 130, 60), kWhisker(30, 30, 30);

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// A round step for the axis' ticks: 1, 2 or 5 times a power of ten, at most six ticks to the top.
double tick_step(double top) {
  const double raw = top / 6;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * power >= raw) return m * power;
  return 10 * power;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, int thickness,
          bool centred = false) {
  int base = 0;
  const cv::Size size = cv::getTextSize(s, kFace, scale, thickness, &base);
  if (centred) at.x -= size.width / 2;
  cv::putText(img, s, at, kFace, scale, kInk, thickness, cv::LINE_AA);
}

}  // namespace

cv::Mat render_means_figure(const std::vector<MeanBar>& bars, const MeansFigureOptions& options) {
  if (bars.empty()) throw std::invalid_argument("render_means_figure: no bars");
  double top = options.max_value;
  for (const auto& b : bars) {
    if (!std::isfinite(b.mean) || !std::isfinite(b.se) || b.mean < 0 || b.se < 0)
      throw std::invalid_argument("render_means_figure: bar \"" + b.label +
                                  "\" has a mean or standard error that is not a finite, "
                                  "non-negative number");
    // Headroom above the tallest whisker for its two lines of text.
    if (options.max_value <= 0) top = std::max(top, 1.15 * (b.mean + b.se));
  }
  if (top <= 0) top = 1;
  const double step = tick_step(top);
  top = std::ceil(top / step) * step;

  // The layout: a left margin for the ticks, a bar slot per group, room for the labels.
  const int bar_slot = 150, left = 90, right = 30, plot_top = 70, plot_height = 320;
  const int width = left + bar_slot * static_cast<int>(bars.size()) + right;
  const int height = plot_top + plot_height + (options.caption.empty() ? 70 : 100);
  int base = 0;
  const int title_width = cv::getTextSize(options.title, kFace, 0.7, 2, &base).width;
  const int caption_width = cv::getTextSize(options.caption, kFace, 0.42, 1, &base).width;
  cv::Mat img(height, std::max({width, 420, title_width + 40, caption_width + 40}), CV_8UC3,
              cv::Scalar(255, 255, 255));
  const int bottom = plot_top + plot_height;
  const auto y_of = [&](double v) {
    return bottom - static_cast<int>(std::lround(v / top * plot_height));
  };

  text(img, options.title, {img.cols / 2, 32}, 0.7, 2, true);
  for (double v = 0; v <= top + 1e-9; v += step) {
    const int y = y_of(v);
    cv::line(img, {left, y}, {img.cols - right, y}, kGrid, 1);
    text(img, fixed(v, step < 1 ? 1 : 0), {left - 50, y + 5}, 0.45, 1);
  }
  cv::line(img, {left, plot_top}, {left, bottom}, kInk, 1);
  cv::line(img, {left, bottom}, {img.cols - right, bottom}, kInk, 1);
  // The value label, written upright beside the axis.
  text(img, options.value_label, {8, plot_top - 14}, 0.45, 1);

  for (std::size_t i = 0; i < bars.size(); ++i) {
    const MeanBar& b = bars[i];
    const int cx = left + bar_slot * static_cast<int>(i) + bar_slot / 2;
    cv::rectangle(img, {cx - 40, y_of(b.mean)}, {cx + 40, bottom}, kBar, cv::FILLED);
    const int hi = y_of(b.mean + b.se), lo = y_of(std::max(0.0, b.mean - b.se));
    cv::line(img, {cx, hi}, {cx, lo}, kWhisker, 2, cv::LINE_AA);
    cv::line(img, {cx - 12, hi}, {cx + 12, hi}, kWhisker, 2, cv::LINE_AA);
    cv::line(img, {cx - 12, lo}, {cx + 12, lo}, kWhisker, 2, cv::LINE_AA);
    text(img, fixed(b.mean, 1) + " +/- " + fixed(b.se, 1), {cx, hi - 24}, 0.45, 1, true);
    text(img, "n = " + std::to_string(b.n), {cx, hi - 8}, 0.4, 1, true);
    text(img, b.label, {cx, bottom + 24}, 0.5, 1, true);
  }
  if (!options.caption.empty())
    text(img, options.caption, {img.cols / 2, bottom + 62}, 0.42, 1, true);
  return img;
}

}  // namespace cdp
