#include "cdp/world/distances.hpp"

#include <stdexcept>
#include <string>

#include "cdp/world/map.hpp"

namespace cdp {

DistanceTable::DistanceTable(const Grid& grid, const std::vector<Cell>& nodes,
                             const std::vector<int>& node_of)
    : n_(static_cast<int>(nodes.size())) {
  if (nodes.size() >= kUnreachable) {
    throw std::invalid_argument("the distance table holds at most " +
                                std::to_string(kUnreachable - 1) + " cells, not " +
                                std::to_string(nodes.size()) + " (maps are limited to " +
                                std::to_string(kMaxPlayableCells) + " playable cells)");
  }
  const auto n = static_cast<std::size_t>(n_);
  table_.assign(n * n, kUnreachable);
  // Neighbour lists once, so that the n breadth-first searches touch only node indices.
  std::vector<std::vector<int>> neighbours(n);
  for (std::size_t a = 0; a < n; ++a) {
    for (Action act : kAllActions) {
      if (!is_move(act) || !grid.is_legal(nodes[a], act)) continue;
      const Cell to = Grid::apply({nodes[a], Heading::E}, act).cell;
      const int b = node_of[static_cast<std::size_t>(grid.index(to))];
      if (b >= 0) neighbours[a].push_back(b);
    }
  }
  std::vector<int> queue(n);
  for (std::size_t src = 0; src < n; ++src) {
    std::uint16_t* row = &table_[src * n];
    row[src] = 0;
    std::size_t head = 0, tail = 0;
    queue[tail++] = static_cast<int>(src);
    while (head < tail) {
      const int u = queue[head++];
      const auto next = static_cast<std::uint16_t>(row[u] + 1);
      for (int v : neighbours[static_cast<std::size_t>(u)]) {
        if (row[v] == kUnreachable) {
          row[v] = next;
          queue[tail++] = v;
        }
      }
    }
  }
}

}  // namespace cdp
