#pragma once
// A loaded map with everything precomputed that play and planning look up: the playable nodes
// (the paper's graph), shortest-path distances and visibility. Built once per map and shared,
// read-only, by every game on it.

#include <memory>
#include <optional>
#include <vector>

#include "cdp/world/distances.hpp"
#include "cdp/world/grid.hpp"
#include "cdp/world/map.hpp"
#include "cdp/world/visibility.hpp"

namespace cdp {

class World {
 public:
  // Precondition: the map passed validation (see io/map_file.hpp), so every hiding spot and
  // spawn cell lies in one connected region.
  // all_pairs_bytes: the most the table of all pairs of distances may take, beyond which the
  // world keeps rows on demand (world/distances.hpp); tests set 0 to try that on small maps.
  explicit World(Map map, std::size_t all_pairs_bytes = DistanceTable::kAllPairsBytes);
  static std::shared_ptr<const World> build(
      Map map, std::size_t all_pairs_bytes = DistanceTable::kAllPairsBytes) {
    return std::make_shared<const World>(std::move(map), all_pairs_bytes);
  }

  const Map& map() const { return map_; }
  const Grid& grid() const { return map_.grid; }

  // The playable nodes: the free cells connected to the hiding spots. Free cells cut off from
  // them can never be reached, so they are not part of the game.
  int node_count() const { return static_cast<int>(nodes_.size()); }
  const std::vector<Cell>& nodes() const { return nodes_; }
  Cell cell_of(int node) const { return nodes_[static_cast<std::size_t>(node)]; }
  // The node of a cell, or -1 when the cell is not playable.
  int node_of(Cell c) const {
    return map_.grid.in_bounds(c) ? node_of_[static_cast<std::size_t>(map_.grid.index(c))] : -1;
  }
  bool playable(Cell c) const { return node_of(c) >= 0; }

  // The node a move from `node` leads to, or -1 when the move is illegal there.
  int neighbor(int node, Action a) const {
    return neighbor_[static_cast<std::size_t>(node) * kActionCount + static_cast<std::size_t>(a)];
  }
  // All nine of a node's neighbours in action order, -1 where the move is illegal.
  const int* neighbors(int node) const {
    return &neighbor_[static_cast<std::size_t>(node) * kActionCount];
  }
  // The legal moves from a node, bit a set when action a is legal (Stay always is).
  std::uint16_t legal_moves(int node) const {
    return map_.grid.legal_mask(map_.grid.index(cell_of(node)));
  }

  int distance(Cell a, Cell b) const { return distances_.between(node_of(a), node_of(b)); }
  const DistanceTable& distances() const { return distances_; }

  const VisibilityTable& visibility() const { return visibility_; }
  // Does a viewer at `viewer` see `target`? Both must be playable.
  bool sees(const Pose& viewer, Cell target) const {
    return visibility_.sees(node_of(viewer.cell), viewer.heading, node_of(target));
  }

  // The first move of a shortest path from `from` to `to` (Stay when already there). Among
  // several shortest moves it takes a straight one before a diagonal one, then the one whose end
  // is nearest to `to` in a straight line, then the first in action order. Paths run straight
  // along the grid and turn diagonal only where they must, so paths to different goals share
  // their moves wherever they can: where they part is what makes a Critical Decision Point.
  // The choice depends on the cell alone, not on the heading.
  Action step_towards(Cell from, Cell to) const;

  // The cells each side may start on: the file's spawn cells, or every playable cell.
  const std::vector<Cell>& hider_spawn() const { return hider_spawn_; }
  const std::vector<Cell>& seeker_spawn() const { return seeker_spawn_; }

 private:
  Map map_;
  std::vector<Cell> nodes_;
  std::vector<int> node_of_;
  DistanceTable distances_;
  VisibilityTable visibility_;
  std::vector<Cell> hider_spawn_;
  std::vector<Cell> seeker_spawn_;
  std::vector<int> neighbor_;
};

}  // namespace cdp
