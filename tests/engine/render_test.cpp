// Pictures and text frames of a world. The pictures are checked by sampling cell centres (grid
// lines run along cell edges and labels sit in known places, so a centre shows the cell's fill),
// comparing cells of different kinds rather than asserting exact colours, which are a matter of
// taste and free to change.

#include "cdp/io/render.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/tiny_map.hpp"

namespace cdp {
namespace {

namespace fs = std::filesystem;
using cdp::testing::tiny_world;

// A room with a 2x2 table, both spawn areas and two hiding spots. The table's name is written
// across row 2 from its first cell, so pixel samples stay off row 2 right of column 1.
// clang-format off
const std::vector<std::string> kRoom{
    "########",
    "#h....s#",
    "#.TT...#",
    "#.TT...#",
    "#......#",
    "########",
};
// clang-format on
constexpr Cell kWallCell{0, 3}, kFloorCell{4, 5}, kOtherFloorCell{3, 5}, kTableCell{3, 3};
constexpr Cell kHiderSpawn{1, 1}, kSeekerSpawn{1, 6}, kSpot0{4, 1}, kSpot1{3, 4};

std::shared_ptr<const World> room() {
  return tiny_world(kRoom,
                    {{"corner", kSpot0.row, kSpot0.col}, {"by-table", kSpot1.row, kSpot1.col}});
}

cv::Vec3b centre(const cv::Mat& img, Cell c, int px) {
  return img.at<cv::Vec3b>(c.row * px + px / 2, c.col * px + px / 2);
}
int brightness(const cv::Vec3b& v) { return v[0] + v[1] + v[2]; }

// So that failures print pixels as numbers, not as characters.
std::string text(const cv::Vec3b& v) {
  std::ostringstream s;
  s << "(" << int{v[0]} << ", " << int{v[1]} << ", " << int{v[2]} << ")";
  return s.str();
}

// A fresh folder under the system's temp folder, removed when the test ends however it ends.
// Named after the test and the process: ctest may run this file's tests in parallel.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("cdp-render-test-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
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

 private:
  fs::path path_;
};

TEST(RenderMap, ImageIsTheGridPlusALegendStrip) {
  const auto world = room();
  for (int px : {10, 24}) {
    SCOPED_TRACE(px);
    RenderOptions o;
    o.cell_pixels = px;
    const cv::Mat labelled = render_map(*world, o);
    EXPECT_EQ(labelled.type(), CV_8UC3);
    EXPECT_GE(labelled.cols, 8 * px);
    // The names of the spots are listed under the grid.
    EXPECT_GT(labelled.rows, 6 * px);
    o.label_spots = false;
    const cv::Mat plain = render_map(*world, o);
    EXPECT_EQ(plain.rows, 6 * px);
    EXPECT_GE(plain.cols, 8 * px);
  }
}

TEST(RenderMap, CellsAreColouredByKind) {
  const auto world = room();
  RenderOptions o;
  const int px = o.cell_pixels;
  const cv::Mat img = render_map(*world, o);
  const cv::Vec3b wall = centre(img, kWallCell, px), floor = centre(img, kFloorCell, px);
  const cv::Vec3b table = centre(img, kTableCell, px);
  EXPECT_NE(wall, floor) << text(wall);
  EXPECT_LT(brightness(wall), brightness(floor))
      << "walls are drawn dark: " << text(wall) << " vs " << text(floor);
  EXPECT_NE(table, floor) << text(table);
  EXPECT_NE(table, wall) << text(table);
  // Same kind, same colour.
  EXPECT_EQ(floor, centre(img, kOtherFloorCell, px)) << text(floor);
  EXPECT_EQ(wall, centre(img, {5, 6}, px)) << text(wall);
  EXPECT_EQ(table, centre(img, {3, 2}, px)) << text(table);
}

TEST(RenderMap, HidingSpotIsMarked) {
  const auto world = room();
  for (bool labels : {true, false}) {
    SCOPED_TRACE(labels ? "labelled" : "not labelled");
    RenderOptions o;
    o.label_spots = labels;
    const cv::Mat img = render_map(*world, o);
    const cv::Vec3b floor = centre(img, kFloorCell, o.cell_pixels);
    EXPECT_NE(centre(img, kSpot0, o.cell_pixels), floor);
    EXPECT_NE(centre(img, kSpot1, o.cell_pixels), floor);
  }
}

TEST(RenderMap, SpawnCellsAreTintedOnlyWhenAsked) {
  const auto world = room();
  RenderOptions o;
  const int px = o.cell_pixels;
  const cv::Mat shown = render_map(*world, o);
  const cv::Vec3b floor = centre(shown, kFloorCell, px);
  const cv::Vec3b hider = centre(shown, kHiderSpawn, px), seeker = centre(shown, kSeekerSpawn, px);
  EXPECT_NE(hider, floor) << text(hider);
  EXPECT_NE(seeker, floor) << text(seeker);
  EXPECT_NE(hider, seeker) << text(hider);
  o.show_spawn = false;
  const cv::Mat hidden = render_map(*world, o);
  EXPECT_EQ(centre(hidden, kHiderSpawn, px), centre(hidden, kFloorCell, px));
  EXPECT_EQ(centre(hidden, kSeekerSpawn, px), centre(hidden, kFloorCell, px));
}

TEST(RenderMap, FloorCutOffFromPlayIsDrawnApart) {
  // The pocket at [1, 6] is floor that no hiding spot reaches.
  const auto world = tiny_world({"########", "#....#.#", "########"}, {{"spot", 1, 1}});
  ASSERT_FALSE(world->playable({1, 6}));
  RenderOptions o;
  const cv::Mat img = render_map(*world, o);
  EXPECT_NE(centre(img, {1, 6}, o.cell_pixels), centre(img, {1, 3}, o.cell_pixels));
}

TEST(RenderMap, DrawingAgentsChangesTheImage) {
  const auto world = room();
  RenderOptions o;
  const int px = o.cell_pixels;
  const cv::Mat without = render_map(*world, o);
  const Cell hider{4, 6}, seeker{4, 3};
  o.agents = MatchState{.hider = {hider, Heading::W}, .seeker = {seeker, Heading::E}};
  const cv::Mat with = render_map(*world, o);
  ASSERT_EQ(with.size(), without.size());
  EXPECT_GT(cv::norm(with, without, cv::NORM_INF), 0);
  EXPECT_NE(centre(with, hider, px), centre(without, hider, px));
  EXPECT_NE(centre(with, seeker, px), centre(without, seeker, px));
  // Below the centre, off the heading arrow (both face along the row), the agent's own colour.
  const auto body = [&](Cell c) {
    return with.at<cv::Vec3b>(c.row * px + px / 2 + px / 4, c.col * px + px / 2);
  };
  EXPECT_NE(body(hider), body(seeker)) << "the two agents look alike: " << text(body(hider));
  // Exactly the cells either agent sees are shaded. Spots are skipped: their marks are drawn
  // over the shading.
  int shaded = 0;
  for (const Cell& c : world->nodes()) {
    if (c == hider || c == seeker || c == kSpot0 || c == kSpot1) continue;
    const bool seen = world->sees(o.agents->hider, c) || world->sees(o.agents->seeker, c);
    shaded += seen;
    if (seen) {
      EXPECT_NE(centre(with, c, px), centre(without, c, px))
          << "seen but not shaded: " << c.row << ", " << c.col;
    } else {
      EXPECT_EQ(centre(with, c, px), centre(without, c, px))
          << "shaded but not seen: " << c.row << ", " << c.col;
    }
  }
  EXPECT_GT(shaded, 0);
}

TEST(WritePng, WritesAPngThatReadsBack) {
  const TempDir dir;
  const cv::Mat img = render_map(*room());
  const fs::path file = dir.path() / "room.png";
  write_png(img, file);
  const cv::Mat back = cv::imread(file.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(back.empty()) << file;
  ASSERT_EQ(back.size(), img.size());
  // PNG is lossless: every pixel comes back.
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0);
}

TEST(WritePng, UnwritablePathThrowsNamingIt) {
  const TempDir dir;
  const fs::path file = dir.path() / "no-such-folder" / "room.png";
  try {
    write_png(render_map(*room()), file);
    ADD_FAILURE() << "no error writing into a folder that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(file));
}

std::vector<std::string> lines(const std::string& frame) {
  std::vector<std::string> out;
  std::istringstream in(frame);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

char at(const std::vector<std::string>& frame, Cell c) {
  return frame.at(static_cast<std::size_t>(c.row)).at(static_cast<std::size_t>(c.col));
}

TEST(AsciiFrame, AgentsWallsObjectsAndSpotsInTheirPlaces) {
  const auto world = room();
  // The seeker faces east along row 4; the hider stands in the north-west corner.
  const MatchState s{.hider = {{1, 1}, Heading::E}, .seeker = {{4, 3}, Heading::E}};
  const auto f = lines(ascii_frame(*world, s));
  ASSERT_EQ(f.size(), kRoom.size());
  for (const auto& row : f) EXPECT_EQ(row.size(), kRoom[0].size()) << row;
  EXPECT_EQ(at(f, {1, 1}), 'H');
  EXPECT_EQ(at(f, {4, 3}), 'S');
  EXPECT_EQ(at(f, {0, 0}), '#');
  EXPECT_EQ(at(f, {5, 7}), '#');
  EXPECT_EQ(at(f, {2, 2}), 'T');  // objects by their symbol in the file
  EXPECT_EQ(at(f, {3, 3}), 'T');
  EXPECT_EQ(at(f, kSpot0), '0');  // spots by their index
  EXPECT_EQ(at(f, kSpot1), '1');  // ... even inside the seeker's view
  EXPECT_EQ(at(f, {4, 4}), ':');  // the seeker sees the cell in front of it
  EXPECT_EQ(at(f, {4, 2}), '.');  // but not the one behind it
  EXPECT_EQ(at(f, {1, 2}), '.');
}

TEST(AsciiFrame, TheSeekersViewFollowsItsHeading) {
  const auto world = room();
  const MatchState east{.hider = {{1, 1}, Heading::E}, .seeker = {{4, 3}, Heading::E}};
  const MatchState west{.hider = {{1, 1}, Heading::E}, .seeker = {{4, 3}, Heading::W}};
  const auto fe = lines(ascii_frame(*world, east)), fw = lines(ascii_frame(*world, west));
  EXPECT_EQ(at(fe, {4, 5}), ':');
  EXPECT_EQ(at(fw, {4, 5}), '.');
  EXPECT_EQ(at(fw, {4, 2}), ':');
  EXPECT_EQ(at(fe, {4, 2}), '.');
}

TEST(AsciiFrame, HiderOnASpotAndACatch) {
  const auto world = room();
  const auto hidden =
      lines(ascii_frame(*world, {.hider = {kSpot0, Heading::N}, .seeker = {{1, 6}, Heading::N}}));
  EXPECT_EQ(at(hidden, kSpot0), 'H');  // the hider covers the spot's digit
  EXPECT_EQ(at(hidden, kSpot1), '1');
  // Both on one cell: a catch, drawn as one 'X'.
  const auto caught =
      lines(ascii_frame(*world, {.hider = {{4, 5}, Heading::N}, .seeker = {{4, 5}, Heading::E}}));
  EXPECT_EQ(at(caught, {4, 5}), 'X');
  for (const auto& row : caught) {
    EXPECT_EQ(row.find('H'), std::string::npos) << row;
    EXPECT_EQ(row.find('S'), std::string::npos) << row;
  }
}

TEST(AsciiFrame, FloorCutOffFromPlayIsBlank) {
  const auto world = tiny_world({"########", "#....#.#", "########"}, {{"spot", 1, 1}});
  const auto f =
      lines(ascii_frame(*world, {.hider = {{1, 1}, Heading::E}, .seeker = {{1, 4}, Heading::W}}));
  EXPECT_EQ(at(f, {1, 6}), ' ');
}

}  // namespace
}  // namespace cdp
