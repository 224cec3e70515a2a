// Fuzzes the ROS map_server importer (io/ros_map.hpp) from memory: the yaml's parsing, the
// image's decoding (PGM and PNG, through OpenCV) and the conversion into a map of the project's
// format. The input is
//   byte 0        the number of hiding spots asked (0 to 27: 0 and 27 are refused)
//   byte 1        the game cell: 0 the default 0.3 m, otherwise the map's resolution times
//                 byte / 16 (below 16: smaller than a pixel, refused)
//   byte 2        bit 0: keep the region around the point of bytes 3..18 (two doubles)
//   then          the yaml's text, a NUL byte, and the image file's bytes.
// A PNG's chunk checksums are recomputed before it is decoded, so that mutations of its header
// and chunks reach the decoder instead of stopping at a checksum error.
// Bad input must be a MapError; an import that succeeds must give a map that parse_map reads
// back the same, with its spots and spawn cells on the floor.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "cdp/io/map_file.hpp"
#include "cdp/io/ros_map.hpp"

namespace {

// Smaller than the importer's own limit, so that a run does not spend its time decoding large
// images: the limit's check is the same code.
constexpr long long kFuzzMaxPixels = 1 << 18;

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "ros_import_fuzz: %s\n", what);
  std::abort();
}

void check(bool ok, const char* what) {
  if (!ok) fail(what);
}

void check_import(const cdp::RosImport& im, const cdp::RosImportOptions& options) {
  const cdp::Map& map = im.map;
  const cdp::Grid& g = map.grid;
  check(static_cast<int>(map.hiding_spots.size()) == options.spot_count,
        "not the hiding spots asked for");
  check(static_cast<int>(im.spot_scores.size()) == options.spot_count, "a score per spot");
  for (const auto& s : map.hiding_spots)
    check(g.in_bounds(s.cell) && g.free(s.cell), "a hiding spot off the floor");
  check(!map.hider_spawn.empty() && !map.seeker_spawn.empty(), "no start area");
  for (const auto* cells : {&map.hider_spawn, &map.seeker_spawn})
    for (const cdp::Cell& c : *cells) check(g.free(c), "a start cell off the floor");
  int floor = 0;
  for (int i = 0; i < g.size(); ++i) floor += g.free(g.cell(i)) ? 1 : 0;
  check(floor == im.region_cells, "region_cells is not the map's floor");
  check(im.region_cells <= im.occupancy.width * im.occupancy.height, "more cells than pixels");
  const cdp::Map again = cdp::parse_map(im.yaml, "again.yaml");
  check(again.grid.rows() == g.rows() && again.grid.cols() == g.cols(),
        "the written map reads back at another size");
}

std::uint32_t crc32(const char* data, std::size_t size) {
  std::uint32_t crc = 0xffffffffu;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= static_cast<unsigned char>(data[i]);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

// The image with every complete PNG chunk's CRC made right; other images as they are.
std::string with_png_crcs(std::string_view image) {
  std::string out(image);
  if (out.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return out;
  std::size_t at = 8;
  while (at + 12 <= out.size()) {
    std::uint32_t length = 0;
    for (int k = 0; k < 4; ++k) length = length << 8 | static_cast<unsigned char>(out[at + k]);
    if (length > out.size() - at - 12) break;
    const std::uint32_t crc = crc32(out.data() + at + 4, 4 + length);
    for (int k = 0; k < 4; ++k)
      out[at + 8 + length + k] = static_cast<char>(crc >> (8 * (3 - k)) & 0xffu);
    at += 12 + length;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  cdp::RosImportOptions options;
  options.spot_count = data[0] % 28;
  const int cell = data[1];
  const bool keep = (data[2] & 1) != 0;
  std::size_t at = 3;
  if (keep) {
    if (size < at + 16) return 0;
    double x = 0, y = 0;
    std::memcpy(&x, data + at, sizeof x);
    std::memcpy(&y, data + at + 8, sizeof y);
    options.keep_around = {x, y};
    at += 16;
  }
  const std::string_view rest(reinterpret_cast<const char*>(data) + at, size - at);
  const std::size_t nul = rest.find('\0');
  if (nul == std::string_view::npos) return 0;
  try {
    const cdp::RosMapInfo info = cdp::parse_ros_map_info(rest.substr(0, nul), "fuzz.yaml");
    cdp::RosOccupancy occ =
        cdp::decode_ros_occupancy(info, with_png_crcs(rest.substr(nul + 1)), kFuzzMaxPixels);
    check(occ.width > 0 && occ.height > 0, "an empty image decoded");
    check(static_cast<long long>(occ.width) * occ.height <= kFuzzMaxPixels,
          "an image over the limit decoded");
    check(occ.data.size() == static_cast<std::size_t>(occ.width) * occ.height,
          "not one value per pixel");
    for (const std::int8_t v : occ.data)
      check(v == cdp::kRosUnknown || (v >= 0 && v <= 100), "an occupancy out of -1, 0..100");
    if (cell != 0) options.cell_m = info.resolution * cell / 16.0;
    const cdp::RosImport im = cdp::import_ros_occupancy(std::move(occ), options);
    check_import(im, options);
  } catch (const cdp::MapError& e) {
    if (e.file() != "fuzz.yaml" || e.message().empty()) fail("a MapError without file or message");
  }
  return 0;
}
