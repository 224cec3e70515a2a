// The experiment's files: the summary's tables and JSON, and write_outputs, which writes every
// file of a run (with gnuplot, and without it), the paired files only when there is a pair.

#include "report/experiment.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/study_rows.hpp"
#include "report/episodes_csv.hpp"
#include "report/format.hpp"
#include "report_testing.hpp"

namespace cdp::report {
namespace {

using testing::episode_row;
using testing::read_text;
using testing::TempDir;

// Two maps; m0 without random rows, cdp's identified step set on one of two episodes.
const std::vector<EpisodeRow> kRows{episode_row("m1", "random", 0, 0, 100, false),
                                    episode_row("m1", "cdp", 0, 0, 10, true, 3, 2, 1.5),
                                    episode_row("m1", "cdp", 1, 0, 30, true, -1, 4, 0.5),
                                    episode_row("m0", "cdp", 0, 0, 7, true)};

// ---- summary.md and summary.json ---------------------------------------------------------------

TEST(ExperimentSummary, TableHasALinePerMapAndMethod) {
  const std::string md = summary_markdown_table(summarize(kRows));
  EXPECT_EQ(md.rfind("| map | method | episodes | mean steps | se | catch rate |", 0), 0u) << md;
  // Mean 20 of 10 and 30 (se 10); identified on one of two; 2 ms over 6 plans.
  EXPECT_NE(md.find("| m1 | cdp | 2 | 20.00 | 10.00 | 1.000 | 3.00 | 0.500 | 0.333 |\n"),
            std::string::npos)
      << md;
  // Never planned, never identified: "-".
  EXPECT_NE(md.find("| m1 | random | 1 | 100.00 | 0.00 | 0.000 | - | 0.000 | - |\n"),
            std::string::npos)
      << md;
  EXPECT_LT(md.find("| m0 |"), md.find("| m1 |"));
}

TEST(ExperimentSummary, JsonHoldsEveryFieldAndNullForWhatIsNotSet) {
  const auto j = nlohmann::json::parse(summary_json(summarize(kRows)));
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[1]["map"], "m1");
  EXPECT_EQ(j[1]["method"], "cdp");
  EXPECT_EQ(j[1]["episodes"], 2);
  EXPECT_EQ(j[1]["mean_steps"], 20.0);
  EXPECT_EQ(j[1]["se_steps"], 10.0);
  EXPECT_EQ(j[1]["catch_rate"], 1.0);
  EXPECT_EQ(j[1]["mean_identified_step"], 3.0);
  EXPECT_EQ(j[1]["identified_rate"], 0.5);
  EXPECT_EQ(j[1]["mean_planning_ms_per_plan"], 2.0 / 6);
  EXPECT_TRUE(j[2]["mean_identified_step"].is_null());
  EXPECT_TRUE(j[2]["mean_planning_ms_per_plan"].is_null());
}

TEST(ExperimentSummary, MarkdownNamesTheStepLimitAndTablesEachMapsStrategies) {
  const std::string md = summary_markdown(summarize(kRows), kRows, 100);
  EXPECT_NE(md.find("an escape counts as the step limit, 100."), std::string::npos) << md;
  EXPECT_NE(md.find("## m1: mean steps per strategy (± se)\n\n| strategy | cdp | random |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 0 spot0 | 10.0 ± 0.0 | 100.0 ± 0.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 spot1 | 30.0 ± 0.0 | - |"), std::string::npos) << md;  // no random rows
  EXPECT_NE(summary_markdown(summarize(kRows), kRows, std::nullopt)
                .find("an escape counts as the step limit."),
            std::string::npos);
}

// ---- Every file
// ----------------------------------------------------------------------------------

TEST(ExperimentOutputs, WithoutGnuplot) {
  const TempDir tmp;
  const auto& dir = tmp.path();
  const std::vector<EpisodeRow> rows{episode_row("m1", "random", 0, 0, 100, false),
                                     episode_row("m1", "cdp", 0, 0, 10, true, 3, 2, 1.5),
                                     episode_row("m0", "cdp", 0, 0, 7, true)};
  FigureOptions missing;
  missing.gnuplot = "/nonexistent/gnuplot";
  const OutputReport rep = write_outputs(dir, rows, std::nullopt, missing);
  EXPECT_FALSE(rep.figure_drawn);
  EXPECT_NE(rep.figure_warning.find("gnuplot"), std::string::npos);
  ASSERT_EQ(rep.summary.size(), 3u);
  for (const char* f : {"episodes.csv", "summary.json", "summary.md", "fig5.dat", "fig5.gp",
                        "mechanism.md", "mechanism.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "fig5.png"));
  // The CSV is sorted; the rows read back.
  const auto back = read_episodes_csv(dir / "episodes.csv");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[0].map, "m0");
  EXPECT_EQ(back[2].method, "random");

  const std::string json = read_text(dir / "summary.json");
  for (const char* key :
       {"\"map\"", "\"method\"", "\"episodes\"", "\"mean_steps\"", "\"se_steps\"", "\"catch_rate\"",
        "\"mean_identified_step\"", "\"identified_rate\"", "\"mean_planning_ms_per_plan\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  EXPECT_NE(json.find("null"), std::string::npos);  // random: no plans, never identified
  const std::string md = read_text(dir / "summary.md");
  EXPECT_NE(md.find("| m1 | cdp | 1 | 10.00 |"), std::string::npos) << md;
  EXPECT_NE(md.find("## m1: mean steps per strategy"), std::string::npos) << md;
  // One mechanism row per (map, method), sorted; the random seeker's changed share is n/a.
  const std::string mech = read_text(dir / "mechanism.md");
  EXPECT_LT(mech.find("| m0 | cdp | 1 |"), mech.find("| m1 | cdp | 1 | 2 |")) << mech;
  EXPECT_NE(mech.find("| m1 | random | 1 | 0 | n/a |"), std::string::npos) << mech;
  EXPECT_NE(read_text(dir / "mechanism.json").find("\"changed_share\""), std::string::npos);
  // The escape's steps name the step limit in the figure's label.
  EXPECT_NE(read_text(dir / "fig5.gp").find("step limit, 100"), std::string::npos);
  const std::string dat = read_text(dir / "fig5.dat");
  EXPECT_NE(dat.find("\"m0\"  7.0000 0.0000  NaN NaN"), std::string::npos)
      << dat;  // m0 has no random rows
}

// Each map played to its own step limit: the escapes end at different steps, and the report
// names no single limit (the study's settings.json lists them per map).
TEST(ExperimentOutputs, EscapesAtDifferentLimitsNameNoSingleLimit) {
  const TempDir tmp;
  const std::vector<EpisodeRow> rows{episode_row("m0", "random", 0, 0, 100, false),
                                     episode_row("m1", "random", 0, 0, 150, false),
                                     episode_row("m1", "cdp", 0, 0, 12, true)};
  FigureOptions missing;
  missing.gnuplot = "/nonexistent/gnuplot";
  write_outputs(tmp.path(), rows, std::nullopt, missing);
  const std::string md = read_text(tmp.path() / "summary.md");
  EXPECT_NE(md.find("an escape counts as the step limit."), std::string::npos) << md;
  EXPECT_EQ(md.find("step limit, 1"), std::string::npos) << md;
  EXPECT_EQ(read_text(tmp.path() / "fig5.gp").find("step limit, 1"), std::string::npos);
}

TEST(ExperimentOutputs, FigureWithGnuplot) {
  if (std::system("gnuplot --version >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "gnuplot is not installed";
  const TempDir tmp;
  const auto& dir = tmp.path();
  const OutputReport rep = write_outputs(
      dir,
      {episode_row("m", "cdp", 0, 0, 10, true), episode_row("m", "cdp", 0, 1, 14, true),
       episode_row("m", "random", 0, 0, 60, true)},
      100);
  EXPECT_TRUE(rep.figure_drawn) << rep.figure_warning;
  EXPECT_TRUE(std::filesystem::exists(dir / "fig5.png"));
  EXPECT_GT(std::filesystem::file_size(dir / "fig5.png"), 1000u);
}

// The paired files are written when the rows hold the compared method and another; a run
// without them leaves none of an earlier run's behind.
TEST(ExperimentOutputs, PairedFilesOnlyWithAPair) {
  const TempDir tmp;
  const auto& dir = tmp.path();
  FigureOptions missing;
  missing.gnuplot = "/nonexistent/gnuplot";
  std::vector<EpisodeRow> rows = kRows;
  rows.push_back(episode_row("m1", "cdp-watch", 0, 0, 12, true));
  const OutputReport first = write_outputs(dir, rows, 100, missing);
  for (const char* f : {"paired.md", "paired.json", "paired.dat", "paired.gp", "paired-watch.md",
                        "paired-watch.json", "paired-watch.dat", "paired-watch.gp"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  // paired.* leaves cdp-watch out; paired-watch.* holds it against every other method.
  EXPECT_EQ(read_text(dir / "paired.md").find("cdp - cdp-watch"), std::string::npos);
  EXPECT_NE(read_text(dir / "paired-watch.md").find("cdp-watch - cdp"), std::string::npos);
  EXPECT_NE(first.paired_table.find("| m1 | cdp - random | 1 |"), std::string::npos)
      << first.paired_table;

  const OutputReport second =
      write_outputs(dir, {episode_row("m1", "random", 0, 0, 100, false)}, 100, missing);
  EXPECT_TRUE(second.paired_table.empty());
  for (const char* f : {"paired.md", "paired.json", "paired-watch.md", "paired-watch.gp"}) {
    EXPECT_FALSE(std::filesystem::exists(dir / f)) << f;
  }
}

}  // namespace
}  // namespace cdp::report
