#pragma once
// Who sees what. Line of sight is a ray cast on the raster from cell centre to cell centre;
// walls and objects stop it. A viewer sees a cell when the cell is in its forward cone (angle
// and range from the map) and in line of sight. The visible set of every (cell, heading) is
// precomputed, so "does the seeker see the hider" is one bit test.
//
// Where a ray passes exactly through a grid corner, it slips between the two cells that meet
// there only if at least one of them is free: two blocked cells touching at a corner are a
// closed wall (no seeing through diagonal gaps), while a ray grazing one box corner passes.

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

// A fixed-size set of nodes as bits.
class NodeSet {
 public:
  NodeSet() = default;
  explicit NodeSet(int size) : size_(size), words_((static_cast<std::size_t>(size) + 63) / 64, 0) {}
  bool contains(int node) const {
    return (words_[static_cast<std::size_t>(node) >> 6] >> (node & 63)) & 1u;
  }
  void insert(int node) { words_[static_cast<std::size_t>(node) >> 6] |= std::uint64_t{1} << (node & 63); }
  int size() const { return size_; }
  int count() const;

 private:
  int size_ = 0;
  std::vector<std::uint64_t> words_;
};

class VisibilityTable {
 public:
  VisibilityTable(const Grid& grid, const FieldOfView& fov, const std::vector<Cell>& nodes,
                  const std::vector<int>& node_of);

  // The nodes a viewer on node `from` facing `h` sees (its own node included).
  const NodeSet& visible(int from, Heading h) const {
    return visible_[static_cast<std::size_t>(from) * kHeadingCount + static_cast<std::size_t>(h)];
  }
  bool sees(int from, Heading h, int target) const { return visible(from, h).contains(target); }

  // The paper's per-node visibility score: how many other nodes have this node in line of sight
  // within the view range (whatever way they face). Low scores mark occluded places.
  int score(int node) const { return score_[static_cast<std::size_t>(node)]; }

 private:
  std::vector<NodeSet> visible_;
  std::vector<int> score_;
};

}  // namespace cdp
