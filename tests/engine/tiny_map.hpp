#pragma once
// Tiny maps written inline in tests, as ASCII rows:
//   '.' floor   '#' wall   'T' a table, 'B' a box (objects)   'h' / 's' hider / seeker spawn
// Hiding spots are given by cell; the field of view defaults to the maps' defaults.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cdp/io/map_file.hpp"
#include "cdp/world/world.hpp"

namespace cdp::testing {

struct TinySpot {
  std::string name;
  int row;
  int col;
};

inline std::string tiny_map_yaml(const std::vector<std::string>& rows,
                                 const std::vector<TinySpot>& spots, double fov_angle = 90,
                                 double fov_range = 8, int connectivity = 8) {
  std::string y =
      "name: tiny\nconnectivity: " + std::to_string(connectivity) +
      "\nfield_of_view: {angle: " + std::to_string(fov_angle) +
      ", range: " + std::to_string(fov_range) +
      "}\nlegend:\n  '.': floor\n  '#': wall\n  'T': {object: table}\n  'B': {object: box}\n"
      "  'h': {spawn: hider}\n  's': {spawn: seeker}\ngrid: |\n";
  for (const auto& r : rows) y += "  " + r + "\n";
  y += "hiding_spots:\n";
  for (const auto& s : spots) {
    y += "  - {name: " + s.name + ", cell: [" + std::to_string(s.row) + ", " +
         std::to_string(s.col) + "]}\n";
  }
  return y;
}

inline std::shared_ptr<const World> tiny_world(const std::vector<std::string>& rows,
                                               std::vector<TinySpot> spots = {},
                                               double fov_angle = 90, double fov_range = 8,
                                               int connectivity = 8) {
  if (spots.empty()) {
    // One spot on the first floor cell, so that the map is valid.
    for (int r = 0; r < static_cast<int>(rows.size()) && spots.empty(); ++r) {
      for (int c = 0; c < static_cast<int>(rows[static_cast<std::size_t>(r)].size()); ++c) {
        if (rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] == '.') {
          spots.push_back({"spot", r, c});
          break;
        }
      }
    }
  }
  return World::build(
      parse_map(tiny_map_yaml(rows, spots, fov_angle, fov_range, connectivity), "tiny.yaml"));
}

}  // namespace cdp::testing
