#pragma once
// Shortest-path distances between every pair of playable cells, in steps (every move, straight
// or diagonal, takes one step of game time). Computed once per map by a breadth-first search
// from every cell; the planner looks them up in O(1) millions of times per decision.

#include <cstdint>
#include <limits>
#include <vector>

#include "cdp/world/grid.hpp"

namespace cdp {

class DistanceTable {
 public:
  static constexpr std::uint16_t kUnreachable = std::numeric_limits<std::uint16_t>::max();

  // nodes: the playable cells (see World); node_of maps a grid index to its node, or -1.
  DistanceTable(const Grid& grid, const std::vector<Cell>& nodes, const std::vector<int>& node_of);

  // Distance between two nodes (dense indices), kUnreachable when there is no path.
  std::uint16_t between(int a, int b) const {
    return table_[static_cast<std::size_t>(a) * static_cast<std::size_t>(n_) +
                  static_cast<std::size_t>(b)];
  }
  int node_count() const { return n_; }

 private:
  int n_;
  std::vector<std::uint16_t> table_;
};

}  // namespace cdp
