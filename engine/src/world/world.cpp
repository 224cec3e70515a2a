#include "cdp/world/world.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace cdp {

namespace {

// The free cells connected to the first hiding spot (or to the first free cell of a map without
// spots), in row-major order so that node numbers read like the grid.
std::vector<Cell> playable_cells(const Map& map) {
  const Grid& g = map.grid;
  std::optional<Cell> seed;
  if (!map.hiding_spots.empty()) {
    seed = map.hiding_spots.front().cell;
  } else {
    for (int i = 0; i < g.size() && !seed; ++i) {
      if (g.free(g.cell(i))) seed = g.cell(i);
    }
  }
  if (!seed || g.blocked(*seed))
    throw std::invalid_argument("World: map '" + map.name + "' has no playable cell");
  std::vector<char> seen(static_cast<std::size_t>(g.size()), 0);
  std::vector<Cell> stack{*seed};
  seen[static_cast<std::size_t>(g.index(*seed))] = 1;
  while (!stack.empty()) {
    const Cell c = stack.back();
    stack.pop_back();
    for (Action a : kAllActions) {
      if (!is_move(a) || !g.is_legal(c, a)) continue;
      const Cell to = Grid::apply({c, Heading::E}, a).cell;
      auto& s = seen[static_cast<std::size_t>(g.index(to))];
      if (!s) {
        s = 1;
        stack.push_back(to);
      }
    }
  }
  std::vector<Cell> cells;
  for (int i = 0; i < g.size(); ++i) {
    if (seen[static_cast<std::size_t>(i)]) cells.push_back(g.cell(i));
  }
  return cells;
}

std::vector<int> index_nodes(const Grid& g, const std::vector<Cell>& nodes) {
  std::vector<int> node_of(static_cast<std::size_t>(g.size()), -1);
  for (std::size_t k = 0; k < nodes.size(); ++k)
    node_of[static_cast<std::size_t>(g.index(nodes[k]))] = static_cast<int>(k);
  return node_of;
}

}  // namespace

World::World(Map map, std::size_t all_pairs_bytes)
    : map_(std::move(map)),
      nodes_(playable_cells(map_)),
      node_of_(index_nodes(map_.grid, nodes_)),
      distances_(map_.grid, nodes_, node_of_, all_pairs_bytes),
      visibility_(map_.grid, map_.field_of_view, nodes_, node_of_) {
  // Distances are counted in 16 bits. No two nodes are farther apart than twice node 0's
  // farthest, so a map passes when that is below half the largest count. (A map of all pairs
  // has fewer nodes than that.)
  if (!distances_.all_pairs()) {
    const DistanceRow row = distances_.from(0);
    int farthest = 0;
    for (int v = 0; v < node_count(); ++v) farthest = std::max(farthest, static_cast<int>(row[v]));
    if (2 * farthest >= DistanceTable::kUnreachable) {
      throw std::invalid_argument(
          "World: map '" + map_.name + "' has a cell " + std::to_string(farthest) +
          " steps from its first one, more than half (" +
          std::to_string((DistanceTable::kUnreachable - 1) / 2) + ") of the " +
          std::to_string(DistanceTable::kUnreachable - 1) +
          " steps distances count to, so some distances may not fit; draw it with larger cells");
    }
  }
  neighbor_.assign(nodes_.size() * kActionCount, -1);
  for (std::size_t v = 0; v < nodes_.size(); ++v) {
    for (Action a : kAllActions) {
      if (map_.grid.is_legal(nodes_[v], a)) {
        neighbor_[v * kActionCount + static_cast<std::size_t>(a)] =
            node_of(Grid::apply({nodes_[v], Heading::E}, a).cell);
      }
    }
  }
  auto spawn = [&](const std::vector<Cell>& marked, const char* role) {
    if (marked.empty()) return nodes_;
    for (const Cell& c : marked) {
      if (!playable(c)) {
        throw std::invalid_argument(std::string("World: a ") + role + " spawn cell of map '" +
                                    map_.name + "' is not connected to the hiding spots");
      }
    }
    return marked;
  };
  hider_spawn_ = spawn(map_.hider_spawn, "hider");
  seeker_spawn_ = spawn(map_.seeker_spawn, "seeker");
  for (const HidingSpot& s : map_.hiding_spots) {
    if (!playable(s.cell)) {
      throw std::invalid_argument("World: hiding spot '" + s.name + "' of map '" + map_.name +
                                  "' is not reachable");
    }
  }
}

Action World::step_towards(Cell from, Cell to) const {
  const int target = node_of(to);
  const int here = node_of(from);
  const DistanceRow to_target = distances_.from(target);  // paths lead to a few goals: cached
  const int d = to_target[here];
  if (d == 0 || d == DistanceTable::kUnreachable) return Action::Stay;
  Action best = Action::Stay;
  long best_line = 0;
  for (Action a : kAllActions) {
    if (!is_move(a) || !map_.grid.is_legal(from, a)) continue;
    const Cell next = Grid::apply({from, Heading::E}, a).cell;
    const int n = node_of(next);
    if (n < 0 || to_target[n] != d - 1) continue;
    // Straight moves before diagonal ones, then the end nearest to the goal in a straight line.
    const Offset o = heading_offset(action_heading(a));
    const long diagonal = o.drow != 0 && o.dcol != 0 ? 1 : 0;
    const long dr = to.row - next.row, dc = to.col - next.col;
    const long line = (diagonal << 40) + dr * dr + dc * dc;
    if (best == Action::Stay || line < best_line) {
      best = a;
      best_line = line;
    }
  }
  return best;
}

}  // namespace cdp
