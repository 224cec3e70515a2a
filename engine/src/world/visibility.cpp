#include "cdp/world/visibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace cdp {

bool line_of_sight(const Grid& grid, Cell from, Cell to) {
  // Amanatides-Woo traversal of the cells the segment between the two centres crosses, in exact
  // integer arithmetic. In units of one cell, the ray crosses its i-th vertical grid line at
  // t = (2i + 1) / (2|dx|) and its j-th horizontal one at t = (2j + 1) / (2|dy|); comparing
  // (2i + 1)|dy| with (2j + 1)|dx| orders the crossings without rounding.
  const int dx = to.col - from.col;
  const int dy = to.row - from.row;
  const int ax = std::abs(dx), ay = std::abs(dy);
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  Cell cur = from;
  int i = 0, j = 0;
  while (i < ax || j < ay) {
    const long lx = static_cast<long>(2 * i + 1) * ay;  // when the next vertical line is crossed
    const long ly = static_cast<long>(2 * j + 1) * ax;  // when the next horizontal line is crossed
    if (j >= ay || (i < ax && lx < ly)) {
      cur.col += sx;
      ++i;
    } else if (i >= ax || ly < lx) {
      cur.row += sy;
      ++j;
    } else {
      // Exactly through a corner: the two cells that only touch the ray there close it when
      // both are blocked.
      if (grid.blocked({cur.row, cur.col + sx}) && grid.blocked({cur.row + sy, cur.col}))
        return false;
      cur.col += sx;
      cur.row += sy;
      ++i;
      ++j;
    }
    if (cur == to) return true;
    if (grid.blocked(cur)) return false;
  }
  return true;
}

bool in_cone(const Pose& viewer, Cell to, const FieldOfView& fov) {
  if (to == viewer.cell) return true;
  const double dx = to.col - viewer.cell.col;
  const double dy =
      -(to.row - viewer.cell.row);  // rows grow downwards; angles grow counter-clockwise
  const double range2 = fov.range_cells * fov.range_cells;
  if (dx * dx + dy * dy > range2 + 1e-9) return false;
  if (fov.angle_degrees >= 360.0) return true;
  const double heading = heading_degrees(viewer.heading) * M_PI / 180.0;
  // The angle between the heading and the direction to the cell, by the dot product.
  const double cos_between =
      (dx * std::cos(heading) + dy * std::sin(heading)) / std::sqrt(dx * dx + dy * dy);
  const double cos_half = std::cos(fov.angle_degrees * M_PI / 360.0);
  return cos_between >= cos_half - 1e-9;
}

bool NodeSet::contains(int node) const { return table_->sees(from_, h_, node); }

std::vector<int> NodeSet::nodes() const {
  const VisibilityTable& t = *table_;
  const Cell at = t.cells_[static_cast<std::size_t>(from_)];
  std::vector<int> out;
  for (int r = std::max(0, at.row - t.reach_rows_);
       r <= std::min(t.rows_ - 1, at.row + t.reach_rows_); ++r) {
    for (int c = std::max(0, at.col - t.reach_cols_);
         c <= std::min(t.cols_ - 1, at.col + t.reach_cols_); ++c) {
      const int n = t.node_of_[static_cast<std::size_t>(r * t.cols_ + c)];
      if (n >= 0 && t.sees(from_, h_, n)) out.push_back(n);
    }
  }
  return out;
}

int NodeSet::count() const { return static_cast<int>(nodes().size()); }

VisibilityTable::VisibilityTable(const Grid& grid, const FieldOfView& fov,
                                 const std::vector<Cell>& nodes, const std::vector<int>& node_of)
    : rows_(grid.rows()), cols_(grid.cols()), node_of_(node_of), cells_(nodes) {
  // The window: the range rounded down, cut to the grid (an unlimited range holds the grid from
  // every cell).
  const double range = std::max(0.0, fov.range_cells);
  // (The range test's own slack, 1e-9, so that a cell at a range just short of a whole number
  // of cells, as 0.7 m / 0.1 m gives, stays in the window.)
  reach_rows_ = static_cast<int>(std::min<double>(std::floor(range + 1e-9), grid.rows() - 1));
  reach_cols_ = static_cast<int>(std::min<double>(std::floor(range + 1e-9), grid.cols() - 1));
  side_cols_ = 2 * reach_cols_ + 1;
  const auto bits =
      static_cast<std::size_t>(2 * reach_rows_ + 1) * static_cast<std::size_t>(side_cols_);
  words_ = (bits + 63) / 64;
  // An unlimited range on a large map: the windows hold the whole grid from every cell.
  constexpr std::size_t kMaxBytes = std::size_t{2} << 30;
  const std::size_t bytes = nodes.size() * words_ * sizeof(std::uint64_t);
  if (bytes > kMaxBytes) {
    throw std::invalid_argument("the view range (" + std::to_string(fov.range_cells) +
                                " cells) over " + std::to_string(nodes.size()) +
                                " playable cells would need " + std::to_string(bytes >> 20) +
                                " MiB of visibility (at most " + std::to_string(kMaxBytes >> 20) +
                                "): use a shorter range or larger cells");
  }
  const double range2 = fov.range_cells * fov.range_cells + 1e-9;
  const auto set = [](std::uint64_t* words, std::size_t bit) {
    words[bit >> 6] |= std::uint64_t{1} << (bit & 63);
  };
  // The cone per heading, from a viewer at the window's centre.
  cone_.assign(kHeadingCount * words_, 0);
  for (int h = 0; h < kHeadingCount; ++h) {
    for (int r = 0; r <= 2 * reach_rows_; ++r) {
      for (int c = 0; c < side_cols_; ++c) {
        const Pose viewer{{reach_rows_, reach_cols_}, static_cast<Heading>(h)};
        if (in_cone(viewer, {r, c}, fov))
          set(&cone_[static_cast<std::size_t>(h) * words_],
              static_cast<std::size_t>(r * side_cols_ + c));
      }
    }
  }
  // Line of sight within the range, per node.
  const std::size_t n = nodes.size();
  los_.assign(n * words_, 0);
  score_.assign(n, 0);
  for (std::size_t a = 0; a < n; ++a) {
    const Cell from = nodes[a];
    for (int r = std::max(0, from.row - reach_rows_);
         r <= std::min(rows_ - 1, from.row + reach_rows_); ++r) {
      for (int c = std::max(0, from.col - reach_cols_);
           c <= std::min(cols_ - 1, from.col + reach_cols_); ++c) {
        const int b = node_of_[static_cast<std::size_t>(r * cols_ + c)];
        if (b < 0) continue;
        const double dr = r - from.row, dc = c - from.col;
        if (dr * dr + dc * dc > range2) continue;
        if (b != static_cast<int>(a) && !line_of_sight(grid, from, {r, c})) continue;
        if (b != static_cast<int>(a)) ++score_[static_cast<std::size_t>(b)];
        set(&los_[a * words_], static_cast<std::size_t>((r - from.row + reach_rows_) * side_cols_ +
                                                        (c - from.col + reach_cols_)));
      }
    }
  }
}

}  // namespace cdp
