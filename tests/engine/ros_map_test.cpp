// ROS map_server maps: the yaml's fields and their errors, every pixel rule of nav2_map_server
// (trinary, scale, raw, negate, thresholds compared exactly, RGB averaged, alpha), the
// down-sampling rule, the choice of region, spawn areas and hiding spots, and direct loading.
// The fixtures are small PGM and PNG files written here; a last test reads the real maps of
// $CDP_ROS_MAPS_DIR (default: ../shared/maps/ros beside the repository) and skips without them.

#include "cdp/io/ros_map.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "cdp/io/map_file.hpp"
#include "cdp/world/hiding_spots.hpp"
#include "cdp/world/world.hpp"
#include "tiny_map.hpp"

namespace cdp {
namespace {

namespace fs = std::filesystem;

bool contains(const std::string& haystack, std::string_view needle) {
  return haystack.find(needle) != std::string::npos;
}

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("cdp-ros-map-test-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, std::string_view text) const {
    const fs::path file = path_ / name;
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }

 private:
  fs::path path_;
};

// A binary PGM (P5) with `#` comment lines in its header, as map_saver writes them.
fs::path write_pgm(const TempDir& dir, const std::string& name, int width, int height,
                   const std::vector<std::uint8_t>& pixels, int maxval = 255) {
  std::string text = "P5\n# CREATOR: a test 0.050 m/pix\n" + std::to_string(width) + " " +
                     std::to_string(height) + "\n# a comment between the size and maxval\n" +
                     std::to_string(maxval) + "\n";
  text.append(pixels.begin(), pixels.end());
  return dir.write(name, text);
}

std::string yaml_text(const std::string& image, const std::string& extra = "",
                      double free_thresh = 0.196, double occupied_thresh = 0.65, int negate = 0,
                      double resolution = 0.05) {
  std::ostringstream y;
  y << "image: " << image << "\nresolution: " << resolution
    << "\norigin: [0.0, 0.0, 0.0]\nnegate: " << negate << "\noccupied_thresh: " << occupied_thresh
    << "\nfree_thresh: " << free_thresh << "\n"
    << extra;
  return y.str();
}

std::vector<int> row_values(const RosOccupancy& o, int row) {
  std::vector<int> v;
  for (int c = 0; c < o.width; ++c) v.push_back(o.at(row, c));
  return v;
}

// The message of the MapError `f` throws; a failure when it throws none.
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const MapError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no MapError";
  return "";
}

// ---------------------------------------------------------------------------------------------
// The yaml.

TEST(RosMapInfo, ReadsEveryFieldAndResolvesTheImageAgainstTheYamlsFolder) {
  TempDir dir;
  fs::create_directories(dir.path() / "sub");
  const fs::path y = dir.write("sub/lab.yaml", R"(image: "pictures/lab.pgm"
resolution: 0.025
origin: [-1.5, 2.25, 0.5]
negate: 1
occupied_thresh: 0.7
free_thresh: 0.2
mode: "scale"
unrelated_key: ignored as map_server ignores it
)");
  const RosMapInfo info = read_ros_map_info(y);
  EXPECT_EQ(info.image, dir.path() / "sub" / "pictures" / "lab.pgm");
  EXPECT_EQ(info.resolution, 0.025);
  EXPECT_EQ(info.origin_x, -1.5);
  EXPECT_EQ(info.origin_y, 2.25);
  EXPECT_EQ(info.origin_yaw, 0.5);
  EXPECT_TRUE(info.negate);
  EXPECT_EQ(info.occupied_thresh, 0.7);
  EXPECT_EQ(info.free_thresh, 0.2);
  EXPECT_EQ(info.mode, RosMapMode::Scale);
  // No mode: trinary; negate as a bool; an absolute image path stays as it is.
  const RosMapInfo plain = parse_ros_map_info(
      "image: /maps/x.png\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: false\noccupied_thresh: "
      "0.65\nfree_thresh: 0.196\n",
      dir.path() / "x.yaml");
  EXPECT_EQ(plain.mode, RosMapMode::Trinary);
  EXPECT_FALSE(plain.negate);
  EXPECT_EQ(plain.image, fs::path("/maps/x.png"));
}

TEST(RosMapInfo, IsDetectedByItsImageField) {
  EXPECT_TRUE(is_ros_map_yaml("image: a.pgm\nresolution: 0.05\n"));
  EXPECT_FALSE(is_ros_map_yaml("name: x\nlegend: {}\n"));
  EXPECT_FALSE(is_ros_map_yaml("- image: a.pgm\n"));  // a list, not a mapping
  EXPECT_FALSE(is_ros_map_yaml("image: [unclosed\n"));
}

TEST(RosMapInfo, MissingFieldsAreNamed) {
  const std::string good = yaml_text("a.pgm");
  for (const char* field :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    std::string text;
    std::istringstream in(good);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind(std::string(field) + ":", 0) != 0) text += line + "\n";
    }
    const std::string what = error_of([&] { parse_ros_map_info(text, "m.yaml"); });
    EXPECT_EQ(what, std::string("m.yaml:1:1: missing required field '") + field + "'") << text;
  }
}

TEST(RosMapInfo, BadValuesArePlacedAtTheirLine) {
  const auto err = [](const std::string& text) {
    return error_of([&] { parse_ros_map_info(text, "m.yaml"); });
  };
  // Thresholds out of order: line 6 is free_thresh.
  EXPECT_EQ(err(yaml_text("a.pgm", "", 0.7, 0.65)),
            "m.yaml:6:14: thresholds out of order: free_thresh (0.7) must be below occupied_thresh "
            "(0.65)");
  EXPECT_EQ(err(yaml_text("a.pgm", "", 0.5, 0.5)),
            "m.yaml:6:14: thresholds out of order: free_thresh (0.5) must be below occupied_thresh "
            "(0.5)");
  EXPECT_TRUE(contains(err(yaml_text("a.pgm", "", 0.1, 1.5)),
                       "m.yaml:5:18: occupied_thresh must be in [0, 1]"));
  EXPECT_TRUE(contains(err(yaml_text("a.pgm", "", -0.1, 0.5)),
                       "m.yaml:6:14: free_thresh must be in [0, 1]"));
  EXPECT_EQ(err(yaml_text("a.pgm", "mode: ternary\n")),
            "m.yaml:7:7: mode must be trinary, scale or raw, not 'ternary'");
  EXPECT_EQ(err(yaml_text("a.pgm", "", 0.196, 0.65, 2)),
            "m.yaml:4:9: negate must be 0 or 1 (or false/true), not '2'");
  EXPECT_TRUE(contains(err(yaml_text("a.pgm", "", 0.196, 0.65, 0, -1)),
                       "m.yaml:2:13: resolution must be a positive"));
  EXPECT_TRUE(contains(err("image: a.pgm\nresolution: 0.05\norigin: [0, 0]\nnegate: "
                           "0\noccupied_thresh: 0.65\nfree_thresh: 0.1\n"),
                       "m.yaml:3:9: origin must be [x, y, yaw]"));
  EXPECT_TRUE(contains(err("image: a.pgm\nresolution: fine\n"),
                       "m.yaml:2:13: resolution must be a number, not 'fine'"));
  EXPECT_TRUE(contains(err("image: ''\n"), "m.yaml:1:8: image must name the map's image file"));
  EXPECT_TRUE(contains(err("image: [a\n"), "m.yaml:2:1: not valid YAML"));
}

// A map shared from another machine names its image by that machine's absolute path; the image
// beside the yaml under its base name is read instead, and the info says so for a warning.
TEST(RosMapImage, AnAbsoluteImagePathFromElsewhereFallsBackToTheImageBesideTheYaml) {
  TempDir dir;
  write_pgm(dir, "lab.pgm", 4, 3, std::vector<std::uint8_t>(12, 254));
  const fs::path y = dir.write("lab.yaml", yaml_text("/home/someone/maps/lab.pgm"));
  const RosOccupancy occ = load_ros_occupancy(y);
  EXPECT_EQ(occ.info.image, dir.path() / "lab.pgm");
  EXPECT_EQ(occ.width, 4);
  EXPECT_TRUE(contains(occ.info.image_fallback,
                       "image '/home/someone/maps/lab.pgm' does not exist here; read '" +
                           (dir.path() / "lab.pgm").string() + "' beside the yaml instead"))
      << occ.info.image_fallback;
  // A relative path, or an absolute one that exists, is read as given, with no note.
  EXPECT_TRUE(
      load_ros_occupancy(dir.write("rel.yaml", yaml_text("lab.pgm"))).info.image_fallback.empty());
  const fs::path abs = dir.write("abs.yaml", yaml_text((dir.path() / "lab.pgm").string()));
  EXPECT_TRUE(load_ros_occupancy(abs).info.image_fallback.empty());
  // Nothing beside the yaml either: the error names the path the yaml gave.
  const fs::path gone = dir.write("gone.yaml", yaml_text("/home/someone/maps/gone.pgm"));
  EXPECT_TRUE(contains(error_of([&] { load_ros_occupancy(gone); }),
                       "image '/home/someone/maps/gone.pgm' does not exist"));
}

TEST(RosMapImage, MissingOrUnreadableImagesAreNamed) {
  TempDir dir;
  const fs::path y = dir.write("m.yaml", yaml_text("nowhere.pgm"));
  const std::string missing = error_of([&] { load_ros_occupancy(y); });
  EXPECT_EQ(missing, y.string() + ":1:8: image '" + (dir.path() / "nowhere.pgm").string() +
                         "' does not exist");
  dir.write("junk.png", "this is not a picture");
  const fs::path j = dir.write("j.yaml", yaml_text("junk.png"));
  EXPECT_TRUE(contains(error_of([&] { load_ros_occupancy(j); }), "junk.png' cannot be read"));
  fs::create_directories(dir.path() / "folder.pgm");
  const fs::path f = dir.write("f.yaml", yaml_text("folder.pgm"));
  EXPECT_TRUE(contains(error_of([&] { load_ros_occupancy(f); }), "folder.pgm' is not a file"));
  EXPECT_TRUE(contains(error_of([&] { load_ros_occupancy(dir.path() / "absent.yaml"); }),
                       "cannot open the file"));
}

TEST(RosMapImage, AGiantSizeInTheHeaderIsRefusedBeforeDecoding) {
  TempDir dir;
  // 100000 x 100000 8-bit pixels would be 10 GB: refused from the header, with no pixel read.
  dir.write("big.pgm", "P5\n# a comment\n100000 100000\n255\n\x01\x02");
  const fs::path y = dir.write("big.yaml", yaml_text("big.pgm"));
  EXPECT_EQ(error_of([&] { load_ros_occupancy(y); }),
            y.string() + ":1:8: image '" + (dir.path() / "big.pgm").string() +
                "' is too large: 100000 x 100000 pixels, more than the 67108864 the importer "
                "reads");
  // A PNG's IHDR claims 2^32 - 1 pixels a side: the product must not overflow on the way.
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\x0dIHDR\xff\xff\xff\xff\xff\xff\xff\xff\x08\0\0\0\0", 21);
  dir.write("big.png", png);
  EXPECT_TRUE(
      contains(error_of([&] { load_ros_occupancy(dir.write("p.yaml", yaml_text("big.png"))); }),
               "is too large: 4294967295 x 4294967295 pixels"));
  // The limit can be lowered for a caller that reads untrusted images in memory.
  const RosMapInfo info = read_ros_map_info(y);
  const std::string ten = "P5\n10 10\n255\n" + std::string(100, '\xfe');
  EXPECT_TRUE(contains(error_of([&] { decode_ros_occupancy(info, ten, 99); }),
                       "is too large: 10 x 10 pixels, more than the 99"));
  EXPECT_EQ(decode_ros_occupancy(info, ten, 100).data.size(), 100u);
}

TEST(RosMapImage, OnlyPgmAndPngImagesAreRead) {
  TempDir dir;
  // OpenCV decodes BMP (and JPEG, TIFF, ...) too, but the importer reads the size of PGM and PNG
  // headers only, so it takes no format whose header it cannot check.
  cv::Mat img(2, 2, CV_8UC1, cv::Scalar(254));
  ASSERT_TRUE(cv::imwrite((dir.path() / "m.bmp").string(), img));
  EXPECT_TRUE(
      contains(error_of([&] { load_ros_occupancy(dir.write("b.yaml", yaml_text("m.bmp"))); }),
               "m.bmp' cannot be read (not a PGM or PNG image)"));
  // A header cut short, and a PGM without its pixels.
  dir.write("cut.pgm", "P5\n10");
  EXPECT_TRUE(
      contains(error_of([&] { load_ros_occupancy(dir.write("c.yaml", yaml_text("cut.pgm"))); }),
               "cut.pgm' cannot be read (not a PGM or PNG image)"));
  dir.write("empty.pgm", "P5\n10 10\n255\n");
  EXPECT_TRUE(
      contains(error_of([&] { load_ros_occupancy(dir.write("e.yaml", yaml_text("empty.pgm"))); }),
               "empty.pgm' cannot be read (a broken PGM or PNG image)"));
}

TEST(RosMapImage, AnImageInMemoryReadsAndImportsLikeItsFile) {
  TempDir dir;
  std::vector<std::uint8_t> pixels;
  for (int r = 0; r < 30; ++r) {
    for (int c = 0; c < 40; ++c) {
      const bool wall = r == 0 || r == 29 || c == 0 || c == 39 || (c == 20 && r < 20);
      pixels.push_back(wall ? 0 : 254);
    }
  }
  const fs::path pgm = write_pgm(dir, "room.pgm", 40, 30, pixels);
  const fs::path y = dir.write("room.yaml", yaml_text("room.pgm"));
  std::ifstream in(pgm, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const RosOccupancy from_file = load_ros_occupancy(y);
  const RosOccupancy in_memory = decode_ros_occupancy(read_ros_map_info(y), bytes);
  EXPECT_EQ(in_memory.width, 40);
  EXPECT_EQ(in_memory.height, 30);
  EXPECT_EQ(in_memory.data, from_file.data);
  RosImportOptions o;
  o.cell_m = 0.15;
  o.spot_count = 3;
  EXPECT_EQ(import_ros_occupancy(in_memory, o).yaml, import_ros_map(y, o).yaml);
}

// ---------------------------------------------------------------------------------------------
// Pixels.

TEST(RosMapPixels, TrinaryComparesTheDocumentedProbabilityExactly) {
  TempDir dir;
  // p = (255 - x) / 255. With free_thresh 0.2 and occupied_thresh 0.6: x = 204 gives p = 0.2
  // exactly (not below free: unknown), 205 gives 0.196 (free), 102 gives 0.6 exactly (not above
  // occupied: unknown), 101 gives 0.604 (occupied). 0 is occupied, 255 free.
  write_pgm(dir, "t.pgm", 6, 1, {204, 205, 102, 101, 0, 255});
  const auto o = load_ros_occupancy(dir.write("t.yaml", yaml_text("t.pgm", "", 0.2, 0.6)));
  EXPECT_EQ(o.width, 6);
  EXPECT_EQ(o.height, 1);
  EXPECT_EQ(row_values(o, 0), (std::vector<int>{-1, 0, -1, 100, 100, 0}));
  // The map_saver grey 205 is just above free_thresh 0.196: unknown, as in the TurtleBot3 map.
  const auto t = load_ros_occupancy(dir.write("u.yaml", yaml_text("t.pgm")));
  EXPECT_EQ(row_values(t, 0), (std::vector<int>{-1, -1, -1, -1, 100, 0}));
}

TEST(RosMapPixels, NegateTurnsBlackFreeAndWhiteOccupied) {
  TempDir dir;
  write_pgm(dir, "n.pgm", 4, 1, {0, 255, 51, 205});
  // negate: p = x / 255: 0 free, 255 occupied, 51 -> 0.2 exactly (unknown with free 0.2), 205 ->
  // 0.804.
  const auto o = load_ros_occupancy(dir.write("n.yaml", yaml_text("n.pgm", "", 0.2, 0.65, 1)));
  EXPECT_EQ(row_values(o, 0), (std::vector<int>{0, 100, -1, 100}));
}

TEST(RosMapPixels, RowZeroIsTheTopOfTheImageAndHeaderCommentsAreSkipped) {
  TempDir dir;
  write_pgm(dir, "r.pgm", 2, 3, {0, 0, 255, 255, 205, 205});
  const auto o = load_ros_occupancy(dir.write("r.yaml", yaml_text("r.pgm")));
  ASSERT_EQ(o.height, 3);
  EXPECT_EQ(row_values(o, 0), (std::vector<int>{100, 100}));
  EXPECT_EQ(row_values(o, 1), (std::vector<int>{0, 0}));
  EXPECT_EQ(row_values(o, 2), (std::vector<int>{-1, -1}));
}

TEST(RosMapPixels, APgmMaxvalScalesItsSamples) {
  TempDir dir;
  // maxval 100: 100 is white (free), 0 black (occupied), 80 -> p = 0.2 (unknown with free 0.196).
  write_pgm(dir, "m.pgm", 3, 1, {100, 0, 80}, 100);
  const auto o = load_ros_occupancy(dir.write("m.yaml", yaml_text("m.pgm")));
  EXPECT_EQ(row_values(o, 0), (std::vector<int>{0, 100, -1}));
}

TEST(RosMapPixels, ScaleKeepsIntermediateValues) {
  TempDir dir;
  // free 0.25, occupied 0.75: between them, rint((p - 0.25) / 0.5 * 100). x = 128: p = 0.498 ->
  // 50; x = 180: p = 0.294 -> 9; x = 64: p = 0.749 -> 100 (at the top of the range, not above it).
  write_pgm(dir, "s.pgm", 5, 1, {255, 0, 128, 64, 180});
  const auto o =
      load_ros_occupancy(dir.write("s.yaml", yaml_text("s.pgm", "mode: scale\n", 0.25, 0.75)));
  const auto expect = [](int x) {
    const double p = (255.0 - x) / 255.0;
    return static_cast<int>(std::rint((p - 0.25) / 0.5 * 100.0));
  };
  EXPECT_EQ(row_values(o, 0), (std::vector<int>{0, 100, expect(128), expect(64), expect(180)}));
  EXPECT_EQ(expect(128), 50);
  EXPECT_EQ(expect(180), 9);
  EXPECT_EQ(expect(64), 100);
  // For the game only 100 blocks; intermediate values are passable, -1 is unknown.
  EXPECT_EQ(classify(50), PixelClass::Free);
  EXPECT_EQ(classify(99), PixelClass::Free);
  EXPECT_EQ(classify(100), PixelClass::Occupied);
  EXPECT_EQ(classify(-1), PixelClass::Unknown);
}

TEST(RosMapPixels, RawUsesTheValueAsIsAndIgnoresNegate) {
  TempDir dir;
  write_pgm(dir, "w.pgm", 5, 1, {0, 50, 100, 101, 255});
  for (int negate : {0, 1}) {
    const auto o = load_ros_occupancy(
        dir.write("w.yaml", yaml_text("w.pgm", "mode: raw\n", 0.196, 0.65, negate)));
    EXPECT_EQ(row_values(o, 0), (std::vector<int>{0, 50, 100, -1, -1})) << "negate " << negate;
  }
}

TEST(RosMapPixels, RgbPngsAverageTheirChannels) {
  TempDir dir;
  cv::Mat img(1, 4, CV_8UC3);
  img.at<cv::Vec3b>(0, 0) = {255, 255, 255};  // white: free
  img.at<cv::Vec3b>(0, 1) = {0, 0, 0};        // black: occupied
  img.at<cv::Vec3b>(0, 2) = {0, 255, 255};    // average 170: p = 1/3, unknown
  img.at<cv::Vec3b>(0, 3) = {0, 0, 255};      // average 85: p = 2/3, occupied
  ASSERT_TRUE(cv::imwrite((dir.path() / "c.png").string(), img));
  const auto o = load_ros_occupancy(dir.write("c.yaml", yaml_text("c.png")));
  EXPECT_EQ(row_values(o, 0), (std::vector<int>{0, 100, -1, 100}));
}

TEST(RosMapPixels, AlphaIsAveragedInTrinaryAndMarksUnknownInScale) {
  TempDir dir;
  cv::Mat img(1, 3, CV_8UC4);
  img.at<cv::Vec4b>(0, 0) = {255, 255, 255, 255};  // opaque white
  img.at<cv::Vec4b>(0, 1) = {255, 255, 255, 0};    // transparent white
  img.at<cv::Vec4b>(0, 2) = {0, 0, 0, 255};        // opaque black
  ASSERT_TRUE(cv::imwrite((dir.path() / "a.png").string(), img));
  // Trinary: (255 * 3 + 0) / 4 = 191.25 -> p = 0.25, unknown between 0.196 and 0.65.
  const auto t = load_ros_occupancy(dir.write("t.yaml", yaml_text("a.png")));
  EXPECT_EQ(row_values(t, 0), (std::vector<int>{0, -1, 100}));
  // Scale: a pixel that is not opaque is unknown; the alpha is not averaged in.
  const auto s = load_ros_occupancy(dir.write("s.yaml", yaml_text("a.png", "mode: scale\n")));
  EXPECT_EQ(row_values(s, 0), (std::vector<int>{0, -1, 100}));
  // A 16-bit grey PNG is scaled by its maximum, 65535: 205 * 257 is the grey 205 again.
  cv::Mat deep(1, 3, CV_16UC1);
  deep.at<std::uint16_t>(0, 0) = 65535;
  deep.at<std::uint16_t>(0, 1) = 0;
  deep.at<std::uint16_t>(0, 2) = 205 * 257;
  ASSERT_TRUE(cv::imwrite((dir.path() / "d.png").string(), deep));
  EXPECT_EQ(row_values(load_ros_occupancy(dir.write("d.yaml", yaml_text("d.png"))), 0),
            (std::vector<int>{0, 100, -1}));
  // A grey PNG reads like the PGM.
  cv::Mat grey(1, 2, CV_8UC1);
  grey.at<std::uint8_t>(0, 0) = 254;
  grey.at<std::uint8_t>(0, 1) = 205;
  ASSERT_TRUE(cv::imwrite((dir.path() / "g.png").string(), grey));
  EXPECT_EQ(row_values(load_ros_occupancy(dir.write("g.yaml", yaml_text("g.png"))), 0),
            (std::vector<int>{0, -1}));
}

// ---------------------------------------------------------------------------------------------
// Import.

// A picture of the map, one character a pixel: '.' free (254), '#' occupied (0), '?' unknown (205).
fs::path write_ascii_pgm(const TempDir& dir, const std::string& name,
                         const std::vector<std::string>& rows) {
  std::vector<std::uint8_t> px;
  for (const auto& r : rows) {
    for (char ch : r) px.push_back(ch == '.' ? 254 : ch == '#' ? 0 : 205);
  }
  return write_pgm(dir, name, static_cast<int>(rows.front().size()), static_cast<int>(rows.size()),
                   px);
}

std::vector<std::string> room_pixels(int width, int height) {
  std::vector<std::string> rows(static_cast<std::size_t>(height),
                                std::string(static_cast<std::size_t>(width), '.'));
  for (auto& r : rows) r.front() = r.back() = '#';
  rows.front() = rows.back() = std::string(static_cast<std::size_t>(width), '#');
  return rows;
}

// Thresholds given to the import replace the yaml's: a light grey 216 (p = 0.153) that the
// yaml's free_thresh of 0.196 reads as free is unknown under 0.1. Bad ones are refused.
TEST(RosMapLoad, GivenThresholdsReplaceTheYamls) {
  TempDir dir;
  write_pgm(dir, "g.pgm", 3, 1, {216, 254, 0});
  const fs::path y = dir.write("g.yaml", yaml_text("g.pgm"));
  EXPECT_EQ(row_values(load_ros_occupancy(y), 0), (std::vector<int>{0, 0, 100}));
  RosThresholds t;
  t.free_thresh = 0.1;
  const RosOccupancy given = load_ros_occupancy(y, t);
  EXPECT_EQ(row_values(given, 0), (std::vector<int>{-1, 0, 100}));
  EXPECT_TRUE(given.info.free_thresh_given);
  EXPECT_FALSE(given.info.occupied_thresh_given);
  EXPECT_DOUBLE_EQ(given.info.occupied_thresh, 0.65);  // the yaml's, not given
  t.free_thresh = 0.7;
  EXPECT_TRUE(contains(error_of([&] { load_ros_occupancy(y, t); }),
                       "g.yaml: thresholds out of order: free_thresh (0.7, given) must be below "
                       "occupied_thresh (0.65, the yaml's)"));
  t.free_thresh = std::nullopt;
  t.occupied_thresh = 1.5;
  EXPECT_TRUE(contains(error_of([&] { load_ros_occupancy(y, t); }),
                       "the occupied_thresh given (1.5) is not in [0, 1]"));
  // A yaml whose own thresholds are out of order loads with the ones given instead.
  const fs::path broken = dir.write("b.yaml", yaml_text("g.pgm", "", 0.9, 0.65));
  EXPECT_TRUE(contains(error_of([&] { load_ros_occupancy(broken); }), "thresholds out of order"));
  t.occupied_thresh = std::nullopt;
  t.free_thresh = 0.1;
  EXPECT_EQ(row_values(load_ros_occupancy(broken, t), 0), (std::vector<int>{-1, 0, 100}));
}

TEST(RosMapImport, TheDownSamplingRule) {
  TempDir dir;
  // 0.05 m pixels, 0.1 m cells: 2 x 2 pixels a cell. A 44 x 44 pixel room (22 x 22 cells, the
  // outer ring of cells walled by the 1-pixel wall), with test patterns in cells of the middle.
  auto px = room_pixels(44, 44);
  const auto set = [&](int cell_r, int cell_c, int dr, int dc, char ch) {
    px[static_cast<std::size_t>(2 * cell_r + dr)][static_cast<std::size_t>(2 * cell_c + dc)] = ch;
  };
  set(5, 5, 1, 1, '#');                          // one occupied pixel of four: blocked
  set(5, 10, 0, 0, '?'), set(5, 10, 1, 1, '?');  // half unknown: still free
  set(5, 15, 0, 0, '?'), set(5, 15, 0, 1, '?'), set(5, 15, 1, 0, '?');  // mostly unknown: blocked
  write_ascii_pgm(dir, "d.pgm", px);
  RosImportOptions o;
  o.cell_m = 0.1;
  o.spot_count = 4;
  o.clean = std::nullopt;  // the rule itself: the lone pixel would be cleaned as speckle
  const RosImport im = import_ros_map(dir.write("d.yaml", yaml_text("d.pgm")), o);
  // The border cells hold a wall pixel, so the region is cells 1..20 of the raster; with one cell
  // of wall around it after cropping, raster cell (r, c) is grid cell (r, c).
  const Grid& g = im.map.grid;
  ASSERT_EQ(g.rows(), 22);
  ASSERT_EQ(g.cols(), 22);
  EXPECT_TRUE(g.blocked({5, 5}));
  EXPECT_FALSE(g.blocked({5, 10}));
  EXPECT_TRUE(g.blocked({5, 15}));
  EXPECT_FALSE(g.blocked({5, 6}));
  EXPECT_TRUE(g.blocked({0, 7}));
  EXPECT_EQ(im.region_cells, 20 * 20 - 2);
  EXPECT_EQ(im.pixels_per_cell_side, 2);
}

TEST(RosMapImport, CellsPastTheImageEdgeCountTheirMissingPixelsAsUnknown) {
  TempDir dir;
  // 21 pixels wide at 0.05 m with 0.1 m cells: the last column of cells has one pixel column in
  // the image, so at most half its area is free: still free when those pixels are free.
  auto px = room_pixels(21, 30);
  for (auto& r : px) r.back() = '.';
  for (std::size_t k = 1; k + 1 < px.size(); ++k) px[k][19] = '.';
  write_ascii_pgm(dir, "e.pgm", px);
  RosImportOptions o;
  o.cell_m = 0.1;
  o.spot_count = 2;
  const RosImport im = import_ros_map(dir.write("e.yaml", yaml_text("e.pgm")), o);
  // Raster columns 0..10; column 10 covers pixel 20 (free) and a column past the edge.
  EXPECT_EQ(im.map.grid.cols(), 10 + 2);  // columns 1..10 kept, one wall each side
  EXPECT_TRUE(im.map.grid.free({5, 10}));
}

// Two rooms side by side: the west one 30 x 30 pixels, the east one 20 x 20, a wall between.
fs::path two_rooms(const TempDir& dir) {
  std::vector<std::string> px(32, std::string(56, '#'));
  for (int r = 1; r <= 30; ++r) {
    for (int c = 1; c <= 30; ++c)
      px[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = '.';
  }
  for (int r = 1; r <= 20; ++r) {
    for (int c = 34; c <= 53; ++c)
      px[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = '.';
  }
  write_ascii_pgm(dir, "two.pgm", px);
  // 0.1 m pixels, 0.1 m cells: one pixel a cell; the image's bottom-left corner at (1, 2).
  return dir.write("two.yaml",
                   "image: two.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\nnegate: 0\n"
                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
}

// The occupancy as text, a character a pixel (as write_ascii_pgm's pictures).
std::vector<std::string> occupancy_text(const RosOccupancy& o) {
  std::vector<std::string> rows;
  for (int r = 0; r < o.height; ++r) {
    std::string row;
    for (int c = 0; c < o.width; ++c)
      row += o.at(r, c) == kRosFree ? '.' : o.at(r, c) == kRosOccupied ? '#' : '?';
    rows.push_back(row);
  }
  return rows;
}

// Speckle and streaks: a lone occupied blob in free space is cleared, one touching a wall or the
// unknown stays; free space narrower than the streak width becomes unknown.
TEST(RosMapCleaning, SpeckleInFreeSpaceIsClearedAndWallsStay) {
  TempDir dir;
  const std::vector<std::string> px{
      "##########",  //
      "#........#",  //
      "#.#......#",  // a lone pixel: speckle
      "#.....##.#",  // a blob of 2 x 2: speckle at 0.1 m (2 pixels)
      "#.....##.#",  //
      "#........#",  //
      "#..###...#",  // three pixels wide: an obstacle
      "#.......##",  // touching the wall: part of it
      "##########",
  };
  write_ascii_pgm(dir, "s.pgm", px);
  RosOccupancy o = load_ros_occupancy(dir.write("s.yaml", yaml_text("s.pgm")));
  const RosCleanupReport report = clean_ros_occupancy(o, {0.1, 0.0});
  EXPECT_EQ(report.speckles, 2);
  EXPECT_EQ(report.speckle_pixels, 5);
  EXPECT_EQ(report.streak_pixels, 0);
  std::vector<std::string> want = px;
  want[2][2] = '.';
  want[3][6] = want[3][7] = want[4][6] = want[4][7] = '.';
  EXPECT_EQ(occupancy_text(o), want);
  // At 0.05 m the 2 x 2 blob is wider than the speckle: only the lone pixel goes.
  RosOccupancy again = load_ros_occupancy(dir.path() / "s.yaml");
  EXPECT_EQ(clean_ros_occupancy(again, {0.05, 0.0}).speckles, 1);
}

TEST(RosMapCleaning, ASpeckNextToTheUnknownStays) {
  TempDir dir;
  write_ascii_pgm(dir, "u.pgm", {"?????", "?#...", "?....", "....."});
  RosOccupancy o = load_ros_occupancy(dir.write("u.yaml", yaml_text("u.pgm")));
  EXPECT_EQ(clean_ros_occupancy(o, {0.1, 0.0}).speckles, 0);
  EXPECT_EQ(o.at(1, 1), kRosOccupied);
}

TEST(RosMapCleaning, AStreakOutThroughAGapBecomesUnknown) {
  TempDir dir;
  // A room of free space, and a laser streak one pixel wide out through a gap in its east wall
  // into the unknown; a corridor three pixels wide stays.
  const std::vector<std::string> px{
      "#########?????????",  //
      "#.......#?????????",  //
      "#.......#?????????",  //
      "#...............??",  // the streak, one pixel wide
      "#.......#?????????",  //
      "#.......##########",  //
      "#................#",  // a corridor three pixels wide
      "#................#",  //
      "#................#",  //
      "##################",
  };
  write_ascii_pgm(dir, "t.pgm", px);
  RosOccupancy o = load_ros_occupancy(dir.write("t.yaml", yaml_text("t.pgm")));
  // 0.05 m pixels, a streak width of 0.15 m: 3 pixels.
  const RosCleanupReport report = clean_ros_occupancy(o, {0.0, 0.15});
  const auto text = occupancy_text(o);
  EXPECT_EQ(text[3].substr(8), std::string(10, '?')) << text[3];  // the streak and the gap
  EXPECT_EQ(report.streak_pixels, 8);
  EXPECT_EQ(text[7], px[7]);  // the corridor
  EXPECT_EQ(text[2], px[2]);  // the room

  // 0.2 m is 4 pixels, taken as 5: the corridor, 3 wide, goes too, but the room (5 by 7) keeps
  // every pixel, its top-left ones included (an even square would have shifted the opening).
  RosOccupancy wide = load_ros_occupancy(dir.path() / "t.yaml");
  clean_ros_occupancy(wide, {0.0, 0.2});
  const auto w = occupancy_text(wide);
  for (int r = 1; r <= 4; ++r) EXPECT_EQ(w[r].substr(0, 8), px[r].substr(0, 8)) << "row " << r;
  EXPECT_EQ(w[7].substr(9, 8), std::string(8, '?')) << w[7];
  // A width that is not a number clears nothing.
  RosOccupancy odd = load_ros_occupancy(dir.path() / "t.yaml");
  const RosCleanupReport none = clean_ros_occupancy(
      odd, {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()});
  EXPECT_EQ(none.speckles + none.streak_pixels, 0);
}

// The import cleans by default: the speck no longer blocks its game cell, and the streak makes
// no cells.
TEST(RosMapCleaning, TheImportCleansAndSaysSo) {
  TempDir dir;
  auto px = room_pixels(44, 44);
  px[10][10] = '#';  // a lone speck in the room
  px[20][43] = '.';  // a gap in the east wall, and a streak out through it to the image's edge
  for (std::size_t r = 0; r < px.size(); ++r) px[r].append(16, r == 20 ? '.' : '?');
  write_ascii_pgm(dir, "c.pgm", px);
  const fs::path yaml = dir.write("c.yaml", yaml_text("c.pgm"));
  RosImportOptions o;
  o.cell_m = 0.1;
  o.spot_count = 4;
  o.keep_outside = true;
  const RosImport cleaned = import_ros_map(yaml, o);
  o.clean = std::nullopt;
  const RosImport raw = import_ros_map(yaml, o);
  EXPECT_EQ(cleaned.cleaned.speckles, 1);
  EXPECT_GT(cleaned.cleaned.streak_pixels, 16);
  EXPECT_EQ(raw.cleaned.speckles, 0);
  // Cleaned: the room whole, and no streak. Raw: the speck's cell blocked, and the streak's
  // cells (half free, half unknown) a region of their own.
  EXPECT_EQ(cleaned.region_cells, 20 * 20);
  EXPECT_EQ(cleaned.other_regions, 0);
  EXPECT_EQ(raw.region_cells, 20 * 20 - 1);
  EXPECT_EQ(raw.other_regions, 1);
  EXPECT_EQ(raw.dropped_cells, 8);
}

TEST(RosMapImport, KeepsTheLargestRegionOrTheOneAroundAPoint) {
  TempDir dir;
  const fs::path y = two_rooms(dir);
  RosImportOptions o;
  o.cell_m = 0.1;
  o.spot_count = 6;
  const RosImport west = import_ros_map(y, o);
  EXPECT_EQ(west.region_cells, 900);
  EXPECT_EQ(west.other_regions, 1);
  EXPECT_EQ(west.dropped_cells, 400);
  EXPECT_EQ(west.map.grid.rows(), 32);
  EXPECT_EQ(west.map.grid.cols(), 32);
  // The east room holds pixel columns 34..53 and rows 1..20 (from the top of 32): x from 1 + 3.4,
  // y from 2 + (32 - 21) * 0.1.
  o.keep_around = {{1.0 + 4.0, 2.0 + 2.0}};
  const RosImport east = import_ros_map(y, o);
  EXPECT_EQ(east.region_cells, 400);
  EXPECT_EQ(east.map.grid.rows(), 22);
  EXPECT_EQ(east.map.grid.cols(), 22);
  // The description says where the cells are: grid cell [0, 0] (the wall around the room) is
  // pixel (row 0, col 33), whose centre is at x = 1 + 33.5 * 0.1, y = 2 + (32 - 0.5) * 0.1.
  EXPECT_TRUE(contains(east.yaml, "x = 4.35 + 0.1 col, y = 5.15 - 0.1 row in the map frame"))
      << east.yaml;
  // A point in the wall, and one outside the map.
  o.keep_around = {{1.0 + 3.25, 2.0 + 2.0}};
  EXPECT_TRUE(contains(error_of([&] { import_ros_map(y, o); }),
                       "the point (4.25, 4) is in a blocked game cell"));
  o.keep_around = {{-5.0, 0.0}};
  EXPECT_TRUE(
      contains(error_of([&] { import_ros_map(y, o); }), "the point (-5, 0) is outside the map"));
  // With the origin turned by a quarter turn, the image's x axis is the map's y axis and its y
  // axis the map's -x: the east room's point (4, 2) from the origin is at (1 - 2, 2 + 4).
  std::string turned = two_rooms(dir).string();
  std::ifstream in(turned);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("[1.0, 2.0, 0.0]"), 15, "[1.0, 2.0, 1.5707963267948966]");
  const fs::path t = dir.write("turned.yaml", text);
  o.keep_around = {{-1.0, 6.0}};
  EXPECT_EQ(import_ros_map(t, o).region_cells, 400);
  EXPECT_TRUE(contains(import_ros_map(t, o).yaml,
                       "along the axes of the map's origin (rotated by its yaw)"));
  o.keep_around = {{1.0 + 4.0, 2.0 + 2.0}};  // the unturned point is outside the turned map
  EXPECT_TRUE(contains(error_of([&] { import_ros_map(t, o); }), "is outside the map"));
}

// Found by the fuzz target ros_import (tests/fuzz/regressions/ros_import/): a point far away
// was converted to an int cell before it was compared with the map, which is undefined.
TEST(RosMapImport, AFarOrUndefinedKeepAroundPointIsOutsideTheMap) {
  TempDir dir;
  const fs::path y = two_rooms(dir);
  RosImportOptions o;
  o.cell_m = 0.1;
  for (const auto& point : {std::pair{1e300, 0.0}, std::pair{0.0, -1e300},
                            std::pair{std::nan(""), 4.0}, std::pair{HUGE_VAL, 4.0}}) {
    o.keep_around = point;
    EXPECT_TRUE(contains(error_of([&] { import_ros_map(y, o); }), "is outside the map"))
        << point.first << ", " << point.second;
  }
}

// Found while writing the fuzz target ros_import: with a resolution of 1e-12 m the down-sampling
// counted a 0.3 m cell's pixels one by one, past the range of an int. The yaml's numbers must be
// finite, and a game cell at most kRosMaxPixelsPerCellSide pixels a side.
TEST(RosMapImport, ACellOfTooManyPixelsAndNonFiniteNumbersAreRefused) {
  TempDir dir;
  write_ascii_pgm(dir, "m.pgm", {"....", "....", "....", "...."});
  const auto yaml = [&](const std::string& resolution, const std::string& origin) {
    return dir.write("m.yaml", "image: m.pgm\nresolution: " + resolution + "\norigin: " + origin +
                                   "\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  };
  EXPECT_TRUE(contains(error_of([&] { import_ros_map(yaml("1e-12", "[0, 0, 0]"), {}); }),
                       "m.yaml: the game cell (0.3 m) is more than 1000 pixels of the map's "
                       "resolution (1e-12 m) a side"));
  RosImportOptions o;
  o.cell_m = HUGE_VAL;
  EXPECT_TRUE(contains(error_of([&] { import_ros_map(yaml("0.05", "[0, 0, 0]"), o); }),
                       "the game cell (inf m) is more than 1000 pixels"));
  EXPECT_TRUE(contains(error_of([&] { load_ros_occupancy(yaml(".inf", "[0, 0, 0]")); }),
                       "m.yaml:2:13: resolution must be a positive number"));
  EXPECT_TRUE(contains(error_of([&] { load_ros_occupancy(yaml("0.05", "[.nan, 0, 0]")); }),
                       "m.yaml:3:9: origin must be [x, y, yaw] of finite numbers"));
  EXPECT_TRUE(contains(error_of([&] { load_ros_occupancy(yaml("0.05", "[0, 0, -.inf]")); }),
                       "origin must be [x, y, yaw] of finite numbers"));
}

TEST(RosMapImport, ARegionOfTooManyCellsIsRefusedBeforeItsWorldIsBuilt) {
  TempDir dir;
  // 1001 x 1000 free pixels of 0.1 m in 0.1 m cells: 1 001 000 cells, one region too many.
  write_pgm(dir, "wide.pgm", 1000, 1001, std::vector<std::uint8_t>(1000 * 1001, 254));
  const fs::path y = dir.write("wide.yaml", yaml_text("wide.pgm", "", 0.196, 0.65, 0, 0.1));
  RosImportOptions o;
  o.cell_m = 0.1;
  const std::string error = error_of([&] { import_ros_map(y, o); });
  EXPECT_TRUE(contains(error,
                       "the playable region has 1001000 game cells of 0.1 m, more than the "
                       "1000000 a map may have"))
      << error;
  // A cell that fits: 0.15 m, whose side is more than the square root of 1.001 times 0.1 m.
  EXPECT_TRUE(contains(error, "try cells of 0.15 m (cdp-sim import-ros --cell 0.15)")) << error;
  // The same image in metre cells imports (100 x 100 cells).
  o.cell_m = 1.0;
  EXPECT_EQ(import_ros_map(y, o).region_cells, 10000);
}

// A building drawn on free ground: 60 x 60 free pixels of 0.1 m with a one-pixel wall ring from
// pixel 10 to 49, so the yard outside (2000 cells at 0.1 m) is larger than the building (1444).
fs::path building_on_free_ground(const TempDir& dir) {
  std::vector<std::uint8_t> px(60 * 60, 254);
  for (int i = 10; i <= 49; ++i) {
    for (int k : {10, 49}) {
      px[static_cast<std::size_t>(k * 60 + i)] = 0;
      px[static_cast<std::size_t>(i * 60 + k)] = 0;
    }
  }
  write_pgm(dir, "yard.pgm", 60, 60, px);
  return dir.write("yard.yaml", yaml_text("yard.pgm", "", 0.196, 0.65, 0, 0.1));
}

TEST(RosMapImport, TheOutsideIsDroppedWhenThereIsABuildingInside) {
  TempDir dir;
  const fs::path y = building_on_free_ground(dir);
  RosImportOptions o;
  o.cell_m = 0.1;
  const RosImport inside = import_ros_map(y, o);
  EXPECT_EQ(inside.region_cells, 38 * 38);
  EXPECT_EQ(inside.outside_regions, 1);
  EXPECT_FALSE(inside.kept_outside);
  EXPECT_EQ(inside.other_regions, 1);
  EXPECT_TRUE(contains(inside.yaml,
                       "1 of all the regions line a quarter of the image's edge (the outside)"));
  o.keep_outside = true;
  const RosImport yard = import_ros_map(y, o);
  EXPECT_EQ(yard.region_cells, 60 * 60 - 40 * 40);
  EXPECT_TRUE(yard.kept_outside);
  // A map that is all outside keeps it: there is nothing else.
  write_pgm(dir, "open.pgm", 30, 30, std::vector<std::uint8_t>(30 * 30, 254));
  o.keep_outside = false;
  const RosImport open =
      import_ros_map(dir.write("open.yaml", yaml_text("open.pgm", "", 0.196, 0.65, 0, 0.1)), o);
  EXPECT_EQ(open.region_cells, 900);
  EXPECT_TRUE(open.kept_outside);
}

// A floor that reaches the image's edge only through a doorway in its outer wall (a map cropped
// tightly, or a wall drawn on the image's last row) is the building, not the outside: it lines
// less than a quarter of the edge. A closed room beside it, which the rule "no region touching
// the edge" would have kept, is the smaller one.
TEST(RosMapImport, AFloorOpenToTheEdgeAtADoorIsNotTheOutside) {
  TempDir dir;
  std::vector<std::uint8_t> px(50 * 40, 205);  // 50 wide, 40 high, unknown around
  const auto at = [&](int r, int c) -> std::uint8_t& {
    return px[static_cast<std::size_t>(r * 50 + c)];
  };
  // The hall: walls from row 5 to the last row 39, columns 2 to 32, free inside, and a doorway
  // of three pixels in the bottom wall, on the image's last row.
  for (int r = 5; r <= 39; ++r) {
    for (int c = 2; c <= 32; ++c) {
      const bool wall = r == 5 || r == 39 || c == 2 || c == 32;
      at(r, c) = wall ? 0 : 254;
    }
  }
  for (int c = 15; c <= 17; ++c) at(39, c) = 254;
  // A closed room to the east: walls from 36 to 47, rows 10 to 21.
  for (int r = 10; r <= 21; ++r) {
    for (int c = 36; c <= 47; ++c) at(r, c) = (r == 10 || r == 21 || c == 36 || c == 47) ? 0 : 254;
  }
  write_pgm(dir, "hall.pgm", 50, 40, px);
  RosImportOptions o;
  o.cell_m = 0.1;
  o.spot_count = 3;
  o.clean = std::nullopt;
  const RosImport hall =
      import_ros_map(dir.write("hall.yaml", yaml_text("hall.pgm", "", 0.196, 0.65, 0, 0.1)), o);
  EXPECT_EQ(hall.region_cells, 29 * 33 + 3);  // the hall's floor and its doorway
  EXPECT_EQ(hall.outside_regions, 0);
  EXPECT_EQ(hall.other_regions, 1);  // the room
}

// The step limit fits the map: four crossings from the seeker's start to the farthest cell, at
// least the paper's 100. A corridor 298 cells long takes about 4 x 297 steps; a small room 100.
TEST(RosMapImport, TheStepLimitFitsTheMapsSize) {
  TempDir dir;
  std::vector<std::uint8_t> px(300 * 3, 0);
  for (int c = 1; c < 299; ++c) px[static_cast<std::size_t>(300 + c)] = 254;
  write_pgm(dir, "corridor.pgm", 300, 3, px);
  RosImportOptions o;
  o.cell_m = 0.1;
  o.spot_count = 3;
  o.spot_clearance_m = 0;  // a corridor one cell wide has no room for a person anywhere
  const RosImport corridor = import_ros_map(
      dir.write("corridor.yaml", yaml_text("corridor.pgm", "", 0.196, 0.65, 0, 0.1)), o);
  ASSERT_TRUE(corridor.map.step_limit);
  // The seeker starts within kSpawnRadius of one end (its centre is the cell farthest from the
  // hider's), so the farthest cell is 297 - 2 * kSpawnRadius to 297 steps away.
  EXPECT_GE(*corridor.map.step_limit, 4 * (297 - 2 * kSpawnRadius));
  EXPECT_LE(*corridor.map.step_limit, 4 * 297 + 10);
  EXPECT_EQ(*corridor.map.step_limit % 10, 0);
  EXPECT_TRUE(contains(corridor.yaml, "step_limit: " + std::to_string(*corridor.map.step_limit)));
  // 20 x 20 cells: nothing is more than 19 steps from the seeker, so the paper's 100.
  write_pgm(dir, "room.pgm", 20, 20, std::vector<std::uint8_t>(20 * 20, 254));
  const RosImport room =
      import_ros_map(dir.write("room.yaml", yaml_text("room.pgm", "", 0.196, 0.65, 0, 0.1)), o);
  EXPECT_EQ(room.map.step_limit, 100);
}

TEST(RosMapImport, ACropKeepsOnlyItsRectangleOfTheMapFrame) {
  TempDir dir;
  const fs::path y = building_on_free_ground(dir);
  RosImportOptions o;
  o.cell_m = 0.1;
  o.keep_outside = true;                 // the crop alone must take the yard away
  o.crop = RosCrop{1.0, 1.0, 5.0, 5.0};  // pixels 10..49: the ring and what it holds
  const RosImport cropped = import_ros_map(y, o);
  EXPECT_EQ(cropped.region_cells, 38 * 38);
  EXPECT_EQ(cropped.outside_regions, 0);
  EXPECT_EQ(cropped.other_regions, 0);
  o.crop = RosCrop{20, 20, 30, 30};
  EXPECT_TRUE(contains(error_of([&] { import_ros_map(y, o); }),
                       "the crop (20, 20) to (30, 30) holds no pixel of the map"));
  o.crop = RosCrop{5, 1, 1, 5};
  EXPECT_TRUE(contains(error_of([&] { import_ros_map(y, o); }), "with X0 < X1 and Y0 < Y1"));
}

TEST(RosMapImport, WritesAValidMapWithSpawnAreasAndNamedSpots) {
  TempDir dir;
  const fs::path y = two_rooms(dir);
  RosImportOptions o;
  o.cell_m = 0.1;
  o.spot_count = 7;
  o.name = "west-room";
  const RosImport im = import_ros_map(y, o);
  const World w(im.map);
  EXPECT_EQ(im.map.name, "west-room");
  EXPECT_EQ(im.map.cell_size_m, 0.1);
  ASSERT_EQ(im.map.hiding_spots.size(), 7u);
  ASSERT_EQ(im.spot_scores.size(), 7u);
  EXPECT_FALSE(im.map.hider_spawn.empty());
  EXPECT_FALSE(im.map.seeker_spawn.empty());
  std::set<std::string> names;
  std::set<Cell> spawn(im.map.hider_spawn.begin(), im.map.hider_spawn.end());
  for (const Cell& c : im.map.seeker_spawn)
    EXPECT_TRUE(spawn.insert(c).second) << "spawn areas overlap";
  for (std::size_t k = 0; k < im.map.hiding_spots.size(); ++k) {
    const auto& s = im.map.hiding_spots[k];
    EXPECT_TRUE(names.insert(s.name).second) << s.name;
    EXPECT_TRUE(w.playable(s.cell));
    EXPECT_FALSE(spawn.count(s.cell)) << s.name << " is in a start area";
    EXPECT_EQ(w.visibility().score(w.node_of(s.cell)), im.spot_scores[k]);
    EXPECT_TRUE(contains(im.yaml, "- name: " + s.name));
  }
  // In a bare square room the four corners are the least visible cells; the spots start there.
  EXPECT_TRUE(names.count("north-west") || names.count("north-east") || names.count("south-west") ||
              names.count("south-east"));
  // The text written is the map returned, and it loads as a file of its own name.
  const fs::path file = dir.write("west-room.yaml", im.yaml);
  const Map again = load_map_file(file);
  EXPECT_EQ(again.grid.rows(), im.map.grid.rows());
  EXPECT_EQ(again.hiding_spots.size(), 7u);
  // The same import twice gives the same text.
  EXPECT_EQ(import_ros_map(y, o).yaml, im.yaml);
}

// The least distance in steps from `c` to any cell of `area`.
int steps_to(const World& w, Cell c, const std::vector<Cell>& area) {
  int best = 1 << 30;
  for (const Cell& a : area) best = std::min(best, w.distance(c, a));
  return best;
}

// A hall 60 cells long and 6 wide: the starts at its two ends, 50-odd steps apart. The spots keep
// a quarter of that off both start centres (the areas reach 2 steps from them); told to keep only
// 3 steps off, the most hidden corner cells, by the starts, are taken.
TEST(RosMapImport, HidingSpotsKeepAQuarterOfTheWayOffBothStarts) {
  TempDir dir;
  write_ascii_pgm(dir, "hall.pgm", room_pixels(62 * 2, 8 * 2));
  const fs::path y = dir.write("hall.yaml", yaml_text("hall.pgm"));
  RosImportOptions o;
  o.cell_m = 0.1;
  o.spot_count = 4;
  const RosImport im = import_ros_map(y, o);
  const World w(im.map);
  const int apart = steps_to(w, im.map.hider_spawn.front(), im.map.seeker_spawn);
  ASSERT_GT(apart, 40);
  for (const auto& s : im.map.hiding_spots) {
    SCOPED_TRACE(s.name);
    EXPECT_GE(steps_to(w, s.cell, im.map.hider_spawn), apart / 4 - 2 * kSpawnRadius);
    EXPECT_GE(steps_to(w, s.cell, im.map.seeker_spawn), apart / 4 - 2 * kSpawnRadius);
  }
  o.spot_keep_off = kSpawnRadius + 1;
  const RosImport near = import_ros_map(y, o);
  int nearest = 1 << 30;
  for (const auto& s : near.map.hiding_spots)
    nearest = std::min({nearest, steps_to(w, s.cell, near.map.hider_spawn),
                        steps_to(w, s.cell, near.map.seeker_spawn)});
  EXPECT_LT(nearest, apart / 4 - 2 * kSpawnRadius);
}

TEST(RosMapImport, NoPlayableAreaAndTooSmallAreasAreErrors) {
  TempDir dir;
  write_ascii_pgm(dir, "u.pgm", std::vector<std::string>(20, std::string(20, '?')));
  const fs::path u = dir.write("u.yaml", yaml_text("u.pgm"));
  EXPECT_TRUE(contains(error_of([&] { import_ros_map(u, {}); }),
                       u.string() + ": no playable area: none of the"));
  // A room of 3 x 3 cells (9 pixels: the cells of pixels 0 and 8 hold the wall) has no two start
  // areas apart.
  write_ascii_pgm(dir, "s.pgm", room_pixels(9, 9));
  RosImportOptions o;
  o.cell_m = 0.1;
  const fs::path s = dir.write("s.yaml", yaml_text("s.pgm"));
  EXPECT_TRUE(
      contains(error_of([&] { import_ros_map(s, o); }), "too small for two separate start areas"));
  // A corridor of 1 x 10 cells: room for the start areas at its ends, and only the middle two
  // cells, more than 3 steps from both ends, for spots.
  write_ascii_pgm(dir, "c.pgm", room_pixels(24, 6));
  const fs::path c = dir.write("c.yaml", yaml_text("c.pgm"));
  // Without room asked for at a spot; with it, none of the corridor's cells has any, and the
  // error says so and how to ask for less.
  o.spot_clearance_m = 0;
  EXPECT_TRUE(contains(error_of([&] { import_ros_map(c, o); }),
                       "(10 cells) has room for only 2 hiding spots"));
  o.spot_clearance_m = 0.5;
  EXPECT_TRUE(contains(error_of([&] { import_ros_map(c, o); }),
                       "(10 cells) has room for only 0 hiding spots more than 3 steps from both "
                       "start centres and in a free square of 5 x 5 cells, not 7; ask for fewer "
                       "(--spots), keep them nearer the starts (--spot-keep-off), with less room "
                       "(--spot-clearance) or use smaller cells"));
  // Cells smaller than a pixel.
  o.cell_m = 0.01;
  EXPECT_TRUE(contains(error_of([&] { import_ros_map(c, o); }),
                       "must be at least the map's resolution (0.05 m)"));
}

TEST(RosMapImport, LoadMapFileImportsARosYamlDirectly) {
  TempDir dir;
  write_ascii_pgm(dir, "Lab_Map.pgm", room_pixels(120, 90));  // 6 m x 4.5 m: 20 x 15 cells of 0.3 m
  const fs::path y = dir.write("Lab_Map.yaml", yaml_text("Lab_Map.pgm"));
  const Map m = load_map_file(y);
  EXPECT_EQ(m.name, "lab-map");
  EXPECT_EQ(m.cell_size_m, 0.3);
  EXPECT_EQ(m.hiding_spots.size(), 7u);
  EXPECT_EQ(m.source, y.string());
  // It is listed and resolved like our own maps.
  EXPECT_EQ(list_map_files(dir.path()), (std::vector<fs::path>{y}));
  EXPECT_EQ(resolve_map("Lab_Map", dir.path()), y);
  // A bad one reports its own error through load_map_file.
  const fs::path bad = dir.write("bad.yaml", yaml_text("missing.pgm"));
  EXPECT_TRUE(contains(error_of([&] { load_map_file(bad); }), "missing.pgm' does not exist"));
}

// ---------------------------------------------------------------------------------------------
// Spawn areas and hiding spots on their own.

TEST(HidingSpots, OccludedPlacesComeFirstAndSpotsStayApart) {
  // A room with two alcoves, one cell wide and three deep, in the middles of its north and south
  // walls: their ends are the cells fewest others see.
  const auto closed = testing::tiny_world({
      "###################",
      "#########.#########",
      "#########.#########",
      "#########.#########",
      "#.................#",
      "#.................#",
      "#.................#",
      "#.................#",
      "#.................#",
      "#.................#",
      "#.................#",
      "#.................#",
      "#.................#",
      "#.................#",
      "#########.#########",
      "#########.#########",
      "#########.#########",
      "###################",
  });
  const auto one = choose_hiding_spots(*closed, 1, {}, 0);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_TRUE(one[0].cell == (Cell{1, 9}) || one[0].cell == (Cell{16, 9}))
      << one[0].cell.row << "," << one[0].cell.col;
  int least = closed->visibility().score(0);
  for (int v = 0; v < closed->node_count(); ++v)
    least = std::min(least, closed->visibility().score(v));
  EXPECT_EQ(one[0].score, least);
  // Two spots: both alcove ends, far apart.
  const auto two = choose_hiding_spots(*closed, 2, {}, 0);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(std::set<Cell>({two[0].cell, two[1].cell}), (std::set<Cell>{{1, 9}, {16, 9}}));
  // Six spots are pairwise apart and none is within keep_off of the avoided cell.
  const Cell avoid{9, 9};
  const auto six = choose_hiding_spots(*closed, 6, {avoid}, 3);
  ASSERT_EQ(six.size(), 6u);
  for (const auto& a : six) {
    EXPECT_GT(closed->distance(a.cell, avoid), 3);
    for (const auto& b : six) {
      if (a.cell != b.cell) {
        EXPECT_GE(closed->distance(a.cell, b.cell), 2);
      }
    }
  }
  // Asking for more spots than cells returns what fits.
  EXPECT_LT(choose_hiding_spots(*closed, 1000, {}, 0).size(), 1000u);
  // With room for a person (a free square of 2 x 2), none is in the one-cell-wide alcoves, the
  // tips of streaks on a SLAM map: the room's corners, the next most occluded, come first.
  const auto roomy = choose_hiding_spots(*closed, 4, {}, 0, 2);
  ASSERT_EQ(roomy.size(), 4u);
  for (const auto& spot : roomy) {
    SCOPED_TRACE(std::to_string(spot.cell.row) + "," + std::to_string(spot.cell.col));
    EXPECT_TRUE(has_clearance(*closed, spot.cell, 2));
    EXPECT_TRUE(spot.cell.row >= 4 && spot.cell.row <= 13);
  }
  EXPECT_EQ(std::set<Cell>({roomy[0].cell, roomy[1].cell, roomy[2].cell, roomy[3].cell}),
            (std::set<Cell>{{4, 1}, {4, 17}, {13, 1}, {13, 17}}));
  EXPECT_FALSE(has_clearance(*closed, {1, 9}, 2));
  EXPECT_TRUE(has_clearance(*closed, {4, 9}, 2));
  EXPECT_FALSE(has_clearance(*closed, {4, 9}, 11));  // the room is 10 rows high
  EXPECT_TRUE(has_clearance(*closed, {4, 9}, 10));
}

TEST(HidingSpots, SpawnAreasSitAtTheFarEndsOfTheRegion) {
  // An L-shaped corridor: its two ends are the farthest cells.
  const auto w = testing::tiny_world({
      "##########",
      "#........#",
      "########.#",
      "########.#",
      "########.#",
      "##########",
  });
  const SpawnAreas s = choose_spawn_areas(*w);
  EXPECT_EQ(std::set<Cell>({s.hider_centre, s.seeker_centre}), (std::set<Cell>{{1, 1}, {4, 8}}));
  EXPECT_EQ(s.hider.size(), 3u);  // an end cell and the two next to it along the corridor
  EXPECT_EQ(s.seeker.size(), 3u);
  const auto tiny = testing::tiny_world({"####", "#..#", "####"});
  EXPECT_THROW(choose_spawn_areas(*tiny), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// The real maps, when they are beside the repository.

fs::path ros_maps_dir() {
  if (const char* env = std::getenv("CDP_ROS_MAPS_DIR"); env && *env) return env;
  return fs::path(CDP_MAPS_DIR) / ".." / ".." / "shared" / "maps" / "ros";
}

TEST(RealRosMaps, EveryMapLoadsAndTheLargeOnesImport) {
  const fs::path dir = ros_maps_dir();
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no ROS maps at " << dir << " (set CDP_ROS_MAPS_DIR)";
  int maps = 0;
  for (const auto& sub : fs::directory_iterator(dir)) {
    if (!sub.is_directory()) continue;
    for (const auto& f : fs::directory_iterator(sub.path())) {
      if (f.path().extension() != ".yaml") continue;
      SCOPED_TRACE(f.path().string());
      ++maps;
      const RosOccupancy o = load_ros_occupancy(f.path());
      EXPECT_GT(o.width, 0);
      EXPECT_GT(o.height, 0);
      EXPECT_EQ(o.data.size(),
                static_cast<std::size_t>(o.width) * static_cast<std::size_t>(o.height));
      // Each of these maps has free and occupied pixels.
      EXPECT_TRUE(std::count(o.data.begin(), o.data.end(), kRosFree) > 0);
      EXPECT_TRUE(std::count(o.data.begin(), o.data.end(), kRosOccupied) > 0);
    }
  }
  EXPECT_GT(maps, 0);
  const fs::path tb3 = dir / "tb3_nav2_map" / "map.yaml";
  if (fs::exists(tb3)) {
    // The map_saver grey 205 (p = 0.19608, just above free_thresh 0.196) is unknown: the
    // TurtleBot3 map is mostly unknown around the arena.
    const RosOccupancy o = load_ros_occupancy(tb3);
    EXPECT_EQ(o.width, 384);
    EXPECT_EQ(o.height, 384);
    const cv::Mat img =
        cv::imread((dir / "tb3_nav2_map" / "map.pgm").string(), cv::IMREAD_GRAYSCALE);
    long grey = 0;
    for (int r = 0; r < img.rows; ++r) {
      for (int c = 0; c < img.cols; ++c) {
        if (img.at<std::uint8_t>(r, c) == 205) {
          ++grey;
          EXPECT_EQ(o.at(r, c), kRosUnknown);
        }
      }
    }
    EXPECT_GT(grey, 384L * 384L / 2);
  }
  // The two imported maps shipped in maps/ are what importing them again gives.
  const struct {
    const char* yaml;
    const char* name;
    double cell;
  } shipped[] = {{"tb3_nav2_map/map.yaml", "tb3-world", 0.2},
                 {"nav2_depot/depot.yaml", "depot", 0.8}};
  for (const auto& s : shipped) {
    const fs::path y = dir / s.yaml;
    const fs::path ours = fs::path(CDP_MAPS_DIR) / (std::string(s.name) + ".yaml");
    if (!fs::exists(y) || !fs::exists(ours)) continue;
    SCOPED_TRACE(s.name);
    RosImportOptions o;
    o.cell_m = s.cell;
    o.name = s.name;
    // Both were imported before the cleaning, the spots' distance from the starts and their
    // clearance (docs/maps.md): as then, without the one, with the spots 3 steps off the
    // starts, on any cell.
    o.clean = std::nullopt;
    o.spot_keep_off = kSpawnRadius + 1;
    o.spot_clearance_m = 0;
    const RosImport im = import_ros_map(y, o);
    std::ifstream in(ours, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    EXPECT_EQ(im.yaml, text.str()) << "maps/" << s.name << ".yaml differs from a fresh import";
    EXPECT_EQ(im.map.hiding_spots.size(), 7u);
  }
}

}  // namespace
}  // namespace cdp
