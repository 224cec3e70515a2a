#include "logic/plan_marks.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>

namespace cdp::client {

namespace {

bool is_object(char s) { return s != '.' && s != '#' && s != ' '; }

// The region of `start`'s symbol that holds `start`, marking its cells in `seen`.
std::vector<Cell> flood(int rows, int cols, const SymbolAt& symbol_at, Cell start,
                        std::vector<char>& seen) {
  const char sym = symbol_at(start);
  std::vector<Cell> region{start}, todo{start};
  seen[static_cast<std::size_t>(start.row * cols + start.col)] = 1;
  while (!todo.empty()) {
    const Cell c = todo.back();
    todo.pop_back();
    for (const Cell n : {Cell{c.row - 1, c.col}, Cell{c.row + 1, c.col}, Cell{c.row, c.col - 1},
                         Cell{c.row, c.col + 1}}) {
      if (n.row < 0 || n.col < 0 || n.row >= rows || n.col >= cols) continue;
      char& mark = seen[static_cast<std::size_t>(n.row * cols + n.col)];
      if (mark || symbol_at(n) != sym) continue;
      mark = 1;
      region.push_back(n);
      todo.push_back(n);
    }
  }
  return region;
}

Cell nearest_centroid(std::vector<Cell> region) {
  std::sort(region.begin(), region.end(), [](const Cell& a, const Cell& b) {
    return a.row != b.row ? a.row < b.row : a.col < b.col;
  });
  double sr = 0, sc = 0;
  for (const Cell& c : region) sr += c.row, sc += c.col;
  const double n = static_cast<double>(region.size());
  Cell best = region.front();
  double best_d = std::numeric_limits<double>::infinity();
  for (const Cell& c : region) {
    const double dr = c.row - sr / n, dc = c.col - sc / n;
    const double d = dr * dr + dc * dc;
    if (d < best_d - 1e-9) {  // of equals, the first in row order
      best = c;
      best_d = d;
    }
  }
  return best;
}

}  // namespace

std::vector<IconPlace> icon_places(int rows, int cols, const SymbolAt& symbol_at) {
  std::vector<IconPlace> places;
  std::vector<char> seen(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), 0);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (seen[static_cast<std::size_t>(r * cols + c)] || !is_object(symbol_at({r, c}))) continue;
      const std::vector<Cell> region = flood(rows, cols, symbol_at, {r, c}, seen);
      places.push_back(
          {symbol_at({r, c}), nearest_centroid(region), static_cast<int>(region.size())});
    }
  }
  return places;
}

LabelSides label_sides(const Cell& hider, const Cell& seeker) {
  // Two columns apart, a name wider than a cell would still touch the other's.
  const bool near = std::abs(hider.row - seeker.row) <= 1 && std::abs(hider.col - seeker.col) <= 2;
  if (!near) return {};
  if (seeker.row < hider.row) return {true, false};
  return {false, true};
}

}  // namespace cdp::client
