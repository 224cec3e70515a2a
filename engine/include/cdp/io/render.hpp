#pragma once
// Pictures of a world, drawn with OpenCV: the map with its objects, hiding spots and spawn
// cells, optionally both agents with their fields of view. Text frames for terminals too.

#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "cdp/game/match.hpp"
#include "cdp/inference/cdp_map.hpp"

namespace cdp {

struct RenderOptions {
  int cell_pixels = 24;
  bool label_spots = true;           // number each hiding spot and list the names under the map
  bool show_spawn = true;            // tint the cells each side may start on
  bool object_colours = true;        // each object its own colour; off: all objects one grey
  std::optional<MatchState> agents;  // draw both agents and the cells each one sees
};

// The map as a BGR image.
cv::Mat render_map(const World& world, const RenderOptions& options = {});

// The CDP heatmap (like the paper's Fig. 3, bottom): every playable cell coloured by
// strategy_div from blue (all strategies agree) to red (the most distinct actions), the Critical
// Decision Points (strategy_div >= theta) outlined, and a colour key.
cv::Mat render_cdp_heatmap(const World& world, const CdpMap& cdp,
                           const RenderOptions& options = {});

// Writes an image as PNG; throws std::runtime_error naming the file when it cannot.
void write_png(const cv::Mat& image, const std::filesystem::path& file);

// A text frame: the grid (walls '#', floor '.', objects by their file symbol), hiding spots by
// their index (0-9, then a-z), the hider 'H' and seeker 'S' with the seeker's field of view
// as ':' over floor.
std::string ascii_frame(const World& world, const MatchState& state);

}  // namespace cdp
