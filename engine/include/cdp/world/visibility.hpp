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

// A read-only view of a set of nodes stored as bits.
class NodeSet {
 public:
  NodeSet(const std::uint64_t* words, int size) : words_(words), size_(size) {}
  bool contains(int node) const {
    return (words_[static_cast<std::size_t>(node) >> 6] >> (node & 63)) & 1u;
  }
  int size() const { return size_; }
  int count() const;
  // ORs this set into a bit vector of at least (size + 63) / 64 words.
  void add_to(std::vector<std::uint64_t>& bits) const {
    for (std::size_t w = 0; w < (static_cast<std::size_t>(size_) + 63) / 64; ++w)
      bits[w] |= words_[w];
  }

 private:
  const std::uint64_t* words_;
  int size_;
};

class VisibilityTable {
 public:
  VisibilityTable(const Grid& grid, const FieldOfView& fov, const std::vector<Cell>& nodes);

  // The nodes a viewer on node `from` facing `h` sees (its own node included).
  NodeSet visible(int from, Heading h) const { return {row(from, h), nodes_}; }
  bool sees(int from, Heading h, int target) const {
    return (row(from, h)[static_cast<std::size_t>(target) >> 6] >> (target & 63)) & 1u;
  }

  // The paper's per-node visibility score: how many other nodes have this node in line of sight
  // within the view range (whatever way they face). Low scores mark occluded places.
  int score(int node) const { return score_[static_cast<std::size_t>(node)]; }

 private:
  // All visible sets in one block, a row of words per (node, heading): the planner tests these
  // bits in its inner loop, so they should sit together in memory.
  const std::uint64_t* row(int from, Heading h) const {
    return &bits_[(static_cast<std::size_t>(from) * kHeadingCount + static_cast<std::size_t>(h)) *
                  words_];
  }
  int nodes_ = 0;
  std::size_t words_ = 0;
  std::vector<std::uint64_t> bits_;
  std::vector<int> score_;
};

}  // namespace cdp
