#pragma once
// A map as its file describes it: the grid, the named hiding spots that make the hider's
// strategies, where each side may start, and the field of view both agents have.

#include <optional>
#include <string>
#include <vector>

#include "cdp/world/grid.hpp"

namespace cdp {

struct HidingSpot {
  std::string name;
  Cell cell;
  std::string object;  // the object the spot is at; empty when the spot is a bare place
};

// The forward cone both agents see through. The paper gives no numbers ("fields of view are
// restricted to all the cells in the direction they face"); the defaults are ours: 90 degrees,
// about the horizontal field of a Turtlebot3 camera with some margin, and 8 cells (2.4 m at
// 0.3 m a cell), so that a room is not seen whole from one place.
struct FieldOfView {
  double angle_degrees = 90.0;  // the full opening angle, 0 < angle <= 360
  double range_cells = 8.0;     // Euclidean, centre to centre
  friend bool operator==(const FieldOfView&, const FieldOfView&) = default;
};

// The most playable cells a map may have: what the exact-state search packs in a state (a hider
// pose code in 23 bits, see RhpPlanner). The World's tables grow with the count (visibility by
// a window per cell, distances by rows on demand on a large map: world/distances.hpp), about
// 150 bytes a cell at the default view range; the shipped maps have at most 815.
inline constexpr int kMaxPlayableCells = 1'000'000;
// The longest game a map, a room or a study may ask for.
inline constexpr int kMaxStepLimit = 10'000;

struct Map {
  std::string name;
  std::string description;
  std::string source;        // where it was loaded from, for messages
  double cell_size_m = 0.3;  // metres per cell, for drawing and for imported maps
  Grid grid;
  FieldOfView field_of_view;
  std::vector<HidingSpot> hiding_spots;
  // The cells each side may start on, as the file marks them; empty means any playable cell.
  std::vector<Cell> hider_spawn;
  std::vector<Cell> seeker_spawn;
  // Each object's symbol in the file's grid, for text output that looks like the file.
  std::vector<char> object_symbols;  // indexed like grid.object_names()
  // Steps before the hider has escaped, when the file says (`step_limit`, 1..kMaxStepLimit); none:
  // the game's default, the paper's 100. An imported building gets one that fits its size.
  std::optional<int> step_limit;
};

}  // namespace cdp
