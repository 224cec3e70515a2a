#pragma once
// The hider's first-person view, apart from drawing: a ray cast over the grid as the hider knows
// it (the layout when the room shows it, else the walls and objects the server said were in its
// cone), limited to the paper's cone: rays only across the cone's angle, and nothing beyond its
// range. Positions are cell centres, (col + 0.5, row + 0.5); headings count counter-clockwise
// from east with rows growing downwards, as in the engine.

#include <functional>
#include <optional>
#include <string>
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
  Cell cell;                   // the cell hit
  double along = 0;            // where on the cell's face, 0..1 (the wall seams' place)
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

// The view cast again with objects let through: each column's wall behind what it hit. Objects
// are lower than walls, so the wall behind shows above them (and the web's view does the same).
std::vector<RayHit> cast_walls(const SymbolAt& symbol_at, const Pose& hider, const FieldOfView& fov,
                               int columns);

// The runs of columns first..last (inclusive, clamped to the screen) in which a sprite at
// `distance` shows: hidden where a wall is nearer (the column's hit, or its wall behind an
// object); where only an object is nearer, shown above the object, whose depth the run carries
// (objects are lower than walls, and the robot's top rises over a desk). Neighbouring columns
// behind objects within a quarter cell in depth make one run, carrying the nearest depth.
struct SpriteRun {
  int first = 0, last = 0;
  std::optional<double> object_in_front;  // the depth of the nearer object it stands behind
  friend bool operator==(const SpriteRun&, const SpriteRun&) = default;
};
std::vector<SpriteRun> sprite_runs(const std::vector<RayHit>& hits,
                                   const std::vector<RayHit>& walls, double distance, int first,
                                   int last);

// The flat image plane that walls, floor and sprites all go through, for a viewer's pose: a
// point of the floor (x east, y south, in cells) as its depth along the heading and its offset
// to the left, and where that lands across the screen (0 the left edge, 1 the right; outside
// when out of the cone).
struct Camera {
  double ox = 0, oy = 0;  // the eye, the viewer's cell centre
  double fx = 1, fy = 0;  // the heading as a unit vector
  double half_tan = 1;    // tan of half the cone's angle (at most 179 degrees)
  double depth(double x, double y) const { return (x - ox) * fx + (y - oy) * fy; }
  double left(double x, double y) const { return (x - ox) * fy - (y - oy) * fx; }
  double screen_x(double depth, double left) const { return 0.5 - left / (2 * depth * half_tan); }
};
Camera camera(const Pose& viewer, const FieldOfView& fov);

// A convex floor polygon (x, y points) cut to what lies at least `near` in front of the eye, as
// (depth, left) points; empty when it is all behind.
std::vector<std::pair<double, double>> clip_in_front(
    const std::vector<std::pair<double, double>>& polygon, const Camera& cam, double near);

// Facing a wall: every column's ray stopped within kBlockedDepth cells of the eye. Then the
// view shows what lies to the left and the right, so that a participant knows which way to
// turn. The web client does the same (client/web/src/first_person.ts), held to it by
// tests/clients/first-person-depths.json.
inline constexpr double kBlockedDepth = 1.5;
bool view_blocked(const std::vector<RayHit>& hits);

// From `from`, the cells of floor in a row along heading `h` (at most `max_cells`), and what
// ends the row: '#', an object's symbol, ' ' (not seen yet), or '.' when it runs past max_cells.
struct SideLook {
  int open = 0;
  char then = '.';
  friend bool operator==(const SideLook&, const SideLook&) = default;
};
SideLook look_along(const SymbolAt& symbol_at, const Cell& from, Heading h, int max_cells);

// What lies 90 degrees to the left and to the right of the viewer, as far as its cone reaches.
struct SideLooks {
  SideLook left, right;
};
SideLooks side_looks(const SymbolAt& symbol_at, const Pose& viewer, const FieldOfView& fov);

// The words for one side: "wall", "desk", "open for 4 cells, then the desk", "open for 8+
// cells"; `name_of` names an object's symbol.
std::string side_text(const SideLook& look, const std::function<std::string(char)>& name_of);

}  // namespace cdp::client
