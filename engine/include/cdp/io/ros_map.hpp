#pragma once
// Occupancy maps in the ROS map_server format (a `.yaml` naming an image, as written by
// map_saver and read by nav2_map_server), and their import into the project's map format.
//
// Reading follows nav2_map_server's loader: the image's pixels become an occupancy grid of -1
// (unknown) and 0..100 (free .. occupied) by the yaml's `mode`, `negate` and thresholds. Importing
// then down-samples that grid to game cells, keeps one connected free region, crops to it, and
// chooses spawn areas and hiding spots where the map has no labels (docs/maps.md, "Importing ROS
// maps", has every rule and where it departs from map_server).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cdp/world/map.hpp"

namespace cdp {

// map_server's three ways to turn a pixel into an occupancy value.
enum class RosMapMode : std::uint8_t { Trinary, Scale, Raw };
std::string_view ros_map_mode_name(RosMapMode m);

// The fields of a map_server yaml.
struct RosMapInfo {
  std::filesystem::path yaml;   // the file read
  std::filesystem::path image;  // `image`, resolved against the yaml's folder when relative
  double resolution = 0;        // metres per pixel
  double origin_x = 0;          // the pose of the image's lower-left corner in the map frame
  double origin_y = 0;
  double origin_yaw = 0;  // radians, counter-clockwise
  bool negate = false;
  double occupied_thresh = 0;
  double free_thresh = 0;
  RosMapMode mode = RosMapMode::Trinary;
  int image_line = 0;  // where `image` is in the yaml (from 1), for the messages about the image
  int image_column = 0;
  // Set when `image` was an absolute path that does not exist here and the image was taken from
  // beside the yaml under its base name instead (maps shared from another machine often name
  // their image so; map_server would fail): what was done, for a warning.
  std::string image_fallback;
  // Set for a threshold that is not the yaml's but was given to the import (RosThresholds).
  bool free_thresh_given = false;
  bool occupied_thresh_given = false;
};

// Thresholds that replace the yaml's, for a map whose yaml says "free" of what is not: some
// published track and building maps paint the unmapped area a light grey that their own
// free_thresh reads as free.
struct RosThresholds {
  std::optional<double> free_thresh;
  std::optional<double> occupied_thresh;
};

// The occupancy values of nav_msgs/OccupancyGrid.
inline constexpr std::int8_t kRosUnknown = -1;
inline constexpr std::int8_t kRosFree = 0;
inline constexpr std::int8_t kRosOccupied = 100;

// The map as map_server would serve it, but kept in image order: row 0 is the image's top row
// (the map's far side from the origin), so that it prints like the picture.
struct RosOccupancy {
  RosMapInfo info;
  int width = 0;
  int height = 0;
  std::vector<std::int8_t> data;  // row-major, width * height: -1, or 0..100
  std::int8_t at(int row, int col) const {
    return data[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                static_cast<std::size_t>(col)];
  }
};

// True when `text` is a YAML mapping with an `image` key: a map_server file, not one of ours
// (our format has no such field, so the two cannot be confused).
bool is_ros_map_yaml(std::string_view text);

// Reads the yaml; errors are MapError at the offending field ("FILE:LINE:COLUMN: message").
RosMapInfo read_ros_map_info(const std::filesystem::path& yaml);
RosMapInfo parse_ros_map_info(std::string_view text, const std::filesystem::path& yaml,
                              const RosThresholds& thresholds = {});

// The largest image read: 8192 x 8192 pixels (a 410 m square at map_saver's 5 cm), far above
// any room the game is played in. A larger size in an image's header is refused before the image
// is decoded, so that a header cannot make the reader allocate gigabytes.
inline constexpr long long kRosMaxImagePixels = 8192LL * 8192LL;

// Reads the yaml and its image and interprets every pixel as nav2_map_server does, with the
// thresholds given instead of the yaml's where there are (each in [0, 1], free below occupied).
RosOccupancy load_ros_occupancy(const std::filesystem::path& yaml,
                                const RosThresholds& thresholds = {});
// The same for an image held in memory: `image` is the image file's bytes (a PGM, or another
// Netpbm image, or a PNG) for the yaml read as `info`. Errors are MapError naming info.yaml at its
// `image` field; an image whose header gives more than `max_pixels` pixels is refused unread.
RosOccupancy decode_ros_occupancy(const RosMapInfo& info, std::string_view image,
                                  long long max_pixels = kRosMaxImagePixels);

// How an occupancy value counts for the game. Occupied only at 100 and free below it, as nav2's
// costmap static layer reads a map by default (lethal_threshold 100, trinary_costmap): the
// intermediate values of `scale` and `raw` maps are passable, only -1 is unknown.
enum class PixelClass : std::uint8_t { Free, Occupied, Unknown };
PixelClass classify(std::int8_t occupancy);

// A rectangle of the map frame, in metres: x0 < x1, y0 < y1.
struct RosCrop {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// SLAM noise cleared from the occupancy before it is down-sampled (docs/maps.md, "Cleaning SLAM
// noise"). A lone occupied speck in free space would block a whole game cell (any occupied pixel
// blocks one), and a laser streak, free pixels in a thin line out through a gap into the unknown,
// would become a corridor of one-cell tips where hiding spots land.
struct RosCleanup {
  // An occupied blob (8-connected) that fits in a square this wide and has only free pixels
  // around it is a lone return, and becomes free. 0.05 m is one pixel at map_saver's 5 cm: laser
  // speckle. Not more by default: the nav2 depot's shelf posts, 10 cm wide, are 2 pixels, and
  // they are there.
  double speckle_m = 0.05;
  // Free pixels that no square this wide of free pixels covers (a morphological opening of the
  // free space) are streaks, and become unknown. 0.15 m is half a person's width: no one passes
  // there, and the 0.3 m cells would not keep it either.
  double streak_m = 0.15;
};

// What the cleaning changed, for the import's report.
struct RosCleanupReport {
  int speckles = 0;        // occupied blobs made free
  int speckle_pixels = 0;  // their pixels
  int streak_pixels = 0;   // free pixels made unknown
};

// Clears `occ` of speckle and streaks as `c` says. The widths are floored to whole pixels (the
// streak's then rounded up to an odd number, so that its square has a centre): a speckle width
// under one pixel, or a streak width under two, clears nothing.
RosCleanupReport clean_ros_occupancy(RosOccupancy& occ, const RosCleanup& c);

struct RosImportOptions {
  double cell_m = 0.3;  // the game cell's side in metres, >= the map's resolution
  // Keep the connected free region holding this point of the map frame (metres), instead of the
  // largest one.
  std::optional<std::pair<double, double>> keep_around;
  // Only the pixels whose centres lie in this rectangle count; the others are unknown.
  std::optional<RosCrop> crop;
  // The outside: free regions that line at least a quarter of the image's edge (a yard, a car
  // park, the free value painted around a building). Without keep_around, the largest region
  // that is not the outside is kept, unless every region is; with keep_outside, the largest of
  // all.
  bool keep_outside = false;
  int spot_count = 7;  // hiding spots to choose, 1..26
  // How many steps the spots keep off the two start centres. Default: a quarter of the way
  // between the two starts, and at least kSpawnRadius + 1 (outside the start areas and off their
  // edge), so that no strategy is over before it begins.
  std::optional<int> spot_keep_off;
  // Room for a person at a spot, in metres: a square of playable cells at least this wide holds
  // it (0.5 m, a person's shoulders; rounded up to whole cells; 0: any cell).
  double spot_clearance_m = 0.5;
  // SLAM noise cleared before down-sampling; nullopt keeps the occupancy as the image gives it.
  std::optional<RosCleanup> clean = RosCleanup{};
  FieldOfView field_of_view;
  std::string name;  // the map's name; empty: made from the yaml's file name
};

// What an import made, for the command's report and the tests.
struct RosImport {
  RosOccupancy occupancy;
  Map map;                       // parsed back from `yaml`, so it is exactly what a file would load
  std::string yaml;              // the map in the project's format
  int region_cells = 0;          // playable cells kept
  int other_regions = 0;         // free regions dropped
  int dropped_cells = 0;         // their cells
  int outside_regions = 0;       // of all the regions, the outside (see keep_outside)
  bool kept_outside = false;     // the region kept is the outside
  int pixels_per_cell_side = 0;  // rounded, for the report
  std::vector<int> spot_scores;  // each hiding spot's visibility score, in spot order
  RosCleanupReport cleaned;      // what the cleaning changed (all 0 without it)
};

// The import's bounds, each refused with an error that names it: a game cell at most this many
// pixels a side (map_saver's 5 cm pixels and the default 0.3 m cells make 6), and at most
// kMaxPlayableCells game cells in the region kept (map.hpp).
inline constexpr int kRosMaxPixelsPerCellSide = 1000;

// Imports `yaml` with `options`. Errors (bad yaml, unreadable image, no playable area, a
// --keep-around point outside the free space) are MapError naming the file and what is wrong.
RosImport import_ros_map(const std::filesystem::path& yaml, const RosImportOptions& options);
// The same for a map already read (load_ros_occupancy, decode_ros_occupancy): the errors and the
// default name come from its info.yaml.
RosImport import_ros_occupancy(RosOccupancy occupancy, const RosImportOptions& options);

// The name a map imported from `yaml` gets by default: the file's stem in lowercase, other
// characters than letters and digits turned into '-'.
std::string ros_map_default_name(const std::filesystem::path& yaml);

}  // namespace cdp
