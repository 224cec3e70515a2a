#include "cdp/world/grid.hpp"

#include <stdexcept>

namespace cdp {

namespace {
constexpr std::array<std::string_view, kHeadingCount> kHeadingNames{"E", "NE", "N", "NW",
                                                                    "W", "SW", "S", "SE"};
constexpr std::array<std::string_view, kActionCount> kActionNames{"stay", "E",  "NE", "N", "NW",
                                                                  "W",    "SW", "S",  "SE"};
}  // namespace

std::string_view heading_name(Heading h) { return kHeadingNames[static_cast<std::size_t>(h)]; }
std::string_view action_name(Action a) { return kActionNames[static_cast<std::size_t>(a)]; }

std::optional<Heading> parse_heading(std::string_view name) {
  for (int i = 0; i < kHeadingCount; ++i) {
    const auto h = static_cast<Heading>(i);
    if (heading_name(h) == name) return h;
  }
  return std::nullopt;
}

std::optional<Action> parse_action(std::string_view name) {
  for (Action a : kAllActions) {
    if (action_name(a) == name) return a;
  }
  return std::nullopt;
}

Grid::Grid(int rows, int cols, std::vector<CellKind> kinds, std::vector<int> object_ids,
           std::vector<std::string> object_names, Connectivity connectivity)
    : rows_(rows),
      cols_(cols),
      kinds_(std::move(kinds)),
      object_ids_(std::move(object_ids)),
      object_names_(std::move(object_names)),
      connectivity_(connectivity) {
  if (rows_ <= 0 || cols_ <= 0) throw std::invalid_argument("Grid: empty grid");
  const auto n = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_);
  if (kinds_.size() != n || object_ids_.size() != n) {
    throw std::invalid_argument("Grid: cell arrays do not match the grid size");
  }
  legal_mask_.assign(n, 0);
  for (int i = 0; i < size(); ++i) {
    const Cell from = cell(i);
    if (blocked(from)) continue;
    std::uint16_t mask = 1u << static_cast<int>(Action::Stay);
    for (int h = 0; h < kHeadingCount; ++h) {
      const Offset o = heading_offset(static_cast<Heading>(h));
      const bool diagonal = o.drow != 0 && o.dcol != 0;
      if (diagonal && connectivity_ == Connectivity::Four) continue;
      const Cell to{from.row + o.drow, from.col + o.dcol};
      if (blocked(to)) continue;
      // No cutting corners: a diagonal move passes both orthogonal neighbours.
      if (diagonal &&
          (blocked({from.row + o.drow, from.col}) || blocked({from.row, from.col + o.dcol}))) {
        continue;
      }
      mask |=
          static_cast<std::uint16_t>(1u << static_cast<int>(move_towards(static_cast<Heading>(h))));
    }
    legal_mask_[static_cast<std::size_t>(i)] = mask;
  }
}

std::optional<std::string_view> Grid::object_at(Cell c) const {
  if (!in_bounds(c)) return std::nullopt;
  const int id = object_ids_[static_cast<std::size_t>(index(c))];
  if (id < 0) return std::nullopt;
  return object_names_[static_cast<std::size_t>(id)];
}

std::vector<Cell> Grid::object_cells(std::string_view name) const {
  std::vector<Cell> cells;
  for (int i = 0; i < size(); ++i) {
    const int id = object_ids_[static_cast<std::size_t>(i)];
    if (id >= 0 && object_names_[static_cast<std::size_t>(id)] == name) cells.push_back(cell(i));
  }
  return cells;
}

std::vector<Action> Grid::legal_actions(Cell from) const {
  std::vector<Action> actions;
  if (!in_bounds(from)) return actions;
  for (Action a : kAllActions) {
    if (is_legal(from, a)) actions.push_back(a);
  }
  return actions;
}

}  // namespace cdp
