#include "cdp/world/visibility.hpp"

#include <bit>
#include <cmath>
#include <cstdlib>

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

int NodeSet::count() const {
  int n = 0;
  for (std::size_t w = 0; w < (static_cast<std::size_t>(size_) + 63) / 64; ++w)
    n += std::popcount(words_[w]);
  return n;
}

VisibilityTable::VisibilityTable(const Grid& grid, const FieldOfView& fov,
                                 const std::vector<Cell>& nodes)
    : nodes_(static_cast<int>(nodes.size())), words_((nodes.size() + 63) / 64) {
  const int n = nodes_;
  bits_.assign(static_cast<std::size_t>(n) * kHeadingCount * words_, 0);
  score_.assign(static_cast<std::size_t>(n), 0);
  const double range2 = fov.range_cells * fov.range_cells + 1e-9;
  for (int a = 0; a < n; ++a) {
    const Cell from = nodes[static_cast<std::size_t>(a)];
    for (int b = 0; b < n; ++b) {
      const Cell to = nodes[static_cast<std::size_t>(b)];
      const double dr = to.row - from.row, dc = to.col - from.col;
      if (dr * dr + dc * dc > range2) continue;
      if (a != b && !line_of_sight(grid, from, to)) continue;
      if (a != b) ++score_[static_cast<std::size_t>(b)];
      for (int h = 0; h < kHeadingCount; ++h) {
        if (in_cone({from, static_cast<Heading>(h)}, to, fov)) {
          bits_[(static_cast<std::size_t>(a) * kHeadingCount + static_cast<std::size_t>(h)) *
                    words_ +
                (static_cast<std::size_t>(b) >> 6)] |= std::uint64_t{1} << (b & 63);
        }
      }
    }
  }
}

}  // namespace cdp
