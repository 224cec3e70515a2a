#pragma once
// The project's own map format: YAML with an ASCII grid, a legend, named hiding spots, spawn
// cells marked in the grid, connectivity and field of view (docs/maps.md). The reader checks
// everything a hand-edited file can get wrong and names the file, line, column or field.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cdp/world/map.hpp"

namespace cdp {

// A bad map file. what() reads "FILE:LINE:COLUMN: message" (lines and columns from 1), or
// "FILE: message" when no place in the file applies.
class MapError : public std::runtime_error {
 public:
  MapError(std::string file, int line, int column, std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }      // 0 when unknown
  int column() const { return column_; }  // 0 when unknown
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string message_;
};

// Parses and validates map text; `source` names it in errors.
Map parse_map(std::string_view text, const std::string& source);

// Reads and validates a map file. The map's `name` must equal the file's stem.
// A ROS map_server yaml (one with an `image` field; see io/ros_map.hpp) is imported instead, with
// the default RosImportOptions, and named after its file (ros_map_default_name).
Map load_map_file(const std::filesystem::path& file);

// The map files (*.yaml) in a folder, sorted by name: ours and ROS map_server ones alike.
std::vector<std::filesystem::path> list_map_files(const std::filesystem::path& dir);

// A map given on a command line: a path to a file, or the name of a map in `maps_dir`.
// Throws std::invalid_argument naming the value and the maps that exist.
std::filesystem::path resolve_map(std::string_view name_or_path,
                                  const std::filesystem::path& maps_dir);

}  // namespace cdp
