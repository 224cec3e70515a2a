// The paired comparison's files: STEM.md, .json, .dat and .gp for a method against its
// baselines, a baseline left out when asked, and no file left of an earlier run when there is
// nothing to pair.

#include "report/paired.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/study_rows.hpp"
#include "report/format.hpp"
#include "report_testing.hpp"

namespace cdp::report {
namespace {

using testing::episode_row;
using testing::lines_of;
using testing::read_text;
using testing::TempDir;

// One map, two starts of one strategy: cdp 10 and 20, distance 14 and 20, random 50 and 60.
const std::vector<EpisodeRow> kRows{
    episode_row("room", "cdp", 0, 0, 10, true),
    episode_row("room", "cdp", 0, 1, 20, true),
    episode_row("room", "distance", 0, 0, 14, true),
    episode_row("room", "distance", 0, 1, 20, true),
    episode_row("room", "random", 0, 0, 50, true),
    episode_row("room", "random", 0, 1, 60, true),
};

FigureOptions no_gnuplot() {
  FigureOptions o;
  o.gnuplot = "/nonexistent/gnuplot";
  return o;
}

TEST(PairedFiles, AMethodAgainstEachBaseline) {
  const TempDir dir;
  std::string warning;
  const std::string table =
      write_paired(dir.path(), kRows, "cdp", "", "paired", no_gnuplot(), warning);
  EXPECT_NE(table.find("| room | cdp - distance | 2 | -2.00 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| room | cdp - random | 2 | -40.00 |"), std::string::npos) << table;
  EXPECT_NE(warning.find("paired.png not drawn"), std::string::npos) << warning;

  const std::string md = read_text(dir.path() / "paired.md");
  EXPECT_EQ(md.rfind("# The cdp seeker against each baseline, start by start\n", 0), 0u) << md;
  EXPECT_NE(md.find(table), std::string::npos);  // the pooled table, then per strategy
  EXPECT_NE(md.find("## Per strategy"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(read_text(dir.path() / "paired.json")).size(), 4u);

  // A block per baseline (gnuplot's index), a line per map: x, name, mean, interval.
  const auto dat = lines_of(read_text(dir.path() / "paired.dat"));
  ASSERT_EQ(dat.size(), 6u) << read_text(dir.path() / "paired.dat");
  EXPECT_EQ(dat[0], "# cdp - distance: x map mean low high");
  EXPECT_EQ(dat[1].rfind("0 \"room\" -2 ", 0), 0u) << dat[1];
  EXPECT_EQ(dat[4], "# cdp - random: x map mean low high");
  const std::string gp = read_text(dir.path() / "paired.gp");
  EXPECT_NE(gp.find("set output 'paired.png'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set multiplot layout 1,2"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set title \"cdp - random\""), std::string::npos) << gp;
}

TEST(PairedFiles, ABaselineLeftOut) {
  const TempDir dir;
  std::string warning;
  const std::string table =
      write_paired(dir.path(), kRows, "cdp", "random", "paired", no_gnuplot(), warning);
  EXPECT_NE(table.find("cdp - distance"), std::string::npos) << table;
  EXPECT_EQ(table.find("cdp - random"), std::string::npos) << table;
  EXPECT_EQ(read_text(dir.path() / "paired.dat").find("random"), std::string::npos);
}

TEST(PairedFiles, NothingToPairRemovesAnEarlierRunsFiles) {
  const TempDir dir;
  std::string warning;
  write_paired(dir.path(), kRows, "cdp", "", "paired", no_gnuplot(), warning);
  write_text(dir.path() / "paired.png", "a picture of the earlier run");
  const std::vector<EpisodeRow> alone{episode_row("room", "cdp", 0, 0, 10, true)};
  warning.clear();
  EXPECT_EQ(write_paired(dir.path(), alone, "cdp", "", "paired", no_gnuplot(), warning), "");
  EXPECT_EQ(warning, "");
  for (const char* ext : {".md", ".json", ".dat", ".gp", ".png"}) {
    EXPECT_FALSE(std::filesystem::exists(dir.path() / ("paired" + std::string(ext)))) << ext;
  }
}

}  // namespace
}  // namespace cdp::report
