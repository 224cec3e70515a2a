// episodes.csv: written and read back exactly (quoting, the full 64-bit seed, doubles that are
// not short in decimal), its errors naming the file and the line, and the shards' files merged.

#include "report/episodes_csv.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/study_rows.hpp"
#include "report_testing.hpp"

namespace cdp::report {
namespace {

using testing::episode_row;
using testing::expect_same_rows;
using testing::read_text;
using testing::TempDir;

TEST(EpisodesCsv, RoundTrip) {
  const TempDir tmp;
  const auto& dir = tmp.path();
  std::vector<EpisodeRow> rows{episode_row("m1", "cdp", 0, 0, 10, true, 4, 5, 12.345),
                               episode_row("m1", "random", 1, 3, 100, false, -1, 0, 0)};
  rows[1].strategy_name = "behind the \"big\", red sofa";  // quoting
  rows[1].seed = 0xffffffffffffffffULL;                    // the full 64 bits
  rows[0].result.sightings = 9;
  rows[0].result.planning_ms = 1.0 / 3;  // not short in decimal
  rows[0].result.changed_plans = 2;
  rows[0].result.unseen_sightings = 7;
  rows[0].result.cdp_sightings = 4;
  rows[0].result.cdp_entropy_drop = 0.1 + 0.2;  // not short in decimal either
  rows[0].result.other_sightings = 5;
  rows[0].result.other_entropy_drop = -1.0 / 7;  // a switching belief's entropy may rise
  write_episodes_csv(dir / "episodes.csv", rows);
  const std::string text = read_text(dir / "episodes.csv");
  EXPECT_EQ(text.substr(0, text.find('\n')), kEpisodesCsvHeader);
  EXPECT_NE(text.find(",100,0,,0,0,0,0,0,0,0,0,0\n"), std::string::npos)
      << text;  // an unset identified_step is empty

  const auto back = read_episodes_csv(dir / "episodes.csv");
  expect_same_rows(rows, back);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].result.planning_ms, 1.0 / 3);  // exactly
  EXPECT_EQ(back[0].result.changed_plans, 2);
  EXPECT_EQ(back[0].result.cdp_entropy_drop, 0.1 + 0.2);
  EXPECT_EQ(back[0].result.other_entropy_drop, -1.0 / 7);
  EXPECT_EQ(back[1].result.identified_step, -1);
}

TEST(EpisodesCsv, ErrorsNameFileAndLine) {
  const TempDir tmp;
  const auto& dir = tmp.path();
  const auto expect_error = [&](const std::string& text, const std::string& part) {
    { std::ofstream(dir / "episodes.csv") << text; }
    try {
      read_episodes_csv(dir / "episodes.csv");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("episodes.csv"), std::string::npos) << e.what();
    }
  };
  const std::string h = std::string(kEpisodesCsvHeader) + "\n";
  expect_error("map,method\n", ":1: unexpected header");
  // A file written before the mechanism's columns: the header names what was expected.
  expect_error(
      "map,method,strategy,strategy_name,episode,seed,steps,caught,identified_step,sightings,"
      "plans,planning_ms\n",
      ":1: unexpected header 'map,method,strategy,strategy_name,episode,seed,steps,caught,"
      "identified_step,sightings,plans,planning_ms', expected " +
          std::string(kEpisodesCsvHeader));
  const std::string tail = ",0,0,0,0,0,0,0\n";  // changed_plans .. planning_ms
  expect_error(h + "m,cdp,0,s,0,1,10,1,,0,0" + tail + "m,cdp,0,s,1,1,10\n", ":3: 7 fields");
  expect_error(h + "m,cdp,0,s,0,1,10,1,,0,0,0,0,0,0,0\n", ":2: 16 fields, expected 18");
  expect_error(h + "m,cdp,x,s,0,1,10,1,,0,0" + tail, ":2: strategy 'x'");
  expect_error(h + "m,cdp,0,s,0,1,10,yes,,0,0" + tail, ":2: caught 'yes'");
  expect_error(h + "m,cdp,0,s,0,1,10,1,,0,0,0,0,0,x,0,0,0\n", ":2: cdp_entropy_drop 'x'");
  expect_error(h + "m,cdp,0,s,0,1,10,1,,0,0,0,0.5,0,0,0,0,0\n", ":2: unseen_sightings '0.5'");
  EXPECT_THROW(read_episodes_csv(dir / "missing.csv"), std::runtime_error);
}

TEST(EpisodesCsv, MergeJoinsShardsAndRejectsDuplicates) {
  const TempDir ta, tb, tc;
  const auto &a = ta.path(), &b = tb.path(), &c = tc.path();
  write_episodes_csv(a / "episodes.csv", {episode_row("m", "random", 1, 0, 50, true),
                                          episode_row("m", "cdp", 0, 0, 10, true)});
  write_episodes_csv(b / "episodes.csv", {episode_row("m", "cdp", 0, 1, 20, true)});
  write_episodes_csv(c / "episodes.csv",
                     {episode_row("m", "cdp", 0, 1, 30, true)});  // the same episode as in b

  const auto merged = merge_shards({a, b});
  ASSERT_EQ(merged.size(), 3u);
  EXPECT_EQ(merged[0].method, "cdp");  // sorted
  EXPECT_EQ(merged[0].episode, 0);
  EXPECT_EQ(merged[1].episode, 1);
  EXPECT_EQ(merged[2].method, "random");

  try {
    merge_shards({a, b, c});
    ADD_FAILURE() << "accepted a duplicate";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("map m, method cdp, strategy 0, episode 1"), std::string::npos) << m;
    EXPECT_NE(m.find((b / "episodes.csv").string()), std::string::npos) << m;
    EXPECT_NE(m.find((c / "episodes.csv").string()), std::string::npos) << m;
  }
  EXPECT_THROW(merge_shards({a, a}), std::runtime_error);  // one shard given twice
}

}  // namespace
}  // namespace cdp::report
