#pragma once
// Who sees what. Line of sight is a ray cast on the raster from cell centre to cell centre;
// walls and objects stop it. A viewer sees a cell when the cell is in its forward cone (angle
// and range from the map) and in line of sight. The visible set of every (cell, heading) is
// precomputed, so "does the seeker see the hider" is one bit test.
//
// Where a ray passes exactly through a grid corner, it slips between the two cells that meet
// there only if at least one of them is free: two blocked cells touching at a corner are a
// closed wall (no seeing through diagonal gaps), while a ray grazing one box corner passes.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "cdp/world/grid.hpp"
#include "cdp/world/map.hpp"

namespace cdp {

// True when nothing blocked lies strictly between the two cells' centres. The end cells
// themselves are not tested, so a viewer can see a wall cell's face.
bool line_of_sight(const Grid& grid, Cell from, Cell to);

// True when `to` lies inside the cone of a viewer at `viewer` (range and angle only, no walls).
// The viewer's own cell is always inside. Edges count as inside.
bool in_cone(const Pose& viewer, Cell to, const FieldOfView& fov);

class VisibilityTable;

// The nodes a viewer on one node facing one heading sees: a view of the table, not a copy.
class NodeSet {
 public:
  NodeSet(const VisibilityTable& table, int from, Heading h) : table_(&table), from_(from), h_(h) {}
  bool contains(int node) const;
  int count() const;
  // The nodes in the set, in ascending order (row-major, as node numbers are).
  std::vector<int> nodes() const;

 private:
  const VisibilityTable* table_;
  int from_;
  Heading h_;
};

// Visible sets are stored per node within its window: the square of side 2R + 1 around it (R the
// view range rounded down, each side cut to what the grid can hold), a bit per cell in line of
// sight and within the range, and, apart, one bit mask per heading of the window's cells inside
// the cone. A viewer sees no farther than the range, so the window holds every cell it may see;
// the cone depends on the offset alone, so one mask per heading serves every node. The memory is
// N (2R + 1)^2 bits, linear in the map's size, where a bit per pair of nodes would be N^2.
class VisibilityTable {
 public:
  VisibilityTable(const Grid& grid, const FieldOfView& fov, const std::vector<Cell>& nodes,
                  const std::vector<int>& node_of);

  // The nodes a viewer on node `from` facing `h` sees (its own node included).
  NodeSet visible(int from, Heading h) const { return {*this, from, h}; }
  bool sees(int from, Heading h, int target) const {
    const Cell a = cells_[static_cast<std::size_t>(from)];
    const Cell b = cells_[static_cast<std::size_t>(target)];
    const int dr = b.row - a.row + reach_rows_, dc = b.col - a.col + reach_cols_;
    if (dr < 0 || dr > 2 * reach_rows_ || dc < 0 || dc > 2 * reach_cols_) return false;
    const auto bit = static_cast<std::size_t>(dr * side_cols_ + dc);
    const std::uint64_t mask = std::uint64_t{1} << (bit & 63);
    return (los_[static_cast<std::size_t>(from) * words_ + (bit >> 6)] & mask) &&
           (cone_[static_cast<std::size_t>(h) * words_ + (bit >> 6)] & mask);
  }

  // Whether `target` is in line of sight of a viewer on `from` and within the range, whatever
  // way the viewer faces.
  bool in_sight(int from, int target) const {
    const Cell a = cells_[static_cast<std::size_t>(from)];
    const Cell b = cells_[static_cast<std::size_t>(target)];
    const int dr = b.row - a.row + reach_rows_, dc = b.col - a.col + reach_cols_;
    if (dr < 0 || dr > 2 * reach_rows_ || dc < 0 || dc > 2 * reach_cols_) return false;
    const auto bit = static_cast<std::size_t>(dr * side_cols_ + dc);
    return (los_[static_cast<std::size_t>(from) * words_ + (bit >> 6)] >> (bit & 63)) & 1u;
  }
  // Which of the cells (row, col0 + k), k < len <= 57, a viewer on node `from` facing `h` sees:
  // bit k for each. A run of a row at once, for the planner's square of cells.
  std::uint64_t sees_run(int from, Heading h, int row, int col0, int len) const {
    const Cell a = cells_[static_cast<std::size_t>(from)];
    const int dr = row - a.row + reach_rows_;
    if (dr < 0 || dr > 2 * reach_rows_) return 0;
    const int c0 = col0 - a.col + reach_cols_;  // the run's first cell in the window
    const int lo = std::max(0, c0), hi = std::min(2 * reach_cols_, c0 + len - 1);
    if (lo > hi) return 0;
    const auto bit = static_cast<std::size_t>(dr * side_cols_ + lo);
    const int n = hi - lo + 1;
    const std::uint64_t seen = bits_at(&los_[static_cast<std::size_t>(from) * words_], bit, n) &
                               bits_at(&cone_[static_cast<std::size_t>(h) * words_], bit, n);
    return seen << (lo - c0);
  }

  // The paper's per-node visibility score: how many other nodes have this node in line of sight
  // within the view range (whatever way they face). Low scores mark occluded places.
  int score(int node) const { return score_[static_cast<std::size_t>(node)]; }

  // The window's reach in rows and columns (R, or less where the grid is smaller).
  int reach_rows() const { return reach_rows_; }
  int reach_cols() const { return reach_cols_; }
  // The bytes the table holds.
  std::size_t bytes() const {
    return (los_.size() + cone_.size()) * sizeof(std::uint64_t) + score_.size() * sizeof(int);
  }

 private:
  friend class NodeSet;
  // n <= 57 bits of a bit array from `bit` on, which lie in the array.
  static std::uint64_t bits_at(const std::uint64_t* words, std::size_t bit, int n) {
    const std::size_t w = bit >> 6;
    const unsigned off = bit & 63;
    std::uint64_t v = words[w] >> off;
    if (off + static_cast<unsigned>(n) > 64) v |= words[w + 1] << (64 - off);
    return v & ((std::uint64_t{1} << n) - 1);
  }
  int rows_ = 0, cols_ = 0;   // the grid's
  std::vector<int> node_of_;  // grid index -> node, -1 where none (the world's)
  std::vector<Cell> cells_;   // per node
  int reach_rows_ = 0, reach_cols_ = 0, side_cols_ = 1;
  std::size_t words_ = 0;            // per window
  std::vector<std::uint64_t> los_;   // per node, its window: in line of sight and range
  std::vector<std::uint64_t> cone_;  // per heading, the window's cells in the cone
  std::vector<int> score_;
};

}  // namespace cdp
