#include "cdp/world/distances.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include "cdp/world/map.hpp"

namespace cdp {

DistanceTable::DistanceTable(const Grid& grid, const std::vector<Cell>& nodes,
                             const std::vector<int>& node_of, std::size_t all_pairs_bytes,
                             std::size_t row_cache_bytes)
    : n_(static_cast<int>(nodes.size())) {
  const auto n = static_cast<std::size_t>(n_);
  moves_.resize(n);
  up_.assign(n, -1);
  down_.assign(n, -1);
  for (std::size_t a = 0; a < n; ++a) {
    const Cell c = nodes[a];
    const auto node_at = [&](int row, int col) {
      return grid.in_bounds({row, col}) ? node_of[static_cast<std::size_t>(grid.index({row, col}))]
                                        : -1;
    };
    up_[a] = node_at(c.row - 1, c.col);
    down_[a] = node_at(c.row + 1, c.col);
    moves_[a] = static_cast<std::uint8_t>(grid.legal_mask(grid.index(c)) >> 1);
  }
  // The moves as for_each_move reads them must be the grid's: check it once.
  for (std::size_t a = 0; a < n; ++a) {
    std::array<int, kActionCount> derived{}, listed{};
    std::size_t nd = 0, nl = 0;
    for_each_move(static_cast<int>(a), [&](int v) { derived[nd++] = v; });
    for (Action act : kAllActions) {
      if (!is_move(act) || !grid.is_legal(nodes[a], act)) continue;
      const Cell to = Grid::apply({nodes[a], Heading::E}, act).cell;
      listed[nl++] = node_of[static_cast<std::size_t>(grid.index(to))];
    }
    if (nd != nl || derived != listed)
      throw std::logic_error("DistanceTable: a move leads off the playable nodes");
  }
  cache_rows_ = std::max<std::size_t>(16, row_cache_bytes / std::max<std::size_t>(1, 2 * n));

  if (n * n * sizeof(std::uint16_t) > all_pairs_bytes) return;  // rows on demand
  table_.assign(n * n, kUnreachable);
  for (std::size_t src = 0; src < n; ++src) {
    std::uint16_t* row = &table_[src * n];
    const int source = static_cast<int>(src);
    search(std::span<const int>(&source, 1), kUnreachable - 1, [&](int v, int d) {
      row[v] = static_cast<std::uint16_t>(d);
      return true;
    });
  }
}

DistanceTable::Scratch& DistanceTable::scratch(int nodes) {
  thread_local Scratch s;
  const auto n = static_cast<std::size_t>(nodes);
  if (s.mark.size() < n) {
    s.mark.assign(n, 0);
    s.dist.resize(n);
    s.queue.resize(n);
    s.stamp = 0;
  }
  if (++s.stamp == 0) {  // wrapped around: clear once for real
    std::fill(s.mark.begin(), s.mark.end(), 0);
    s.stamp = 1;
  }
  return s;
}

std::shared_ptr<const std::vector<std::uint16_t>> DistanceTable::compute_row(int source) const {
  // A plain breadth-first search, level by level, with the row as its own mark: a whole row is
  // the hot path of a large map (paths to a new goal), so it skips search()'s stamps and visitor.
  auto row =
      std::make_shared<std::vector<std::uint16_t>>(static_cast<std::size_t>(n_), kUnreachable);
  thread_local std::vector<int> queue;
  queue.resize(static_cast<std::size_t>(n_));
  std::uint16_t* r = row->data();
  r[source] = 0;
  queue[0] = source;
  std::size_t head = 0, tail = 1;
  for (std::uint16_t d = 1; head < tail && d < kUnreachable; ++d) {
    const std::size_t level_end = tail;
    for (; head < level_end; ++head) {
      for_each_move(queue[head], [&](int v) {
        if (r[v] != kUnreachable) return;
        r[v] = d;
        queue[tail++] = v;
      });
    }
  }
  return row;
}

DistanceRow DistanceTable::from(int source) const {
  if (!table_.empty())
    return {&table_[static_cast<std::size_t>(source) * static_cast<std::size_t>(n_)], nullptr};
  if (auto row = cached(source)) return *row;
  // Computed outside the lock, so that other threads' lookups go on; two threads asking for the
  // same new row both compute it, and the first one kept wins.
  auto row = compute_row(source);
  const std::lock_guard lock(mutex_);
  if (const auto it = cache_.find(source); it != cache_.end())
    return {it->second.row->data(), it->second.row};
  recency_.push_front(source);
  cache_.emplace(source, Cached{row, recency_.begin()});
  while (cache_.size() > cache_rows_) {
    cache_.erase(recency_.back());
    recency_.pop_back();
  }
  return {row->data(), row};
}

void DistanceTable::to_few(int source, std::span<const int> targets,
                           std::span<std::uint16_t> out) const {
  const auto from_row = [&](const DistanceRow& row) {
    for (std::size_t k = 0; k < targets.size(); ++k) out[k] = row[targets[k]];
  };
  if (!table_.empty()) return from_row(from(source));
  if (const auto row = cached(source)) return from_row(*row);
  // A search that stops at the farthest target; one that would go on past a sixteenth of the
  // map (targets far away by path: behind a wall, or seen across a hall) takes the whole row
  // instead, which the cache keeps for the next question from the same node.
  std::fill(out.begin(), out.end(), kUnreachable);
  std::size_t left = targets.size(), visited = 0;
  const std::size_t budget = std::max<std::size_t>(1024, static_cast<std::size_t>(n_) / 16);
  search(std::span<const int>(&source, 1), kUnreachable - 1, [&](int v, int d) {
    if (++visited > budget) return false;
    for (std::size_t k = 0; k < targets.size(); ++k) {
      if (targets[k] == v && out[k] == kUnreachable) {
        out[k] = static_cast<std::uint16_t>(d);
        --left;
      }
    }
    return left > 0;
  });
  if (left > 0 && visited > budget) from_row(from(source));
}

bool DistanceTable::closer_than(int a, int b, int steps) const {
  if (steps <= 0) return false;
  if (!table_.empty()) return between(a, b) < steps;
  bool found = false;
  search(std::span<const int>(&a, 1), steps - 1, [&](int v, int) {
    found = v == b;
    return !found;
  });
  return found;
}

std::optional<DistanceRow> DistanceTable::cached(int source) const {
  const std::lock_guard lock(mutex_);
  const auto it = cache_.find(source);
  if (it == cache_.end()) return std::nullopt;
  recency_.splice(recency_.begin(), recency_, it->second.place);
  return DistanceRow(it->second.row->data(), it->second.row);
}

std::uint16_t DistanceTable::between_by_rows(int a, int b) const {
  // The moves go both ways, so b's row holds the same distance.
  if (const auto row = cached(a)) return (*row)[b];
  if (const auto row = cached(b)) return (*row)[a];
  return from(a)[b];
}

std::size_t DistanceTable::bytes() const {
  std::size_t rows = 0;
  {
    const std::lock_guard lock(mutex_);
    rows = cache_.size();
  }
  return (table_.size() + rows * static_cast<std::size_t>(n_)) * sizeof(std::uint16_t) +
         moves_.size() + (up_.size() + down_.size()) * sizeof(int);
}

}  // namespace cdp
