#pragma once
// The grid world: cells, poses (a cell and one of 8 headings) and the 9 actions (a move to one of
// the 8 neighbours, or stay). This is the paper's s_w: "the map of the shared environment is
// discretized into a grid, and each map cell is represented as a node in an undirected graph".

#include <array>
#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cdp {

struct Cell {
  int row = 0;
  int col = 0;
  friend constexpr auto operator<=>(const Cell&, const Cell&) = default;
};

// Headings counter-clockwise from east, 45 degrees apart. Rows grow downwards (row 0 is the top
// line of the map file), so "north" is row - 1.
enum class Heading : std::uint8_t { E = 0, NE, N, NW, W, SW, S, SE };
inline constexpr int kHeadingCount = 8;

struct Offset {
  int drow = 0;
  int dcol = 0;
};

constexpr Offset heading_offset(Heading h) {
  constexpr std::array<Offset, kHeadingCount> offsets{
      {{0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}, {1, 0}, {1, 1}}};
  return offsets[static_cast<std::size_t>(h)];
}
constexpr double heading_degrees(Heading h) { return 45.0 * static_cast<int>(h); }
std::string_view heading_name(Heading h);
std::optional<Heading> parse_heading(std::string_view name);  // "E", "NE", ... or none

struct Pose {
  Cell cell;
  Heading heading = Heading::E;
  friend constexpr bool operator==(const Pose&, const Pose&) = default;
};

// An action is a move towards one of the 8 headings (the mover then faces that way) or Stay
// (the heading is kept). The paper: "the action space of the seeker consists of transitions to
// each adjacent cell from an inhabited cell"; the hider has the same action space.
enum class Action : std::uint8_t { Stay = 0, E, NE, N, NW, W, SW, S, SE };
inline constexpr int kActionCount = 9;
inline constexpr std::array<Action, kActionCount> kAllActions{Action::Stay, Action::E,  Action::NE,
                                                              Action::N,    Action::NW, Action::W,
                                                              Action::SW,   Action::S,  Action::SE};

constexpr bool is_move(Action a) { return a != Action::Stay; }
constexpr Heading action_heading(Action a) {  // precondition: is_move(a)
  return static_cast<Heading>(static_cast<int>(a) - 1);
}
constexpr Action move_towards(Heading h) { return static_cast<Action>(static_cast<int>(h) + 1); }
std::string_view action_name(Action a);
std::optional<Action> parse_action(std::string_view name);

enum class CellKind : std::uint8_t { Floor, Wall, Object };

// 4-connected grids allow only the orthogonal moves; 8-connected ones also the diagonals.
enum class Connectivity : std::uint8_t { Four = 4, Eight = 8 };

class Grid {
 public:
  // kinds and object_ids are row-major, rows * cols long; object_ids[i] indexes object_names
  // for Object cells and is -1 elsewhere.
  Grid(int rows, int cols, std::vector<CellKind> kinds, std::vector<int> object_ids,
       std::vector<std::string> object_names, Connectivity connectivity);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int size() const { return rows_ * cols_; }
  Connectivity connectivity() const { return connectivity_; }

  bool in_bounds(Cell c) const {
    return c.row >= 0 && c.row < rows_ && c.col >= 0 && c.col < cols_;
  }
  int index(Cell c) const { return c.row * cols_ + c.col; }
  Cell cell(int index) const { return {index / cols_, index % cols_}; }

  CellKind kind(Cell c) const { return kinds_[static_cast<std::size_t>(index(c))]; }
  // Walls and objects block both movement and sight; outside the grid counts as blocked.
  bool blocked(Cell c) const { return !in_bounds(c) || kind(c) != CellKind::Floor; }
  bool free(Cell c) const { return !blocked(c); }

  // The object's name at c, or nullopt when c holds no object.
  std::optional<std::string_view> object_at(Cell c) const;
  const std::vector<std::string>& object_names() const { return object_names_; }
  // The object cells of one object, in row-major order.
  std::vector<Cell> object_cells(std::string_view name) const;

  // A move is legal when it stays on free cells, is allowed by the connectivity, and a diagonal
  // move does not cut a blocked corner (both orthogonal neighbours it passes must be free).
  // Stay is legal on every free cell.
  bool is_legal(Cell from, Action a) const {
    return (legal_mask_[static_cast<std::size_t>(index(from))] >> static_cast<int>(a)) & 1u;
  }
  // Precondition: is_legal(p.cell, a).
  static Pose apply(const Pose& p, Action a) {
    if (!is_move(a)) return p;
    const Heading h = action_heading(a);
    const Offset o = heading_offset(h);
    return {{p.cell.row + o.drow, p.cell.col + o.dcol}, h};
  }
  // Bit a is set when action a is legal from the cell with this index.
  std::uint16_t legal_mask(int index) const { return legal_mask_[static_cast<std::size_t>(index)]; }
  std::vector<Action> legal_actions(Cell from) const;

 private:
  int rows_;
  int cols_;
  std::vector<CellKind> kinds_;
  std::vector<int> object_ids_;
  std::vector<std::string> object_names_;
  Connectivity connectivity_;
  std::vector<std::uint16_t> legal_mask_;
};

}  // namespace cdp
