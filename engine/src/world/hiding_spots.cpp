#include "cdp/world/hiding_spots.hpp"

#include <algorithm>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>

namespace cdp {

namespace {

// The node farthest from `from` by path; ties go to the lower visibility score (a corner rather
// than the middle of a wall), then to the lower node number, so the choice is reproducible.
int farthest_from(const World& w, int from) {
  const DistanceRow row = w.distances().from(from);
  int best = from;
  for (int v = 0; v < w.node_count(); ++v) {
    const int d = row[v], bd = row[best];
    if (d == DistanceTable::kUnreachable) continue;
    if (d > bd || (d == bd && w.visibility().score(v) < w.visibility().score(best))) best = v;
  }
  return best;
}

std::vector<Cell> area_around(const World& w, int centre) {
  std::vector<int> nodes;
  w.distances().search(std::span<const int>(&centre, 1), kSpawnRadius, [&](int v, int) {
    nodes.push_back(v);
    return true;
  });
  std::sort(nodes.begin(), nodes.end());  // in node order: row-major
  std::vector<Cell> area;
  for (int v : nodes) area.push_back(w.cell_of(v));
  return area;
}

// The node of least eccentricity (the first such in node order). Exactly up to 20 000 nodes (as
// many as a map could have when the world kept all pairs, so those maps import as they did):
// a row per node, O(n^2). On a larger map that would take hours, so the centre is taken between
// the two ends of a double sweep (the node farthest from the
// first node, and the node farthest from that, nearly a diameter's ends): the node whose larger
// distance to the two is least. That is the exact centre on a path or a corridor, and near it on
// a floor.
constexpr int kExactCentreNodes = 20'000;

int centre_of(const World& w) {
  const int n = w.node_count();
  int centre = 0, best_ecc = -1;
  if (n <= kExactCentreNodes) {
    for (int v = 0; v < n; ++v) {
      const DistanceRow row = w.distances().from(v);
      int ecc = 0;
      for (int u = 0; u < n; ++u) ecc = std::max(ecc, static_cast<int>(row[u]));
      if (best_ecc < 0 || ecc < best_ecc) {
        best_ecc = ecc;
        centre = v;
      }
    }
    return centre;
  }
  const int a = farthest_from(w, 0);
  const DistanceRow from_a = w.distances().from(a);
  const DistanceRow from_b = w.distances().from(farthest_from(w, a));
  for (int v = 0; v < n; ++v) {
    const int ecc = std::max(from_a[v], from_b[v]);
    if (best_ecc < 0 || ecc < best_ecc) {
      best_ecc = ecc;
      centre = v;
    }
  }
  return centre;
}

// At least the longest distance between two nodes, from which the spots' separation counts
// down: the exact diameter with the table of all pairs, else twice the eccentricity of node 0
// (no two nodes are farther apart than that). Both give the same spots: at a separation above
// the diameter no two nodes are apart enough, so the count-down only starts higher.
int diameter_bound(const World& w) {
  const int n = w.node_count();
  int diameter = 0;
  if (w.distances().all_pairs()) {
    for (int v = 0; v < n; ++v) {
      for (int u = v + 1; u < n; ++u)
        diameter = std::max(diameter, static_cast<int>(w.distances().between(v, u)));
    }
    return diameter;
  }
  const DistanceRow row = w.distances().from(0);
  for (int v = 0; v < n; ++v) diameter = std::max(diameter, static_cast<int>(row[v]));
  return 2 * diameter;
}

}  // namespace

SpawnAreas choose_spawn_areas(const World& w) {
  const int n = w.node_count();
  const int centre = centre_of(w);
  const int hider = farthest_from(w, centre);
  const int seeker = farthest_from(w, hider);
  // Two areas of kSpawnRadius steps are disjoint only when their centres are farther apart than
  // twice that.
  const int needed = 2 * kSpawnRadius + 1;
  if (w.distances().between(hider, seeker) < needed) {
    throw std::invalid_argument(
        "the playable region (" + std::to_string(n) + (n == 1 ? " cell" : " cells") +
        ") is too small for two separate start areas: its two farthest cells are " +
        std::to_string(w.distances().between(hider, seeker)) + " steps apart, " +
        std::to_string(needed) + " are needed");
  }
  return {w.cell_of(hider), w.cell_of(seeker), area_around(w, hider), area_around(w, seeker)};
}

namespace {

// Sums over the rectangles of a grid of 0s and 1s from its corner (a summed-area table), so
// that what a rectangle holds costs four lookups.
class RectangleSums {
 public:
  template <typename One>
  RectangleSums(int rows, int cols, One one)
      : cols_(cols),
        sum_(static_cast<std::size_t>(rows + 1) * static_cast<std::size_t>(cols + 1), 0) {
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c)
        at(r + 1, c + 1) = at(r, c + 1) + at(r + 1, c) - at(r, c) + (one(r, c) ? 1 : 0);
    }
  }
  // The sum over rows r0 .. r1 - 1 and columns c0 .. c1 - 1 (within the grid).
  int over(int r0, int c0, int r1, int c1) const {
    return at(r1, c1) - at(r0, c1) - at(r1, c0) + at(r0, c0);
  }

 private:
  int& at(int r, int c) { return sum_[index(r, c)]; }
  int at(int r, int c) const { return sum_[index(r, c)]; }
  std::size_t index(int r, int c) const {
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_ + 1) +
           static_cast<std::size_t>(c);
  }
  int cols_;
  std::vector<int> sum_;
};

// Which cells a square of playable cells of side `side` holds: the squares that are all
// playable, by their top-left cell, summed again, so that a cell's answer costs four lookups and
// the whole map O(cells) whatever the side.
class Clearance {
 public:
  Clearance(const World& w, int side)
      : rows_(w.grid().rows()),
        cols_(w.grid().cols()),
        side_(side),
        squares_(std::max(0, rows_ - side + 1), std::max(0, cols_ - side + 1),
                 [&, playable = RectangleSums(rows_, cols_, [&](int r, int c) {
                       return w.playable({r, c});
                     })](int r, int c) {
                   return playable.over(r, c, r + side_, c + side_) == side_ * side_;
                 }) {}
  bool holds(Cell cell) const {
    const int r0 = std::max(0, cell.row - side_ + 1), r1 = std::min(cell.row, rows_ - side_);
    const int c0 = std::max(0, cell.col - side_ + 1), c1 = std::min(cell.col, cols_ - side_);
    return r0 <= r1 && c0 <= c1 && squares_.over(r0, c0, r1 + 1, c1 + 1) > 0;
  }

 private:
  int rows_, cols_, side_;
  RectangleSums squares_;  // 1 where the square with that top-left cell is all playable
};

}  // namespace

bool has_clearance(const World& w, Cell cell, int side) { return Clearance(w, side).holds(cell); }

std::vector<ChosenSpot> choose_hiding_spots(const World& w, int count,
                                            const std::vector<Cell>& avoid, int keep_off,
                                            int clearance) {
  const int n = w.node_count();
  // The nodes within keep_off steps of an avoided cell, by one search from them all.
  std::vector<char> near(static_cast<std::size_t>(n), 0);
  std::vector<int> avoided;
  for (Cell c : avoid) avoided.push_back(w.node_of(c));
  if (keep_off >= 0) {
    w.distances().search(avoided, keep_off, [&](int v, int) {
      near[static_cast<std::size_t>(v)] = 1;
      return true;
    });
  }
  const Clearance room(w, std::max(1, clearance));
  std::vector<int> candidates;
  for (int v = 0; v < n; ++v) {
    if (!near[static_cast<std::size_t>(v)] && (clearance <= 1 || room.holds(w.cell_of(v))))
      candidates.push_back(v);
  }
  // Most occluded first; std::stable_sort keeps row-major order among equal scores.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](int a, int b) { return w.visibility().score(a) < w.visibility().score(b); });

  // Greedy: walk the candidates in that order and take each one far enough from those taken.
  const auto pick = [&](std::size_t pool, int separation) {
    std::vector<int> taken;
    std::vector<DistanceRow> rows;  // from each taken node
    for (std::size_t k = 0; k < pool && static_cast<int>(taken.size()) < count; ++k) {
      const int v = candidates[k];
      const bool apart = std::all_of(rows.begin(), rows.end(), [&](const DistanceRow& row) {
        return static_cast<int>(row[v]) >= separation;
      });
      if (apart) {
        taken.push_back(v);
        rows.push_back(w.distances().from(v));
      }
    }
    return taken;
  };
  const int diameter = diameter_bound(w);
  // The more occluded half first, so that spreading the spots does not push them into the open;
  // all candidates when that half is too small to hold them at any separation.
  const std::size_t half = std::max(static_cast<std::size_t>(count), (candidates.size() + 1) / 2);
  std::vector<int> best;
  for (std::size_t pool : {std::min(half, candidates.size()), candidates.size()}) {
    for (int separation = diameter; separation >= 1; --separation) {
      auto taken = pick(pool, separation);
      if (static_cast<int>(taken.size()) >= count) {
        best = std::move(taken);
        break;
      }
      if (taken.size() > best.size()) best = std::move(taken);
    }
    if (static_cast<int>(best.size()) >= count) break;
  }
  std::vector<ChosenSpot> out;
  for (int v : best) out.push_back({w.cell_of(v), w.visibility().score(v)});
  return out;
}

}  // namespace cdp
