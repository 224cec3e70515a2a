// The sensitivity-sweep figure: heatmap panels of paired differences on one diverging scale.
// Everything is laid out first (text measured with cv::getTextSize, the canvas sized from it),
// then drawn: per panel its title, column labels, row labels and cells, then the key and caption.

#include "cdp/io/advantage_figure.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string_view>

namespace cdp {

namespace {

constexpr char kDegree = '\x01';  // stands for "°" in printable text; drawn as a ring
constexpr int kMargin = 16;       // around the whole figure
constexpr int kLabelGap = 8;      // between a label and what it labels

const cv::Scalar kWhite(255, 255, 255), kInk(30, 30, 30), kMissing(190, 190, 190),
    kMissingInk(70, 70, 70);
const cv::Scalar kGridLine(215, 215, 215), kFrame(140, 140, 140);

// ColorBrewer's RdBu (BGR), from blue (most negative) through near white to red: diverging and
// readable by most colour-blind readers, unlike a blue-red ramp through purple.
constexpr std::array<std::array<double, 3>, 11> kDiverging{{{97, 48, 5},
                                                            {172, 102, 33},
                                                            {195, 147, 67},
                                                            {222, 197, 146},
                                                            {240, 229, 209},
                                                            {247, 247, 247},
                                                            {199, 219, 253},
                                                            {130, 165, 244},
                                                            {77, 96, 214},
                                                            {43, 24, 178},
                                                            {31, 0, 103}}};

struct Font {
  double scale = 0.45;
  int thickness = 1;
  int face = cv::FONT_HERSHEY_SIMPLEX;
};

// --- text -------------------------------------------------------------------------------------

// Hershey fonts draw printable ASCII only: keep "°" (as kDegree, drawn by hand), write "∞" as
// "inf", and show any other non-ASCII character as '?' rather than as garbage.
std::string printable(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (s.substr(i, 2) == "\xC2\xB0") {
      out += kDegree;
      i += 2;
    } else if (s.substr(i, 3) == "\xE2\x88\x9E") {
      out += "inf";
      i += 3;
    } else if (c < 0x80) {
      out += (c >= 0x20 || c == '\n') ? static_cast<char>(c) : ' ';
      ++i;
    } else {
      out += '?';
      for (++i; i < s.size() && (static_cast<unsigned char>(s[i]) & 0xC0) == 0x80;) ++i;
    }
  }
  return out;
}

// Hershey metrics do not depend on the string, so one measurement gives every line's height.
int ascent(Font f) {
  int base = 0;
  return cv::getTextSize("H", f.face, f.scale, f.thickness, &base).height;
}

int descent(Font f) {
  int base = 0;
  cv::getTextSize("H", f.face, f.scale, f.thickness, &base);
  return base;
}

int line_height(Font f) { return ascent(f) + descent(f) + std::max(2, ascent(f) / 3); }

int ring_radius(Font f) { return std::max(1, static_cast<int>(std::lround(ascent(f) * 0.2))); }

int ring_advance(Font f) { return 2 * ring_radius(f) + f.thickness + 2; }

int segment_width(const std::string& s, Font f) {
  if (s.empty()) return 0;
  int base = 0;
  return cv::getTextSize(s, f.face, f.scale, f.thickness, &base).width;
}

// The width of one line of printable text.
int text_width(const std::string& s, Font f) {
  int width = 0;
  std::size_t start = 0;
  for (std::size_t k = s.find(kDegree); k != std::string::npos;
       start = k + 1, k = s.find(kDegree, start)) {
    width += segment_width(s.substr(start, k - start), f) + ring_advance(f);
  }
  return width + segment_width(s.substr(start), f);
}

// One line of printable text with its baseline starting at `at`.
void put_text(cv::Mat& img, const std::string& s, cv::Point at, Font f, const cv::Scalar& colour) {
  std::size_t start = 0;
  const auto segment = [&](const std::string& part) {
    if (!part.empty())
      cv::putText(img, part, at, f.face, f.scale, colour, f.thickness, cv::LINE_AA);
    at.x += segment_width(part, f);
  };
  for (std::size_t k = s.find(kDegree); k != std::string::npos;
       start = k + 1, k = s.find(kDegree, start)) {
    segment(s.substr(start, k - start));
    const int r = ring_radius(f);
    cv::circle(img, {at.x + r + 1, at.y - ascent(f) + r}, r, colour, 1, cv::LINE_AA);
    at.x += ring_advance(f);
  }
  segment(s.substr(start));
}

void put_centred(cv::Mat& img, const std::string& s, int centre_x, int baseline, Font f,
                 const cv::Scalar& colour) {
  put_text(img, s, {centre_x - text_width(s, f) / 2, baseline}, f, colour);
}

std::vector<std::string> split(const std::string& s, char at, bool keep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t k = s.find(at); k != std::string::npos; start = k + 1, k = s.find(at, start)) {
    parts.push_back(s.substr(start, k - start + (keep ? 1 : 0)));
  }
  parts.push_back(s.substr(start));
  return parts;
}

// A label as lines: broken at '\n', after every '/' when `at_slash` (so that "90°/12" and
// "120°/inf" break alike), and at spaces wherever a line would be wider than `max_width`.
std::vector<std::string> wrap(const std::string& label, Font f, int max_width, bool at_slash) {
  std::vector<std::string> lines;
  for (const std::string& hard : split(label, '\n', false)) {
    for (const std::string& piece :
         at_slash ? split(hard, '/', true) : std::vector<std::string>{hard}) {
      std::string line;
      for (const std::string& word : split(piece, ' ', false)) {
        if (line.empty() || text_width(line + " " + word, f) > max_width) {
          if (!line.empty()) lines.push_back(line);
          line = word;
        } else {
          line += " " + word;
        }
      }
      if (!line.empty() || lines.empty()) lines.push_back(line);
    }
  }
  return lines;
}

// --- values and colours -----------------------------------------------------------------------

cv::Scalar diverging(double t) {
  const double pos = (std::clamp(t, -1.0, 1.0) + 1.0) * 5.0;
  const int i = std::min(9, static_cast<int>(pos));
  const double f = pos - i;
  const auto& a = kDiverging[static_cast<std::size_t>(i)];
  const auto& b = kDiverging[static_cast<std::size_t>(i + 1)];
  return {a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f};
}

// White text on dark and middling fills, dark text on light ones: dark text on a middling blue
// or red is the harder of the two to read.
cv::Scalar ink_on(const cv::Scalar& fill) {
  const double luminance = 0.114 * fill[0] + 0.587 * fill[1] + 0.299 * fill[2];
  return luminance < 160 ? kWhite : kInk;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  // A value that rounds to zero reads as zero, not "-0.0".
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

// A key tick: signed, so that either end reads as a direction, and a plain 0 between.
std::string tick_text(double t, int decimals) {
  return t == 0 ? "0" : (t > 0 ? "+" : "") + fixed(t, decimals);
}

int outline_thickness(int px) { return std::max(2, px / 20); }

void check(const std::vector<AdvantagePanel>& panels) {
  if (panels.empty()) throw std::invalid_argument("advantage figure: no panels");
  for (const AdvantagePanel& p : panels) {
    const std::string name = "advantage figure: panel '" + p.title + "'";
    if (p.rows.empty() || p.columns.empty()) {
      throw std::invalid_argument(name + " has no rows or no columns");
    }
    if (p.cells.size() != p.rows.size()) {
      throw std::invalid_argument(name + " has " + std::to_string(p.cells.size()) +
                                  " rows of cells for " + std::to_string(p.rows.size()) +
                                  " row labels");
    }
    for (std::size_t r = 0; r < p.rows.size(); ++r) {
      if (p.cells[r].size() != p.columns.size()) {
        throw std::invalid_argument(name + ": row '" + p.rows[r] + "' has " +
                                    std::to_string(p.cells[r].size()) + " cells for " +
                                    std::to_string(p.columns.size()) + " columns");
      }
    }
  }
}

bool any_missing(const std::vector<AdvantagePanel>& panels) {
  for (const AdvantagePanel& p : panels) {
    for (const auto& row : p.cells) {
      if (std::any_of(row.begin(), row.end(),
                      [](const AdvantageCell& c) { return std::isnan(c.value); }))
        return true;
    }
  }
  return false;
}

// --- layout -----------------------------------------------------------------------------------

struct PanelPlan {
  std::vector<std::vector<std::string>> column_lines;  // each column's label, as lines
  bool row_labels = false;  // false: the panel to the left labels the (same) rows
  int label_width = 0;      // the margin left of the grid for the row labels
  cv::Size box;             // title, labels and grid
  cv::Point origin;         // of the box
};

struct KeyPlan {
  int bar_height = 0;
  std::vector<double> ticks;
  int decimals = 1;
  int negative_x = 0, positive_x = 0;  // where the end words start
  int marked_x = 0, missing_x = 0;     // where the samples start; missing_x < 0: none
  int bottom = 0;                      // of the tick labels
};

struct Plan {
  int px = 0;
  double limit = 1;
  Font label, title, value, caption, columns;
  int title_height = 0, header_height = 0;  // the title line; title and column labels
  std::vector<PanelPlan> panels;
  KeyPlan key;
  int caption_baseline = 0;
  AdvantageFigureLayout layout;
};

// Column labels in the labels' font if they fit one line each, else broken at '/' and spaces;
// a line still wider than a cell sets every column label smaller, so neighbours never touch.
void plan_columns(const std::vector<AdvantagePanel>& panels, Plan& plan) {
  const int room = plan.px - 6;
  bool at_slash = false;
  plan.columns = plan.label;
  for (int attempt = 0; attempt < 8; ++attempt) {
    int widest = 0;
    for (std::size_t i = 0; i < panels.size(); ++i) {
      auto& lines = plan.panels[i].column_lines;
      lines.clear();
      for (const std::string& c : panels[i].columns) {
        lines.push_back(wrap(printable(c), plan.columns, room, at_slash));
        for (const std::string& l : lines.back())
          widest = std::max(widest, text_width(l, plan.columns));
      }
    }
    if (widest <= room) return;
    if (!at_slash) {
      at_slash = true;
    } else {
      plan.columns.scale *= std::max(0.5, 0.98 * room / widest);
    }
  }
}

int column_line_count(const Plan& plan) {
  std::size_t most = 1;
  for (const PanelPlan& pp : plan.panels) {
    for (const auto& lines : pp.column_lines) most = std::max(most, lines.size());
  }
  return static_cast<int>(most);
}

int panels_per_row(std::size_t n, const AdvantageFigureOptions& o) {
  if (o.panels_per_row > 0) return std::min(static_cast<int>(n), o.panels_per_row);
  return n <= 3 ? static_cast<int>(n) : n == 4 ? 2 : 3;
}

// Each panel's box; then boxes placed on a grid whose columns and rows fit their widest and
// tallest boxes. Returns the bottom-right corner of all panels.
cv::Point plan_panels(const std::vector<AdvantagePanel>& panels, const AdvantageFigureOptions& o,
                      Plan& plan) {
  const auto per_row = static_cast<std::size_t>(panels_per_row(panels.size(), o));
  const bool shared_rows = std::all_of(panels.begin(), panels.end(), [&](const AdvantagePanel& p) {
    return p.rows == panels[0].rows;
  });
  std::vector<int> widths(per_row, 0);
  std::vector<int> heights((panels.size() + per_row - 1) / per_row, 0);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    PanelPlan& pp = plan.panels[i];
    pp.row_labels = !shared_rows || i % per_row == 0;
    if (pp.row_labels) {
      for (const std::string& r : panels[i].rows)
        pp.label_width = std::max(pp.label_width, text_width(printable(r), plan.label));
      pp.label_width += kLabelGap;
    }
    const int grid_w = static_cast<int>(panels[i].columns.size()) * plan.px;
    const int grid_h = static_cast<int>(panels[i].rows.size()) * plan.px;
    pp.box = {std::max(pp.label_width + grid_w, text_width(printable(panels[i].title), plan.title)),
              plan.header_height + grid_h};
    widths[i % per_row] = std::max(widths[i % per_row], pp.box.width);
    heights[i / per_row] = std::max(heights[i / per_row], pp.box.height);
  }
  const int gap = std::max(28, plan.px / 2);
  cv::Point end(kMargin, kMargin);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    PanelPlan& pp = plan.panels[i];
    const auto col = i % per_row, row = i / per_row;
    pp.origin = {kMargin, kMargin};
    for (std::size_t c = 0; c < col; ++c) pp.origin.x += widths[c] + gap;
    for (std::size_t r = 0; r < row; ++r) pp.origin.y += heights[r] + gap;
    plan.layout.grids.emplace_back(pp.origin.x + pp.label_width, pp.origin.y + plan.header_height,
                                   static_cast<int>(panels[i].columns.size()) * plan.px,
                                   static_cast<int>(panels[i].rows.size()) * plan.px);
    end.x = std::max(end.x, pp.origin.x + widths[col]);
    end.y = std::max(end.y, pp.origin.y + heights[row]);
  }
  return end;
}

// The key, in one line under the panels: [negative words] [bar with ticks] [positive words],
// then an outlined sample cell with what it means, and a grey one if any value is missing.
// Returns the right end of the key.
int plan_key(const AdvantageFigureOptions& o, bool missing, int top, Plan& plan) {
  KeyPlan& k = plan.key;
  k.bar_height = std::max(14, plan.px / 3);
  k.decimals = plan.limit >= 1 ? 1 : 2;
  const int bar_w = std::max(240, 5 * plan.px);
  const double l = plan.limit;
  k.ticks = {-l, -l / 2, 0, l / 2, l};
  int widest_tick = 0;
  for (double t : k.ticks)
    widest_tick = std::max(widest_tick, text_width(tick_text(t, k.decimals), plan.label));
  if (widest_tick + kLabelGap > bar_w / 4) k.ticks = {-l, 0, l};  // too crowded for five
  // End ticks are centred on the bar's ends; keep them clear of the end words.
  const int end_gap = widest_tick / 2 + kLabelGap;
  const int sample_gap = 3 * kLabelGap;
  k.negative_x = kMargin;
  int x = kMargin + (o.key_negative.empty()
                         ? std::max(0, end_gap - kLabelGap)
                         : text_width(printable(o.key_negative), plan.label) + end_gap);
  plan.layout.key = cv::Rect(x, top, bar_w, k.bar_height);
  x += bar_w + end_gap;
  k.positive_x = x;
  if (!o.key_positive.empty()) x += text_width(printable(o.key_positive), plan.label);
  k.marked_x = -1;
  if (!o.key_marked.empty()) {
    k.marked_x = x + sample_gap;
    x = k.marked_x + k.bar_height + kLabelGap + text_width(printable(o.key_marked), plan.label);
  }
  k.missing_x = -1;
  if (missing) {
    k.missing_x = x + sample_gap;
    x = k.missing_x + k.bar_height + kLabelGap + text_width("n/a: no value", plan.label);
  }
  k.bottom = top + k.bar_height + 4 + line_height(plan.label);
  return x;
}

Plan plan_figure(const std::vector<AdvantagePanel>& panels, const AdvantageFigureOptions& o) {
  check(panels);
  Plan plan;
  plan.px = std::max(24, o.cell_pixels);
  plan.limit = advantage_limit(panels, o);
  plan.label = {std::clamp(plan.px / 130.0, 0.4, 0.6), 1};
  // Duplex strokes are doubled: bold without the blur of a thicker simplex line.
  plan.title = {plan.label.scale * 1.5, 1, cv::FONT_HERSHEY_DUPLEX};
  plan.value = {std::clamp(plan.px / 110.0, 0.35, 0.8), 1};
  plan.caption = {plan.label.scale * 1.05, 1};
  plan.panels.resize(panels.size());
  plan.layout.cell_pixels = plan.px;
  plan_columns(panels, plan);
  plan.title_height = line_height(plan.title);
  plan.header_height =
      plan.title_height + kLabelGap + column_line_count(plan) * line_height(plan.columns) + 4;
  const cv::Point end = plan_panels(panels, o, plan);
  int right =
      std::max(end.x, plan_key(o, any_missing(panels), end.y + std::max(28, plan.px / 2), plan));
  int bottom = plan.key.bottom;
  if (!o.caption.empty()) {
    plan.caption_baseline = bottom + kLabelGap + ascent(plan.caption);
    bottom = plan.caption_baseline + descent(plan.caption);
    right = std::max(right, kMargin + text_width(printable(o.caption), plan.caption));
  }
  plan.layout.size = {right + kMargin, bottom + kMargin};
  return plan;
}

// --- drawing ----------------------------------------------------------------------------------

void draw_header(cv::Mat& img, const AdvantagePanel& p, const PanelPlan& pp, const cv::Rect& grid,
                 const Plan& plan) {
  const std::string title = printable(p.title);
  const int w = text_width(title, plan.title);
  // Centred over the grid, but inside the panel's box when the title is the wider.
  const int x =
      std::clamp(grid.x + grid.width / 2 - w / 2, pp.origin.x, pp.origin.x + pp.box.width - w);
  put_text(img, title, {x, pp.origin.y + ascent(plan.title)}, plan.title, kInk);
  // Column labels sit on the grid: a label's last line just above it, earlier lines above that.
  const int step = line_height(plan.columns);
  for (std::size_t c = 0; c < pp.column_lines.size(); ++c) {
    const auto& lines = pp.column_lines[c];
    const int centre = grid.x + static_cast<int>(c) * plan.px + plan.px / 2;
    int baseline = grid.y - 4 - descent(plan.columns) - static_cast<int>(lines.size() - 1) * step;
    for (const std::string& line : lines) {
      put_centred(img, line, centre, baseline, plan.columns, kInk);
      baseline += step;
    }
  }
}

void draw_row_labels(cv::Mat& img, const AdvantagePanel& p, const cv::Rect& grid,
                     const Plan& plan) {
  for (std::size_t r = 0; r < p.rows.size(); ++r) {
    const std::string label = printable(p.rows[r]);
    const int baseline =
        grid.y + static_cast<int>(r) * plan.px + plan.px / 2 + ascent(plan.label) / 2;
    put_text(img, label, {grid.x - kLabelGap - text_width(label, plan.label), baseline}, plan.label,
             kInk);
  }
}

// An outline inside the cell, dark with a light inner line so that it shows on every fill.
void draw_outline(cv::Mat& img, const cv::Rect& cell, int px) {
  const int th = outline_thickness(px);
  const cv::Rect outer(cell.x + 1 + th / 2, cell.y + 1 + th / 2, cell.width - 2 - th,
                       cell.height - 2 - th);
  cv::rectangle(img, outer, kInk, th);
  const int in = 1 + th;
  cv::rectangle(img, cv::Rect(cell.x + in, cell.y + in, cell.width - 2 * in, cell.height - 2 * in),
                kWhite, 1);
}

void draw_cell(cv::Mat& img, const AdvantageCell& c, const cv::Rect& cell, const Plan& plan) {
  const bool missing = std::isnan(c.value);
  const cv::Scalar fill = missing ? kMissing : diverging(c.value / plan.limit);
  cv::rectangle(img, cell, fill, cv::FILLED);
  const bool marked = !missing && interval_excludes_zero(c);
  if (marked) draw_outline(img, cell, plan.px);
  const std::string text = missing ? "n/a" : fixed(c.value, 1);
  // Plain, not bold, when marked: Hershey strokes twice as thick blur digits this small.
  Font f = plan.value;
  const int room = plan.px - 2 * (outline_thickness(plan.px) + 4);
  if (const int w = text_width(text, f); w > room) f.scale *= static_cast<double>(room) / w;
  const int baseline = cell.y + (cell.height + ascent(f)) / 2;
  put_centred(img, text, cell.x + cell.width / 2, baseline, f,
              missing ? kMissingInk : ink_on(fill));
}

void draw_grid(cv::Mat& img, const AdvantagePanel& p, std::size_t index, const Plan& plan) {
  const cv::Rect grid = plan.layout.grids[index];
  // The grid lines are what each cell, inset by a pixel at its left and top, leaves showing, so
  // no line ever crosses an outline or a value.
  cv::rectangle(img, grid, kGridLine, cv::FILLED);
  for (std::size_t r = 0; r < p.rows.size(); ++r) {
    for (std::size_t c = 0; c < p.columns.size(); ++c) {
      const cv::Rect cell = plan.layout.cell(index, r, c);
      draw_cell(img, p.cells[r][c],
                cv::Rect(cell.x + 1, cell.y + 1, cell.width - 1, cell.height - 1), plan);
    }
  }
  cv::rectangle(img, grid, kFrame, 1);
}

void draw_key(cv::Mat& img, const AdvantageFigureOptions& o, const Plan& plan) {
  const KeyPlan& k = plan.key;
  const cv::Rect bar = plan.layout.key;
  for (int x = 0; x < bar.width; ++x) {
    const double t = 2.0 * (x + 0.5) / bar.width - 1.0;
    cv::line(img, {bar.x + x, bar.y}, {bar.x + x, bar.y + bar.height - 1}, diverging(t), 1);
  }
  cv::rectangle(img, bar, kFrame, 1);
  const int tick_baseline = bar.y + bar.height + 4 + ascent(plan.label);
  for (double t : k.ticks) {
    const int x =
        bar.x + static_cast<int>(std::lround((t / plan.limit + 1.0) / 2.0 * (bar.width - 1)));
    cv::line(img, {x, bar.y + bar.height - 4}, {x, bar.y + bar.height + 2}, kInk, 1);
    put_centred(img, tick_text(t, k.decimals), x, tick_baseline, plan.label, kInk);
  }
  const int word_baseline = bar.y + (bar.height + ascent(plan.label)) / 2;
  put_text(img, printable(o.key_negative), {k.negative_x, word_baseline}, plan.label, kInk);
  put_text(img, printable(o.key_positive), {k.positive_x, word_baseline}, plan.label, kInk);
  const int side = k.bar_height;
  if (k.marked_x >= 0) {
    const cv::Rect sample(k.marked_x, bar.y, side, side);
    cv::rectangle(img, sample, diverging(0), cv::FILLED);
    draw_outline(img, sample, plan.px);
    put_text(img, printable(o.key_marked), {k.marked_x + side + kLabelGap, word_baseline},
             plan.label, kInk);
  }
  if (k.missing_x >= 0) {
    cv::rectangle(img, cv::Rect(k.missing_x, bar.y, side, side), kMissing, cv::FILLED);
    put_text(img, "n/a: no value", {k.missing_x + side + kLabelGap, word_baseline}, plan.label,
             kInk);
  }
}

}  // namespace

bool interval_excludes_zero(const AdvantageCell& c) {
  if (std::isnan(c.low) || std::isnan(c.high)) return false;
  return (c.low > 0 && c.high > 0) || (c.low < 0 && c.high < 0);
}

cv::Rect AdvantageFigureLayout::cell(std::size_t panel, std::size_t row, std::size_t column) const {
  const cv::Rect& g = grids.at(panel);
  return {g.x + static_cast<int>(column) * cell_pixels, g.y + static_cast<int>(row) * cell_pixels,
          cell_pixels, cell_pixels};
}

double advantage_limit(const std::vector<AdvantagePanel>& panels, const AdvantageFigureOptions& o) {
  if (o.limit) {
    if (!std::isfinite(*o.limit) || *o.limit <= 0) {
      throw std::invalid_argument("advantage figure: the colour limit must be finite and > 0");
    }
    return *o.limit;
  }
  double largest =
      1;  // at least 1, so that a sweep of near-zero differences is not all deep colour
  for (const AdvantagePanel& p : panels) {
    for (const auto& row : p.cells) {
      for (const AdvantageCell& c : row) {
        if (std::isfinite(c.value)) largest = std::max(largest, std::abs(c.value));
      }
    }
  }
  return largest;
}

AdvantageFigureLayout layout_advantage_figure(const std::vector<AdvantagePanel>& panels,
                                              const AdvantageFigureOptions& options) {
  return plan_figure(panels, options).layout;
}

cv::Mat render_advantage_figure(const std::vector<AdvantagePanel>& panels,
                                const AdvantageFigureOptions& options) {
  const Plan plan = plan_figure(panels, options);
  cv::Mat img(plan.layout.size, CV_8UC3, kWhite);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const cv::Rect grid = plan.layout.grids[i];
    draw_header(img, panels[i], plan.panels[i], grid, plan);
    if (plan.panels[i].row_labels) draw_row_labels(img, panels[i], grid, plan);
    draw_grid(img, panels[i], i, plan);
  }
  draw_key(img, options, plan);
  if (!options.caption.empty()) {
    put_text(img, printable(options.caption), {kMargin, plan.caption_baseline}, plan.caption, kInk);
  }
  return img;
}

}  // namespace cdp
