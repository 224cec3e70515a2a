#pragma once
// Shortest-path distances between playable cells, in steps (every move, straight or diagonal,
// takes one step of game time), by breadth-first search on the grid's moves.
//
// A map small enough keeps every pair in one table, computed once, so that the planner looks a
// distance up in O(1). On a larger map that table would grow with the square of its size (a
// 200 000-cell floor would need 80 GB), so the table keeps the rows asked for instead: the
// distances from one node to all, computed when first asked and kept in a cache of bounded
// size, the least recently used row going first. Distances are the same either way; only the
// cost of asking differs. Callers that ask many distances from one node take its row once
// (from()), and searches that need only what lies near go through search(), which stops as soon
// as they have it.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "cdp/world/grid.hpp"

namespace cdp {

// The distances from one node to every node. Holds its row alive while the cache moves on.
class DistanceRow {
 public:
  DistanceRow() = default;
  DistanceRow(const std::uint16_t* data, std::shared_ptr<const std::vector<std::uint16_t>> keep)
      : data_(data), keep_(std::move(keep)) {}
  std::uint16_t operator[](int node) const { return data_[static_cast<std::size_t>(node)]; }
  // The row by node; valid while this DistanceRow, or the table when it keeps all pairs, lives.
  const std::uint16_t* data() const { return data_; }

 private:
  const std::uint16_t* data_ = nullptr;
  std::shared_ptr<const std::vector<std::uint16_t>> keep_;
};

class DistanceTable {
 public:
  static constexpr std::uint16_t kUnreachable = std::numeric_limits<std::uint16_t>::max();
  // The largest table of all pairs a map keeps (N^2 16-bit entries: 8192 nodes), and the cache of
  // rows a larger map keeps instead.
  static constexpr std::size_t kAllPairsBytes = std::size_t{128} << 20;
  static constexpr std::size_t kRowCacheBytes = std::size_t{64} << 20;

  // nodes: the playable cells (see World); node_of maps a grid index to its node, or -1.
  // all_pairs_bytes: the most the table of all pairs may take (0: always rows on demand).
  DistanceTable(const Grid& grid, const std::vector<Cell>& nodes, const std::vector<int>& node_of,
                std::size_t all_pairs_bytes = kAllPairsBytes,
                std::size_t row_cache_bytes = kRowCacheBytes);

  // Distance between two nodes (dense indices), kUnreachable when there is no path. Without the
  // table of all pairs it reads a cached row of either node, or computes a's: put first the node
  // whose row is asked for again.
  std::uint16_t between(int a, int b) const {
    if (!table_.empty())
      return table_[static_cast<std::size_t>(a) * static_cast<std::size_t>(n_) +
                    static_cast<std::size_t>(b)];
    return between_by_rows(a, b);
  }
  // The distances from `source` to every node.
  DistanceRow from(int source) const;
  // The distances from `source` to a few nodes (out[k] for targets[k]): the table's, a cached
  // row's, or a search that stops at the farthest of them (for targets near the source; far
  // ones take the whole row, and cache it).
  void to_few(int source, std::span<const int> targets, std::span<std::uint16_t> out) const;

  // Whether b is fewer than `steps` steps from a: the table's, or a search of that radius.
  bool closer_than(int a, int b, int steps) const;

  // Breadth-first search from `sources` (at distance 0): calls visit(node, distance) once per
  // node in order of distance, up to max_distance, and stops as soon as visit returns false.
  // Costs what it visits, not the map's size. visit must not start another search.
  template <typename Visit>
  void search(std::span<const int> sources, int max_distance, Visit&& visit) const;

  int node_count() const { return n_; }
  bool all_pairs() const { return !table_.empty(); }
  // The bytes the table holds now (the cache's rows included).
  std::size_t bytes() const;

 private:
  // One thread's buffers for search(): a stamp per node instead of clearing, and the queue.
  struct Scratch {
    std::vector<std::uint32_t> mark;
    std::vector<std::uint16_t> dist;
    std::vector<int> queue;
    std::uint32_t stamp = 0;
  };
  static Scratch& scratch(int nodes);

  std::uint16_t between_by_rows(int a, int b) const;
  std::optional<DistanceRow> cached(int source) const;  // the cache's row, if it has one
  std::shared_ptr<const std::vector<std::uint16_t>> compute_row(int source) const;

  // Calls f(v) for each node one move from u. Nodes are numbered row-major, so the cells left
  // and right of a node's are the numbers next to its, and those of the row above and below
  // are next to the node right above or below it (which is playable whenever a move goes that
  // way: no move cuts a corner). Three small arrays instead of a list of up to eight neighbours
  // per node keep a search over a large map in the cache.
  template <typename F>
  void for_each_move(int u, F&& f) const {
    const auto k = static_cast<std::size_t>(u);
    const unsigned m = moves_[k];
    const int up = up_[k], down = down_[k];
    if (m & 1u) f(u + 1);       // E
    if (m & 2u) f(up + 1);      // NE
    if (m & 4u) f(up);          // N
    if (m & 8u) f(up - 1);      // NW
    if (m & 16u) f(u - 1);      // W
    if (m & 32u) f(down - 1);   // SW
    if (m & 64u) f(down);       // S
    if (m & 128u) f(down + 1);  // SE
  }

  int n_;
  std::vector<std::uint8_t> moves_;   // per node, its legal moves: bit a - 1 for action a
  std::vector<int> up_, down_;        // per node, the node right above and below (-1: none)
  std::vector<std::uint16_t> table_;  // all pairs, when the map is small enough

  // The rows kept on a larger map, least recently used last.
  std::size_t cache_rows_;
  mutable std::mutex mutex_;
  mutable std::list<int> recency_;
  struct Cached {
    std::shared_ptr<const std::vector<std::uint16_t>> row;
    std::list<int>::iterator place;
  };
  mutable std::unordered_map<int, Cached> cache_;
};

template <typename Visit>
void DistanceTable::search(std::span<const int> sources, int max_distance, Visit&& visit) const {
  max_distance = std::min(max_distance, kUnreachable - 1);  // what a distance's 16 bits hold
  Scratch& s = scratch(n_);
  const std::uint32_t stamp = s.stamp;
  std::size_t head = 0, tail = 0;
  for (int src : sources) {
    const auto u = static_cast<std::size_t>(src);
    if (s.mark[u] == stamp) continue;
    s.mark[u] = stamp;
    s.dist[u] = 0;
    s.queue[tail++] = src;
  }
  while (head < tail) {
    const int u = s.queue[head++];
    const int d = s.dist[static_cast<std::size_t>(u)];
    if (d > max_distance || !visit(u, d)) return;
    for_each_move(u, [&](int next) {
      const auto v = static_cast<std::size_t>(next);
      if (s.mark[v] == stamp) return;
      s.mark[v] = stamp;
      s.dist[v] = static_cast<std::uint16_t>(d + 1);
      s.queue[tail++] = next;
    });
  }
}

}  // namespace cdp
