#pragma once
// The hider's first-person view, apart from drawing: a ray cast over the grid as the hider knows
// it (the layout when the room shows it, else the walls and objects the server said were in its
// cone), limited to the paper's cone: rays only across the cone's angle, and nothing beyond its
// range. Positions are cell centres, (col + 0.5, row + 0.5); headings count counter-clockwise
// from east with rows growing downwards, as in the engine.

#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "cdp/world/grid.hpp"
#include "cdp/world/map.hpp"

namespace cdp::client {

struct RayHit {
  bool hit = false;            // a wall or an object within range; else the ray ran out of the cone
  double distance = 0;         // along the heading (no fish-eye), in cells
  char symbol = '#';           // what it hit
  bool vertical_face = false;  // hit a face running north-south (shaded darker)
};

// A symbol per cell: '.' (or ' ', unknown) lets sight through; anything else blocks it.
using SymbolAt = std::function<char(Cell)>;

// The columns lie evenly on a flat image plane (not evenly by angle), so that with depths along
// the heading a straight wall draws straight: column i of `columns` looks at this angle left of the
// heading (radians, counter-clockwise), atan(x tan(angle / 2)) with x = 1 - (2i + 1) / columns.
// The web client lays its columns out by the same rule (client/web/src/raycast.ts), and
// tests/clients/first-person-depths.json holds both to the same depths.
double column_offset(int i, int columns, const FieldOfView& fov);

// One ray per screen column, left to right.
std::vector<RayHit> cast_view(const SymbolAt& symbol_at, const Pose& hider, const FieldOfView& fov,
                              int columns);

// Where the seeker appears on screen, if it is in front within the cone: x in [0, 1] from the
// left edge and its distance along the heading.
struct SpritePlace {
  double x = 0.5;
  double distance = 1;
};
std::optional<SpritePlace> place_sprite(const Pose& hider, const Cell& target,
                                        const FieldOfView& fov);

// The runs of neighbouring columns whose rays hit the same object (any symbol but a wall's '#'):
// where the view writes the object's name, over the run's middle, sized by its nearest depth.
struct ObjectRun {
  int first = 0, last = 0;
  char symbol = '#';
  double nearest = 0;
};
std::vector<ObjectRun> object_runs(const std::vector<RayHit>& hits);

// The runs of columns first..last (inclusive, clamped to the screen) in which a sprite at
// `distance` is in front of what the column's ray hit: where a wall or an object is nearer, the
// sprite is hidden.
std::vector<std::pair<int, int>> sprite_runs(const std::vector<RayHit>& hits, double distance,
                                             int first, int last);

}  // namespace cdp::client
