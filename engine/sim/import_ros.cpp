// cdp-sim import-ros: a ROS map_server map (yaml + PGM/PNG) written as a map of our own format.
// The work is in cdp/io/ros_map.hpp; here are the options, the checks of the output's name and
// the report.

#include <cmath>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "cdp/io/map_file.hpp"
#include "cdp/io/ros_map.hpp"
#include "cdp/world/world.hpp"
#include "commands.hpp"

namespace cdp::sim {

namespace {

// "X,Y" in metres.
std::pair<double, double> parse_point(const std::string& text) {
  const auto comma = text.find(',');
  const auto bad = [&]() {
    return std::invalid_argument("--keep-around '" + text +
                                 "': expected X,Y in metres of the map frame, e.g. 1.5,-0.25");
  };
  if (comma == std::string::npos) throw bad();
  try {
    std::size_t used_x = 0, used_y = 0;
    const std::string xs = text.substr(0, comma), ys = text.substr(comma + 1);
    const double x = std::stod(xs, &used_x), y = std::stod(ys, &used_y);
    if (used_x != xs.size() || used_y != ys.size() || !std::isfinite(x) || !std::isfinite(y))
      throw bad();
    return {x, y};
  } catch (const std::logic_error&) {
    throw bad();
  }
}

// "X0,Y0,X1,Y1" in metres.
RosCrop parse_crop(const std::string& text) {
  const auto bad = [&]() {
    return std::invalid_argument(
        "--crop '" + text +
        "': expected X0,Y0,X1,Y1 in metres of the map frame with X0 < X1 and Y0 < Y1, e.g. "
        "-5,-3.5,12,8");
  };
  std::vector<double> v;
  std::size_t from = 0;
  for (int k = 0; k < 4; ++k) {
    const std::size_t comma = text.find(',', from);
    if ((k < 3) != (comma != std::string::npos)) throw bad();
    const std::string part = text.substr(from, comma == std::string::npos ? comma : comma - from);
    try {
      std::size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size() || !std::isfinite(v.back())) throw bad();
    } catch (const std::logic_error&) {
      throw bad();
    }
    from = comma + 1;
  }
  if (!(v[0] < v[2] && v[1] < v[3])) throw bad();
  return {v[0], v[1], v[2], v[3]};
}

bool valid_map_name(const std::string& s) {
  if (s.empty() || s.front() == '-') return false;
  for (char ch : s) {
    if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '-')) return false;
  }
  return true;
}

}  // namespace

int import_ros(const ImportRosOptions& o) {
  const std::filesystem::path out(o.out);
  if (out.extension() != ".yaml")
    throw std::invalid_argument("--out '" + o.out + "' must be a .yaml file");
  const std::string name = out.stem().string();
  if (!valid_map_name(name)) {
    throw std::invalid_argument(
        "--out '" + o.out +
        "': the file's stem is the map's name, so it must be lowercase letters, "
        "digits and '-'");
  }
  // The map format's own bounds (docs/maps.md), checked here so the message names the option.
  if (!(o.fov_angle > 0 && o.fov_angle <= 360))
    throw std::invalid_argument("--fov-angle must be in (0, 360] degrees");
  RosImportOptions options;
  options.cell_m = o.cell_m;
  options.spot_count = o.spots;
  options.field_of_view.angle_degrees = o.fov_angle;
  options.field_of_view.range_cells = o.fov_range;
  options.name = name;
  if (!o.keep_around.empty()) options.keep_around = parse_point(o.keep_around);
  if (!o.crop.empty()) options.crop = parse_crop(o.crop);
  options.keep_outside = o.keep_outside;
  if (o.spot_keep_off >= 0) options.spot_keep_off = o.spot_keep_off;
  options.spot_clearance_m = o.spot_clearance;
  options.clean =
      o.no_clean ? std::nullopt : std::optional<RosCleanup>(RosCleanup{o.speckle_m, o.streak_m});

  RosThresholds thresholds;
  if (o.free_thresh >= 0) thresholds.free_thresh = o.free_thresh;
  if (o.occupied_thresh >= 0) thresholds.occupied_thresh = o.occupied_thresh;
  const RosImport imported =
      import_ros_occupancy(load_ros_occupancy(o.ros_yaml, thresholds), options);
  if (!imported.occupancy.info.image_fallback.empty())
    std::cerr << "cdp-sim: warning: " << o.ros_yaml << ": "
              << imported.occupancy.info.image_fallback << "\n";
  {
    std::ofstream f(out, std::ios::binary);
    f << imported.yaml;
    if (!f) throw std::runtime_error("cannot write " + out.string());
  }
  // Read back as any map file is, so that what was written is known to load.
  const World world(load_map_file(out));
  const Map& m = world.map();
  const RosMapInfo& info = imported.occupancy.info;
  std::cout << o.ros_yaml << ": " << imported.occupancy.width << " x " << imported.occupancy.height
            << " pixels of " << info.resolution << " m, mode " << ros_map_mode_name(info.mode)
            << (info.negate ? ", negate" : "") << "\n";
  std::cout << "wrote " << out.string() << ": " << m.grid.rows() << "x" << m.grid.cols()
            << " cells of " << m.cell_size_m << " m (about " << imported.pixels_per_cell_side
            << " pixels a side), " << world.node_count() << " playable; "
            << (options.keep_around     ? "kept the free region around the point"
                : imported.kept_outside ? "kept the largest free region"
                                        : "kept the largest free region inside the building")
            << ", dropped " << imported.other_regions << " other"
            << (imported.other_regions == 1 ? "" : "s") << " (" << imported.dropped_cells
            << " cells)";
  if (imported.outside_regions > 0)
    std::cout << "; " << imported.outside_regions
              << " of the regions line a quarter of the image's edge"
              << (imported.kept_outside ? ", the one kept among them" : " (the outside)");
  std::cout << "\n";
  if (options.clean) {
    const RosCleanupReport& c = imported.cleaned;
    std::cout << "cleaned: " << c.speckles << " speck" << (c.speckles == 1 ? "" : "s") << " of "
              << "occupied pixels made free (" << c.speckle_pixels << " pixels), "
              << c.streak_pixels << " pixels of streaks made unknown (--no-clean keeps them)\n";
  }
  std::cout << "start areas: hider " << m.hider_spawn.size() << " cells, seeker "
            << m.seeker_spawn.size() << " cells\n";
  std::cout << "hiding spots (by occlusion):\n";
  for (std::size_t k = 0; k < m.hiding_spots.size(); ++k) {
    const auto& s = m.hiding_spots[k];
    std::cout << "  " << k << " " << s.name << " [" << s.cell.row << ", " << s.cell.col
              << "], seen from " << imported.spot_scores[k] << " cells\n";
  }
  return 0;
}

}  // namespace cdp::sim
