#include "cdp/session/role_views.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include "cdp/world/visibility.hpp"
#include "cdp/world/world.hpp"

namespace cdp::session {

namespace {

// The faces of walls and objects the hider has in its cone and in line of sight.
std::vector<std::pair<Cell, char>> blocked_in_view(const World& world, const Pose& hider) {
  const Map& map = world.map();
  const int range = static_cast<int>(std::ceil(map.field_of_view.range_cells));
  std::vector<std::pair<Cell, char>> blocked;
  for (int r = hider.cell.row - range; r <= hider.cell.row + range; ++r) {
    for (int c = hider.cell.col - range; c <= hider.cell.col + range; ++c) {
      const Cell cell{r, c};
      if (!world.grid().in_bounds(cell) || !world.grid().blocked(cell)) continue;
      if (in_cone(hider, cell, map.field_of_view) && line_of_sight(world.grid(), hider.cell, cell))
        blocked.emplace_back(cell, map_symbol(map, cell));
    }
  }
  return blocked;
}

}  // namespace

StateMessage hider_state(const World& world, const Pose& hider, const Pose& seeker, int step,
                         int step_limit, bool show_layout, std::string status) {
  StateMessage m;
  m.step = step;
  m.step_limit = step_limit;
  m.hider = hider;
  const NodeSet seen = world.visibility().visible(world.node_of(hider.cell), hider.heading);
  for (int n = 0; n < world.node_count(); ++n) {
    if (seen.contains(n)) m.view.push_back(world.cell_of(n));
  }
  if (world.sees(hider, seeker.cell)) m.seeker = seeker;
  if (!show_layout) m.blocked_in_view = blocked_in_view(world, hider);
  m.status = std::move(status);
  return m;
}

}  // namespace cdp::session
