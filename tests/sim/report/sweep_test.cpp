// The sweep's files: cells.json, every cell's episodes, sweep.csv, sweep.md and the heatmap from
// hand-made rows, their shards joined, and the shards of another sweep refused.

#include "report/sweep.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/study_rows.hpp"
#include "engine/sweep_rows.hpp"
#include "report/episodes_csv.hpp"
#include "report_testing.hpp"

namespace cdp::report {
namespace {

using testing::expect_same_rows;
using testing::hand_made;
using testing::HandMade;
using testing::lines_of;
using testing::paper_base;
using testing::quick_bootstrap;
using testing::read_text;
using testing::TempDir;

TEST(SweepFiles, OutputsOfTwoCells) {
  const TempDir dir;
  const HandMade h = hand_made();
  const auto results = write_sweep_outputs(dir.path(), h.spec, h.cells, h.rows, quick_bootstrap());
  ASSERT_EQ(results.size(), 2u);
  EXPECT_DOUBLE_EQ(results[0].paired.mean_difference, -18.5);

  EXPECT_EQ(read_text(dir.path() / "cells.json"), sweep_cells_json(h.spec, h.cells) + "\n");
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE("cell " + std::to_string(c));
    const auto file = dir.path() / "cells" / std::to_string(c) / "episodes.csv";
    ASSERT_TRUE(std::filesystem::exists(file));
    auto expected = h.rows[static_cast<std::size_t>(c)];
    sort_rows(expected);
    expect_same_rows(read_episodes_csv(file), expected, true);
  }

  const auto csv = lines_of(read_text(dir.path() / "sweep.csv"));
  ASSERT_EQ(csv.size(), 3u);  // the header and one line per cell and map
  EXPECT_EQ(
      csv[0].rfind("cell,column,variant,map,pairs,mean_cdp,mean_distance,mean_difference,", 0), 0u)
      << csv[0];
  EXPECT_EQ(csv[1].rfind("0,,base,room,4,40.000,58.500,-18.500,", 0), 0u) << csv[1];
  EXPECT_NE(csv[1].find(",2,2,0,4.000,0.750,0.500"), std::string::npos) << csv[1];
  EXPECT_EQ(csv[2].rfind("1,,cone-penalty=0,room,2,24.000,21.000,3.000,", 0), 0u) << csv[2];
  EXPECT_NE(csv[2].find(",1,0,1,1.500,1.000,1.000"), std::string::npos) << csv[2];

  const std::string md = read_text(dir.path() / "sweep.md");
  EXPECT_NE(md.find("## room"), std::string::npos) << md;
  EXPECT_NE(md.find("| base | "), std::string::npos) << md;
  // One pair per strategy: no interval (n/a), and so not bold.
  EXPECT_NE(md.find("| cone-penalty=0 | 3.0 n/a |"), std::string::npos) << md;
  EXPECT_NE(md.find("| variant | all |"), std::string::npos) << md;
  EXPECT_NE(md.find("-18.5 ["), std::string::npos) << md;

  const auto png = dir.path() / "sweep.png";
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 0u);
  EXPECT_EQ(read_text(png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST(SweepFiles, ShardsJoinIntoTheWholeRows) {
  const TempDir whole, one, two, merged;
  const HandMade h = hand_made();
  // Each shard holds every other row of every cell.
  std::vector<std::vector<EpisodeRow>> first(h.rows.size()), second(h.rows.size());
  for (std::size_t c = 0; c < h.rows.size(); ++c) {
    for (std::size_t i = 0; i < h.rows[c].size(); ++i) {
      (i % 2 ? second : first)[c].push_back(h.rows[c][i]);
    }
  }
  write_sweep_outputs(whole.path(), h.spec, h.cells, h.rows, quick_bootstrap());
  write_sweep_outputs(one.path(), h.spec, h.cells, first, quick_bootstrap());
  write_sweep_outputs(two.path(), h.spec, h.cells, second, quick_bootstrap());

  const std::string json = sweep_cells_json(h.spec, h.cells);
  const auto rows = merge_sweep_shards({one.path(), two.path()}, json, h.cells.size());
  ASSERT_EQ(rows.size(), h.cells.size());
  for (std::size_t c = 0; c < rows.size(); ++c) {
    SCOPED_TRACE("cell " + std::to_string(c));
    auto expected = h.rows[c];
    sort_rows(expected);
    expect_same_rows(rows[c], expected, true);
  }
  // Written again, the joined rows give the whole run's table.
  write_sweep_outputs(merged.path(), h.spec, h.cells, rows, quick_bootstrap());
  EXPECT_EQ(read_text(merged.path() / "sweep.csv"), read_text(whole.path() / "sweep.csv"));
  EXPECT_EQ(read_text(merged.path() / "sweep.md"), read_text(whole.path() / "sweep.md"));

  // A shard given twice overlaps itself.
  EXPECT_THROW(merge_sweep_shards({one.path(), one.path()}, json, h.cells.size()),
               std::runtime_error);
}

TEST(SweepFiles, AShardOfAnotherSweepIsRefused) {
  const TempDir one, other, empty;
  const HandMade h = hand_made();
  write_sweep_outputs(one.path(), h.spec, h.cells, h.rows, quick_bootstrap());
  // The same number of cells, with other settings: cone-penalty=1 instead of 0.
  SweepSpec spec;
  spec.vary = {{"cone-penalty", {"1"}}};
  const auto cells = make_sweep_cells(spec, paper_base());
  ASSERT_EQ(cells.size(), h.cells.size());
  write_sweep_outputs(other.path(), spec, cells, h.rows, quick_bootstrap());

  const std::string json = sweep_cells_json(h.spec, h.cells);
  try {
    merge_sweep_shards({one.path(), other.path()}, json, h.cells.size());
    ADD_FAILURE() << "accepted another sweep's shard";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((other.path() / "cells.json").string()), std::string::npos) << m;
  }
  // A folder without cells.json, and one that does not exist.
  try {
    merge_sweep_shards({one.path(), empty.path()}, json, h.cells.size());
    ADD_FAILURE() << "accepted a folder without cells.json";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(empty.path().string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(merge_sweep_shards({one.path() / "missing"}, json, h.cells.size()),
               std::runtime_error);
}

}  // namespace
}  // namespace cdp::report
