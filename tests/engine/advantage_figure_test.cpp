// The sensitivity-sweep figure. Cells are found through the figure's layout and judged by their
// fill: the median colour of the cell's inside, which the value written at its centre and an
// outline along its edge do not change. Colours are compared by hue (bluish, reddish, grey)
// rather than asserted exactly, since the palette is a matter of taste and free to change.

#include "cdp/io/advantage_figure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "cdp/io/render.hpp"

namespace cdp {
namespace {

AdvantagePanel panel(std::string title, std::vector<std::vector<double>> values) {
  AdvantagePanel p;
  p.title = std::move(title);
  for (std::size_t r = 0; r < values.size(); ++r) {
    p.rows.push_back("row " + std::to_string(r));
    std::vector<AdvantageCell> row;
    for (double v : values[r]) row.push_back({v, v - 10, v + 10});  // intervals across 0: unmarked
    p.cells.push_back(row);
  }
  for (std::size_t c = 0; c < values.front().size(); ++c)
    p.columns.push_back("c" + std::to_string(c));
  return p;
}

// The median of each channel over the cell's inside, clear of its edge.
cv::Vec3b fill(const cv::Mat& img, const cv::Rect& cell) {
  const int in = cell.width / 6;
  const cv::Mat inside =
      img(cv::Rect(cell.x + in, cell.y + in, cell.width - 2 * in, cell.height - 2 * in));
  cv::Vec3b out;
  for (int ch = 0; ch < 3; ++ch) {
    std::vector<unsigned char> v;
    for (int y = 0; y < inside.rows; ++y) {
      for (int x = 0; x < inside.cols; ++x) v.push_back(inside.at<cv::Vec3b>(y, x)[ch]);
    }
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    out[ch] = v[v.size() / 2];
  }
  return out;
}

// BGR: blue well above red, and the other way round.
bool bluish(const cv::Vec3b& c) { return c[0] > c[2] + 40; }
bool reddish(const cv::Vec3b& c) { return c[2] > c[0] + 40; }
bool near_white(const cv::Vec3b& c) { return c[0] > 235 && c[1] > 235 && c[2] > 235; }
bool grey(const cv::Vec3b& c) {
  const auto [lo, hi] = std::minmax({c[0], c[1], c[2]});
  return hi - lo < 12 && hi < 225 && lo > 100;
}

struct Figure {
  cv::Mat image;
  AdvantageFigureLayout layout;
};

Figure draw(const std::vector<AdvantagePanel>& panels, const AdvantageFigureOptions& o = {}) {
  return {render_advantage_figure(panels, o), layout_advantage_figure(panels, o)};
}

TEST(AdvantageFigure, ColoursSayWhichSeekerIsFaster) {
  const Figure f = draw({panel("map", {{-4.0, 0.0, 4.0, NAN}})});
  ASSERT_EQ(f.image.size(), f.layout.size);
  EXPECT_TRUE(bluish(fill(f.image, f.layout.cell(0, 0, 0))));
  EXPECT_TRUE(near_white(fill(f.image, f.layout.cell(0, 0, 1))));
  EXPECT_TRUE(reddish(fill(f.image, f.layout.cell(0, 0, 2))));
  const cv::Vec3b missing = fill(f.image, f.layout.cell(0, 0, 3));
  EXPECT_TRUE(grey(missing));
  EXPECT_FALSE(near_white(missing));
}

TEST(AdvantageFigure, StrongerDifferencesAreDeeperColours) {
  const Figure f = draw({panel("map", {{-1.0, -4.0, 1.0, 4.0}})});
  EXPECT_GT(fill(f.image, f.layout.cell(0, 0, 0))[2], fill(f.image, f.layout.cell(0, 0, 1))[2]);
  EXPECT_GT(fill(f.image, f.layout.cell(0, 0, 2))[0], fill(f.image, f.layout.cell(0, 0, 3))[0]);
}

TEST(AdvantageFigure, OneScaleForAllPanels) {
  // Alone, 3 is panel a's extreme; beside panel b it is half of b's 6, and must look it in both.
  const Figure both = draw({panel("a", {{3.0}}), panel("b", {{3.0, 6.0}})});
  const Figure alone = draw({panel("a", {{3.0}})});
  EXPECT_EQ(fill(both.image, both.layout.cell(0, 0, 0)),
            fill(both.image, both.layout.cell(1, 0, 0)));
  EXPECT_NE(fill(both.image, both.layout.cell(0, 0, 0)),
            fill(alone.image, alone.layout.cell(0, 0, 0)));
  EXPECT_DOUBLE_EQ(advantage_limit({panel("a", {{3.0}}), panel("b", {{-6.0, NAN}})}), 6.0);
  EXPECT_DOUBLE_EQ(advantage_limit({panel("a", {{0.2, -0.5}})}), 1.0);  // at least 1
}

TEST(AdvantageFigure, AGivenLimitSetsTheScale) {
  const std::vector<AdvantagePanel> panels{panel("map", {{6.0, 20.0}})};
  AdvantageFigureOptions wide;
  wide.limit = 12.0;
  AdvantageFigureOptions tight;
  tight.limit = 6.0;
  const Figure w = draw(panels, wide), t = draw(panels, tight);
  // 6 is half-way at a limit of 12, so paler (more blue in it) than at a limit of 6.
  EXPECT_GT(fill(w.image, w.layout.cell(0, 0, 0))[0], fill(t.image, t.layout.cell(0, 0, 0))[0]);
  // Beyond the limit a value keeps the limit's colour.
  EXPECT_EQ(fill(t.image, t.layout.cell(0, 0, 0)), fill(t.image, t.layout.cell(0, 0, 1)));
  AdvantageFigureOptions bad;
  bad.limit = 0.0;
  EXPECT_THROW(render_advantage_figure(panels, bad), std::invalid_argument);
}

TEST(AdvantageFigure, IntervalsThatExcludeZeroAreMarked) {
  AdvantagePanel p = panel("map", {{-3.0, -3.0, 6.0}});
  p.cells[0][0] = {-3.0, -5.0, -1.0};  // excludes 0
  p.cells[0][1] = {-3.0, -5.0, 1.0};   // includes 0
  EXPECT_TRUE(interval_excludes_zero(p.cells[0][0]));
  EXPECT_FALSE(interval_excludes_zero(p.cells[0][1]));
  EXPECT_TRUE(interval_excludes_zero({2.0, 0.5, 3.0}));
  EXPECT_FALSE(interval_excludes_zero({2.0, 0.0, 3.0}));
  EXPECT_FALSE(interval_excludes_zero({2.0, NAN, NAN}));
  const Figure f = draw({p});
  const cv::Rect marked = f.layout.cell(0, 0, 0), plain = f.layout.cell(0, 0, 1);
  EXPECT_GT(cv::norm(f.image(marked), f.image(plain), cv::NORM_L1), 0.0);
  EXPECT_EQ(fill(f.image, marked), fill(f.image, plain));  // the colour still tells the value
  // The mark runs along the edge: darker there than the same spot of the unmarked cell.
  const cv::Point edge(3, marked.height / 4);
  const cv::Vec3b m = f.image.at<cv::Vec3b>(marked.tl() + edge),
                  u = f.image.at<cv::Vec3b>(plain.tl() + edge);
  EXPECT_LT(m[0] + m[1] + m[2], u[0] + u[1] + u[2] - 150);
}

// A panel of rows x columns values, all different.
AdvantagePanel grid(const std::string& title, int rows, int columns) {
  std::vector<std::vector<double>> values(static_cast<std::size_t>(rows));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c)
      values[static_cast<std::size_t>(r)].push_back(0.5 * r - 0.3 * c);
  }
  return panel(title, values);
}

TEST(AdvantageFigure, GrowsWithPanelsRowsAndColumns) {
  // Without the key's words the key is narrower than the panels, which then set the width.
  AdvantageFigureOptions o;
  o.key_negative = o.key_positive = o.key_marked = "";
  const auto size = [&](const std::vector<AdvantagePanel>& panels) {
    return draw(panels, o).image.size();
  };
  const cv::Size one = size({grid("a", 3, 6)});
  const cv::Size two = size({grid("a", 3, 6), grid("b", 3, 6)});
  EXPECT_GT(two.width, one.width);
  EXPECT_GT(size({grid("a", 4, 6)}).height, one.height);
  EXPECT_GT(size({grid("a", 3, 7)}).width, one.width);
  // Four panels wrap onto a second row of panels rather than one ever wider row.
  const Figure f = draw(std::vector<AdvantagePanel>(4, grid("a", 3, 6)), o);
  EXPECT_GT(f.image.rows, two.height);
  EXPECT_EQ(f.image.cols, two.width);
  EXPECT_EQ(f.layout.grids[0].y, f.layout.grids[1].y);
  EXPECT_GT(f.layout.grids[2].y, f.layout.grids[0].y + f.layout.grids[0].height);
}

TEST(AdvantageFigure, BadInputThrows) {
  EXPECT_THROW(render_advantage_figure({}), std::invalid_argument);
  AdvantagePanel short_row = panel("crossroad", {{1.0, 2.0}, {3.0, 4.0}});
  short_row.cells[1].pop_back();
  AdvantagePanel missing_row = panel("large-sparse-room", {{1.0, 2.0}, {3.0, 4.0}});
  missing_row.rows.push_back("extra");
  for (const AdvantagePanel& bad : {short_row, missing_row}) {
    try {
      render_advantage_figure({panel("fine", {{1.0}}), bad});
      ADD_FAILURE() << "no exception for " << bad.title;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad.title), std::string::npos) << e.what();
    }
  }
}

// Nothing is cut off: the figure's edges stay blank however long the labels, and every panel's
// grid lies inside the image, clear of every other.
TEST(AdvantageFigure, LongTextFitsInside) {
  AdvantagePanel p =
      panel("a rather long map name for so small a panel", {{1.0, -2.0}, {0.5, NAN}});
  p.rows[1] = "a very long row label, longer than the whole grid is wide";
  p.columns = {"120°/∞", "a long column label that must wrap"};
  AdvantageFigureOptions o;
  o.caption = "a caption that is longer than all the panels and the key together, to see it fit in";
  const Figure f = draw({p, p, p}, o);
  const cv::Rect image({0, 0}, f.image.size());
  for (const cv::Rect& edge :
       {cv::Rect(0, 0, image.width, 4), cv::Rect(0, image.height - 4, image.width, 4),
        cv::Rect(0, 0, 4, image.height), cv::Rect(image.width - 4, 0, 4, image.height)}) {
    EXPECT_EQ(cv::countNonZero(f.image(edge).reshape(1) != 255), 0);
  }
  for (std::size_t i = 0; i < f.layout.grids.size(); ++i) {
    EXPECT_EQ(f.layout.grids[i] & image, f.layout.grids[i]);
    for (std::size_t j = i + 1; j < f.layout.grids.size(); ++j)
      EXPECT_TRUE((f.layout.grids[i] & f.layout.grids[j]).empty());
  }
}

// A sweep like the study's: 4 maps, 8 variants, view angle x view range.
std::vector<AdvantagePanel> example_sweep() {
  const std::vector<std::string> maps{"small-dense-room", "medium-dense-room", "large-sparse-room",
                                      "crossroad"};
  const std::vector<std::string> rows{
      "base",    "catch: same cell or swap", "evade at spot", "likelihood: action", "lambda 1:0.5",
      "theta 5", "cone penalty off",         "noise 0.1"};
  std::vector<std::string> columns;
  for (const char* angle : {"60°", "90°", "120°"}) {
    for (const char* range : {"8", "12", "∞"}) columns.push_back(std::string(angle) + "/" + range);
  }
  std::vector<AdvantagePanel> panels;
  for (std::size_t m = 0; m < maps.size(); ++m) {
    AdvantagePanel p{maps[m], rows, columns, {}};
    for (std::size_t r = 0; r < rows.size(); ++r) {
      std::vector<AdvantageCell> row;
      for (std::size_t c = 0; c < columns.size(); ++c) {
        // Made up but shaped like a sweep: the CDP seeker gains most on the small dense map and
        // with narrow, short cones, and loses a little on the open crossroad; some variants shift
        // it.
        const double angle = static_cast<double>(c / 3), range = static_cast<double>(c % 3);
        const double shift = std::array{0.0, 0.8, -0.6, 1.5, -0.3, 0.4, 2.0, 1.1}[r];
        const double v =
            std::clamp(-5.5 + 2.2 * static_cast<double>(m) + 0.9 * angle + 0.6 * range + shift +
                           std::sin(2.3 * static_cast<double>(r) + 1.1 * static_cast<double>(c) +
                                    static_cast<double>(m)),
                       -6.0, 6.0);
        const double half = 1.4 + 0.45 * static_cast<double>((r * 7 + c * 3 + m) % 6);
        row.push_back({v, v - half, v + half});
      }
      p.cells.push_back(row);
    }
    panels.push_back(p);
  }
  panels[3].cells[7][8] = {};  // a setting that did not run
  return panels;
}

TEST(AdvantageFigure, WritesTheExampleSweep) {
  AdvantageFigureOptions o;
  o.caption = "CDP minus Baseline 2, mean steps to catch; outlined: 95% CI excludes 0";
  const std::vector<AdvantagePanel> panels = example_sweep();
  const Figure f = draw(panels, o);
  const std::filesystem::path file = "advantage_figure_example.png";
  write_png(f.image, file);
  const cv::Mat back = cv::imread(file.string());
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.size(), f.image.size());
  EXPECT_EQ(f.layout.grids.size(), 4u);
  // Rows are labelled once per row of panels, so the right-hand panels sit close to the left.
  EXPECT_LT(f.layout.grids[1].x - (f.layout.grids[0].x + f.layout.grids[0].width),
            f.layout.grids[0].x);
  EXPECT_TRUE(grey(fill(f.image, f.layout.cell(3, 7, 8))));
}

}  // namespace
}  // namespace cdp
