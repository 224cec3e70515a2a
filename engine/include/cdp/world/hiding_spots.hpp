#pragma once
// Spawn areas and hiding spots for a map that has none marked (an imported SLAM map): the paper's
// hiding places are "locations with different environmental occlusions", so spots are chosen
// among the cells few others can see (the visibility score of world/visibility.hpp), spread
// apart by path distance; the two sides start far apart, as on the shipped maps.

#include <vector>

#include "cdp/world/world.hpp"

namespace cdp {

// A start area is the playable cells within this many steps of its centre: a 5 x 5 block in the
// open, 3 x 3 in a corner, about the 3 x 3 areas of the shipped maps, so that starts vary.
inline constexpr int kSpawnRadius = 2;

struct SpawnAreas {
  Cell hider_centre;
  Cell seeker_centre;
  std::vector<Cell> hider;   // the playable cells within kSpawnRadius steps of the centre
  std::vector<Cell> seeker;  // likewise; disjoint from `hider`
};

// The seeker's and hider's start areas on `world`'s playable cells. From the region's centre
// (the cell whose farthest cell is nearest), the hider starts at the cell farthest from it, the
// seeker at the cell farthest from the hider's. Throws std::invalid_argument when the region is
// too small for two disjoint areas.
SpawnAreas choose_spawn_areas(const World& world);

struct ChosenSpot {
  Cell cell;
  int score = 0;  // the visibility score: how many playable cells see this one
};

// `count` hiding spots on `world`, none within `keep_off` steps of a cell in `avoid` (the spawn
// centres). Occluded first: candidates are taken by rising visibility score (then row-major), each
// at least `separation` steps from the spots taken before it, with the largest separation that
// still fits `count` spots among the more occluded half of the candidates (among all of them if
// the half cannot hold them). Returns fewer than `count` only when even a separation of one step
// cannot fit them.
//   clearance: a spot lies in a square of playable cells of this side (room for a person to
// stand; 1: any cell), so that none lands on the one-cell tip of a laser streak or at the end of
// a corridor one cell wide.
std::vector<ChosenSpot> choose_hiding_spots(const World& world, int count,
                                            const std::vector<Cell>& avoid, int keep_off,
                                            int clearance = 1);

// Whether a square of playable cells of side `side` holds the cell.
bool has_clearance(const World& world, Cell cell, int side);

}  // namespace cdp
