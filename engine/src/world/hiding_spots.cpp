#include "cdp/world/hiding_spots.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace cdp {

namespace {

// The node farthest from `from` by path; ties go to the lower visibility score (a corner rather
// than the middle of a wall), then to the lower node number, so the choice is reproducible.
int farthest_from(const World& w, int from) {
  int best = from;
  for (int v = 0; v < w.node_count(); ++v) {
    const int d = w.distances().between(from, v), bd = w.distances().between(from, best);
    if (d == DistanceTable::kUnreachable) continue;
    if (d > bd || (d == bd && w.visibility().score(v) < w.visibility().score(best))) best = v;
  }
  return best;
}

std::vector<Cell> area_around(const World& w, int centre) {
  std::vector<Cell> area;
  for (int v = 0; v < w.node_count(); ++v) {
    if (w.distances().between(centre, v) <= kSpawnRadius) area.push_back(w.cell_of(v));
  }
  return area;
}

}  // namespace

SpawnAreas choose_spawn_areas(const World& w) {
  const int n = w.node_count();
  // The centre: the smallest eccentricity. O(n^2) lookups, which the distance table already cost.
  int centre = 0, best_ecc = -1;
  for (int v = 0; v < n; ++v) {
    int ecc = 0;
    for (int u = 0; u < n; ++u) ecc = std::max(ecc, static_cast<int>(w.distances().between(v, u)));
    if (best_ecc < 0 || ecc < best_ecc) {
      best_ecc = ecc;
      centre = v;
    }
  }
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

std::vector<ChosenSpot> choose_hiding_spots(const World& w, int count,
                                            const std::vector<Cell>& avoid, int keep_off) {
  const int n = w.node_count();
  std::vector<int> candidates;
  for (int v = 0; v < n; ++v) {
    const bool near = std::any_of(avoid.begin(), avoid.end(), [&](Cell c) {
      return w.distances().between(v, w.node_of(c)) <= keep_off;
    });
    if (!near) candidates.push_back(v);
  }
  // Most occluded first; std::stable_sort keeps row-major order among equal scores.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](int a, int b) { return w.visibility().score(a) < w.visibility().score(b); });

  // Greedy: walk the candidates in that order and take each one far enough from those taken.
  const auto pick = [&](std::size_t pool, int separation) {
    std::vector<int> taken;
    for (std::size_t k = 0; k < pool && static_cast<int>(taken.size()) < count; ++k) {
      const int v = candidates[k];
      const bool apart = std::all_of(taken.begin(), taken.end(), [&](int t) {
        return static_cast<int>(w.distances().between(v, t)) >= separation;
      });
      if (apart) taken.push_back(v);
    }
    return taken;
  };
  int diameter = 0;
  for (int v = 0; v < n; ++v) {
    for (int u = v + 1; u < n; ++u)
      diameter = std::max(diameter, static_cast<int>(w.distances().between(v, u)));
  }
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
