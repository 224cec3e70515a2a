#pragma once
// The figure of a sensitivity sweep, drawn with OpenCV: one heatmap panel per map, a cell per
// (variant, setting) pair coloured by a paired difference (e.g. the CDP seeker's mean steps to
// catch minus Baseline 2's) on a diverging blue-white-red scale that is symmetric around 0 and
// shared by every panel, so that colours compare across maps. Each cell shows its value to one
// decimal; a cell whose interval excludes 0 is outlined; a missing value (NaN) is grey and reads
// "n/a". Under the panels: a colour key and the caller's caption.
//
// Text is measured before the canvas is sized, so labels are never cut off at the image edge,
// and column labels are wrapped (at '/', at spaces, or at '\n' given by the caller) or set
// smaller so they never run into their neighbours. OpenCV's Hershey fonts are ASCII only; the
// degree sign "°" is drawn as a small ring and "∞" is written "inf".

#include <cmath>
#include <cstddef>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace cdp {

// A value and its interval (e.g. a 95% confidence interval); NaN: not known.
struct AdvantageCell {
  double value = NAN;
  double low = NAN;
  double high = NAN;
};

// True when the interval is known and lies wholly on one side of 0.
bool interval_excludes_zero(const AdvantageCell& cell);

// One heatmap: cells[row][column], its sizes those of `rows` and `columns`.
struct AdvantagePanel {
  std::string title;
  std::vector<std::string> rows, columns;
  std::vector<std::vector<AdvantageCell>> cells;
};

struct AdvantageFigureOptions {
  int cell_pixels = 56;  // side of a cell (at least 24)
  std::optional<double>
      limit;               // the colour scale's |max|; default: the largest |value| (at least 1)
  std::string caption;     // one line at the bottom; empty: none
  int panels_per_row = 0;  // 0: all panels in one row if up to 3, else 2 per row for 4, else 3
  std::string key_negative = "CDP faster";         // words at the blue end of the key; empty: none
  std::string key_positive = "CDP slower";         // words at the red end of the key; empty: none
  std::string key_marked = "interval excludes 0";  // what an outline means, in the key; empty: none
};

// Where things are in the figure, in image pixels.
struct AdvantageFigureLayout {
  cv::Size size;                // the whole image
  int cell_pixels = 0;          // side of a cell
  std::vector<cv::Rect> grids;  // each panel's heatmap, all its cells
  cv::Rect key;                 // the colour bar

  // The cell of a panel, row and column (not checked against the panel's sizes).
  cv::Rect cell(std::size_t panel, std::size_t row, std::size_t column) const;
};

// The colour-scale limit the figure will use: options.limit, or the largest |value| over all
// panels but at least 1. Throws std::invalid_argument for a limit that is not finite and > 0.
double advantage_limit(const std::vector<AdvantagePanel>& panels,
                       const AdvantageFigureOptions& options = {});

// The layout render_advantage_figure draws into. Throws std::invalid_argument when there are no
// panels, or when a panel's cells do not match its rows and columns or it has none (naming the
// panel).
AdvantageFigureLayout layout_advantage_figure(const std::vector<AdvantagePanel>& panels,
                                              const AdvantageFigureOptions& options = {});

// The figure as a BGR image; throws as layout_advantage_figure does.
cv::Mat render_advantage_figure(const std::vector<AdvantagePanel>& panels,
                                const AdvantageFigureOptions& options = {});

}  // namespace cdp
