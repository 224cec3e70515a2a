// The shipped maps: each one loads, builds a World and is playable as the experiments assume (6
// to 8 hiding spots as in the paper's policy banks, every spot reachable from every other, a
// spawn area for each side). One test instance per file, named after the map, so that a broken
// map is named in ctest's output.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "cdp/io/map_file.hpp"
#include "cdp/world/world.hpp"

namespace cdp {
namespace {

namespace fs = std::filesystem;

const fs::path kMapsDir = CDP_MAPS_DIR;

std::string cell_text(Cell c) {
  return "[" + std::to_string(c.row) + ", " + std::to_string(c.col) + "]";
}

TEST(ShippedMaps, ThePapersFourMapsAreThere) {
  const auto files = list_map_files(kMapsDir);
  for (const char* name :
       {"small-dense-room", "medium-dense-room", "large-sparse-room", "crossroad"}) {
    EXPECT_NE(std::find(files.begin(), files.end(), kMapsDir / (std::string(name) + ".yaml")),
              files.end())
        << name << ".yaml is missing from " << kMapsDir;
  }
}

// A test parameter that prints as the map's name, which keeps ctest's test names short.
struct MapFile {
  fs::path path;
};
void PrintTo(const MapFile& f, std::ostream* os) { *os << f.path.stem().string(); }

class ShippedMap : public ::testing::TestWithParam<MapFile> {
 protected:
  // Loading is part of what is tested, so a map that fails to load fails the test here with the
  // reader's message (which names file, line and column) rather than aborting the suite.
  std::shared_ptr<const World> load() const {
    try {
      return World::build(load_map_file(GetParam().path));
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
      return nullptr;
    }
  }
};

TEST_P(ShippedMap, LoadsAndBuildsAWorld) {
  const auto world = load();
  ASSERT_NE(world, nullptr);
  EXPECT_EQ(world->map().name, GetParam().path.stem().string());
  EXPECT_GT(world->node_count(), 0);
}

TEST_P(ShippedMap, HasSixToEightHidingSpots) {
  const auto world = load();
  ASSERT_NE(world, nullptr);
  const auto n = world->map().hiding_spots.size();
  EXPECT_GE(n, 6u);
  EXPECT_LE(n, 8u);
}

TEST_P(ShippedMap, EveryHidingSpotIsPlayableAndReachableFromEveryOther) {
  const auto world = load();
  ASSERT_NE(world, nullptr);
  const auto& spots = world->map().hiding_spots;
  for (const auto& s : spots) {
    EXPECT_TRUE(world->playable(s.cell)) << s.name << " at " << cell_text(s.cell);
  }
  for (const auto& a : spots) {
    for (const auto& b : spots) {
      if (!world->playable(a.cell) || !world->playable(b.cell)) continue;  // reported above
      const int d = world->distance(a.cell, b.cell);
      EXPECT_LT(d, DistanceTable::kUnreachable) << a.name << " -> " << b.name;
      // Distinct spots on one cell would be one strategy twice.
      if (a.name != b.name) {
        EXPECT_GT(d, 0) << a.name << " and " << b.name << " share a cell";
      }
    }
  }
}

TEST_P(ShippedMap, HasPlayableSpawnCellsForEachSide) {
  const auto world = load();
  ASSERT_NE(world, nullptr);
  const Map& m = world->map();
  // The file itself marks both spawn areas (World would otherwise fall back to every cell).
  EXPECT_FALSE(m.hider_spawn.empty()) << "no hider spawn symbol in the grid";
  EXPECT_FALSE(m.seeker_spawn.empty()) << "no seeker spawn symbol in the grid";
  for (const Cell& c : m.hider_spawn)
    EXPECT_TRUE(world->playable(c)) << "hider spawn " << cell_text(c);
  for (const Cell& c : m.seeker_spawn)
    EXPECT_TRUE(world->playable(c)) << "seeker spawn " << cell_text(c);
  EXPECT_FALSE(world->hider_spawn().empty());
  EXPECT_FALSE(world->seeker_spawn().empty());
}

std::vector<MapFile> shipped_maps() {
  std::vector<MapFile> files;
  for (auto& f : list_map_files(kMapsDir)) files.push_back({f});
  return files;
}

// Test names may hold only letters, digits and '_'.
std::string map_test_name(const ::testing::TestParamInfo<MapFile>& info) {
  std::string name = info.param.path.stem().string();
  std::replace_if(
      name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); },
      '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Maps, ShippedMap, ::testing::ValuesIn(shipped_maps()), map_test_name);

}  // namespace
}  // namespace cdp
