#pragma once
// Where the map panel puts its marks, apart from drawing: one icon per object (a connected
// region of its symbol) rather than a letter per cell, and the agents' labels placed so that
// they never overlap, even at a catch when both agents share a cell.

#include <vector>

#include "logic/first_person.hpp"

namespace cdp::client {

// The cell an object's icon goes on: of each 4-connected region of one object symbol (anything
// but '.', '#' and ' '), the region's cell nearest its centroid (of equals, the first in row
// order). Regions in row order of their first cell.
struct IconPlace {
  char symbol = '#';
  Cell cell;
  int cells = 0;  // the region's size
};
std::vector<IconPlace> icon_places(int rows, int cols, const SymbolAt& symbol_at);

// Which side of its agent each label goes: above, unless the two agents are within a row and two
// columns of each other, when the one further north (the hider, if level) keeps above and the other
// goes below.
struct LabelSides {
  bool hider_below = false;
  bool seeker_below = false;
};
LabelSides label_sides(const Cell& hider, const Cell& seeker);

}  // namespace cdp::client
