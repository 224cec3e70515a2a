// The paired comparison's tables and JSON, from rows made by hand, and its files: STEM.md,
// .json, .dat and .gp for a method against its baselines, a baseline left out when asked, and no
// file left of an earlier run when there is nothing to pair.

#include "report/paired.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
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

// ---- Tables and JSON --------------------------------------------------------------------------

PairedDifference difference(std::string map, std::string baseline, int strategy, int pairs,
                            double mean_difference, Interval ci, int faster, int same, int slower) {
  PairedDifference d;
  d.map = std::move(map);
  d.method = "cdp";
  d.baseline = std::move(baseline);
  d.strategy = strategy;
  d.strategy_name = strategy < 0 ? "" : strategy == 0 ? "east" : "south";
  d.pairs = pairs;
  d.mean_method = 20;
  d.mean_baseline = 20 - mean_difference;
  d.mean_difference = mean_difference;
  d.ci = ci;
  d.faster = faster;
  d.same = same;
  d.slower = slower;
  return d;
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// As paired_differences orders them: per map and baseline, the pooled row, then per strategy.
std::vector<PairedDifference> hand_made() {
  return {difference("room", "distance", -1, 6, -5, {-9.126, -1.5}, 3, 2, 1),
          difference("room", "distance", 0, 3, 0, {-5, 5}, 1, 1, 1),
          difference("room", "distance", 1, 3, -10, {-28, -0.001}, 2, 1, 0),
          difference("room", "random", -1, 3, -20, {-32, -1e-12}, 2, 1, 0),
          difference("room", "random", 1, 3, -20, {-32, -1e-12}, 2, 1, 0),
          difference("zoo", "distance", -1, 1, 2, {kNaN, kNaN}, 0, 0, 1),
          difference("zoo", "distance", 0, 1, 2, {kNaN, kNaN}, 0, 0, 1)};
}

TEST(PairedTables, PooledRowsAtTwoDecimals) {
  const std::string pooled = paired_markdown_table(hand_made());
  EXPECT_EQ(pooled.rfind("| map | method - baseline | pairs | mean difference | 95% CI | faster | "
                         "same | slower |\n|---|---|--:|--:|--:|--:|--:|--:|\n",
                         0),
            0u)
      << pooled;
  EXPECT_NE(pooled.find("| room | cdp - distance | 6 | -5.00 | [-9.13, -1.50] | 3 | 2 | 1 |\n"),
            std::string::npos)
      << pooled;
  // A tiny negative end is 0.00, not -0.00.
  EXPECT_NE(pooled.find("| room | cdp - random | 3 | -20.00 | [-32.00, 0.00] | 2 | 1 | 0 |\n"),
            std::string::npos)
      << pooled;
  EXPECT_NE(pooled.find("| zoo | cdp - distance | 1 | 2.00 | n/a | 0 | 0 | 1 |\n"),
            std::string::npos)
      << pooled;
  EXPECT_EQ(std::count(pooled.begin(), pooled.end(), '\n'), 2 + 3);  // header, rule, pooled rows
}

TEST(PairedTables, PerStrategyRowsNameTheStrategy) {
  const std::string by_strategy = paired_strategy_markdown_table(hand_made());
  EXPECT_EQ(by_strategy.rfind("| map | strategy | method - baseline | pairs |", 0), 0u);
  EXPECT_NE(by_strategy.find("| room | 0 east | cdp - distance | 3 | 0.00 | [-5.00, 5.00] |"),
            std::string::npos)
      << by_strategy;
  EXPECT_NE(by_strategy.find("| room | 1 south | cdp - distance | 3 | -10.00 | [-28.00, 0.00] | "
                             "2 | 1 | 0 |"),
            std::string::npos)
      << by_strategy;
  EXPECT_EQ(by_strategy.find("| 6 |"), std::string::npos);  // no pooled row
  EXPECT_EQ(std::count(by_strategy.begin(), by_strategy.end(), '\n'), 2 + 4);
}

TEST(PairedTables, TheIntervalColumnNamesTheLevel) {
  auto d = hand_made();
  for (auto& r : d) r.level = 0.9;
  EXPECT_NE(paired_markdown_table(d).find("| 90% CI |"), std::string::npos);
  EXPECT_NE(paired_strategy_markdown_table(d).find("| 90% CI |"), std::string::npos);
  EXPECT_NE(paired_markdown_table({}).find("| 95% CI |"), std::string::npos);
}

TEST(PairedTables, JsonHoldsEveryField) {
  const auto d = hand_made();
  const auto j = nlohmann::json::parse(paired_json(d));
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), d.size());
  EXPECT_EQ(j[0]["map"], "room");
  EXPECT_EQ(j[0]["method"], "cdp");
  EXPECT_EQ(j[0]["baseline"], "distance");
  EXPECT_EQ(j[0]["strategy"], -1);
  EXPECT_EQ(j[0]["strategy_name"], "");
  EXPECT_EQ(j[0]["pairs"], 6);
  EXPECT_EQ(j[0]["mean_method"], 20.0);
  EXPECT_EQ(j[0]["mean_baseline"], 25.0);
  EXPECT_EQ(j[0]["mean_difference"], -5.0);
  EXPECT_EQ(j[0]["ci"]["low"].get<double>(), -9.126);  // full precision
  EXPECT_EQ(j[0]["ci"]["high"].get<double>(), -1.5);
  EXPECT_EQ(j[0]["level"], 0.95);
  EXPECT_EQ(j[0]["faster"], 3);
  EXPECT_EQ(j[0]["same"], 2);
  EXPECT_EQ(j[0]["slower"], 1);
  EXPECT_EQ(j[2]["strategy"], 1);
  EXPECT_EQ(j[2]["strategy_name"], "south");
  EXPECT_TRUE(j[5]["ci"]["low"].is_null());  // no interval: JSON has no NaN
  EXPECT_EQ(nlohmann::json::parse(paired_json({})), nlohmann::json::array());
}

// ---- Files -------------------------------------------------------------------------------------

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
