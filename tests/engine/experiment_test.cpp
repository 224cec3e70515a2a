// The study runner: seeds that make a paired comparison, shards and thread counts that change
// nothing, the aggregation behind Fig. 5, and the files (CSV round-trip, merge, outputs).

#include "cdp/study/experiment.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::tiny_map_yaml;
using testing::TinySpot;

// A small room with two tables, three hiding spots; `name` replaces the helper's "tiny".
std::shared_ptr<const Environment> tiny_env(const std::string& name) {
  std::string yaml = tiny_map_yaml(
      {
          "........",
          ".T....B.",
          "........",
          "...TT...",
          "........",
      },
      {{"north-west", 0, 0}, {"east", 2, 7}, {"south", 4, 3}});
  yaml.replace(yaml.find("name: tiny"), 10, "name: " + name);
  PolicyBankConfig bank;
  bank.rollouts_per_strategy = 40;  // enough for a belief, and quick
  return Environment::build(parse_map(yaml, name + ".yaml"), bank);
}

// Two maps, built once for the whole file.
class Experiment : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    maps_ =
        new std::vector<StudyMap>{{"room-a", tiny_env("room-a")}, {"room-b", tiny_env("room-b")}};
  }
  static void TearDownTestSuite() { delete maps_; }
  static const std::vector<StudyMap>& maps() { return *maps_; }
  static RunOptions options(int jobs) {
    RunOptions o;
    o.jobs = jobs;
    // Short games, some ending in escapes, which the rows must carry too; the study's starts,
    // with a distance that the small room allows.
    o.design = study_design(30);
    o.design.start.min_distance = 4;
    return o;
  }
  static std::vector<StudyMap>* maps_;
};
std::vector<StudyMap>* Experiment::maps_ = nullptr;

const std::vector<std::string> kMethods{"cdp", "distance", "random"};

// Rows equal in everything but the planning time, which is wall-clock.
void expect_same_rows(const std::vector<EpisodeRow>& a, const std::vector<EpisodeRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_EQ(a[i].map, b[i].map);
    EXPECT_EQ(a[i].method, b[i].method);
    EXPECT_EQ(a[i].strategy, b[i].strategy);
    EXPECT_EQ(a[i].strategy_name, b[i].strategy_name);
    EXPECT_EQ(a[i].episode, b[i].episode);
    EXPECT_EQ(a[i].seed, b[i].seed);
    EXPECT_EQ(a[i].result.steps, b[i].result.steps);
    EXPECT_EQ(a[i].result.caught, b[i].result.caught);
    EXPECT_EQ(a[i].result.identified_step, b[i].result.identified_step);
    EXPECT_EQ(a[i].result.sightings, b[i].result.sightings);
    EXPECT_EQ(a[i].result.plans, b[i].result.plans);
    EXPECT_EQ(a[i].result.changed_plans, b[i].result.changed_plans);
    EXPECT_EQ(a[i].result.unseen_sightings, b[i].result.unseen_sightings);
    EXPECT_EQ(a[i].result.cdp_sightings, b[i].result.cdp_sightings);
    EXPECT_EQ(a[i].result.cdp_entropy_drop, b[i].result.cdp_entropy_drop);  // deterministic
    EXPECT_EQ(a[i].result.other_sightings, b[i].result.other_sightings);
    EXPECT_EQ(a[i].result.other_entropy_drop, b[i].result.other_entropy_drop);
  }
}

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("cdp-experiment-test-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

EpisodeRow row(std::string map, std::string method, int strategy, int episode, int steps,
               bool caught, int identified = -1, int plans = 0, double ms = 0) {
  EpisodeRow r;
  r.map = std::move(map);
  r.method = std::move(method);
  r.strategy = strategy;
  r.strategy_name = "spot" + std::to_string(strategy);
  r.episode = episode;
  r.seed = episode_seed(1, r.map, strategy, episode);
  r.result.steps = steps;
  r.result.caught = caught;
  r.result.identified_step = identified;
  r.result.plans = plans;
  r.result.planning_ms = ms;
  return r;
}

// ---- Seeds -------------------------------------------------------------------------------------

TEST(ExperimentSeeds, MixingFunctionsMatchTheirPublishedDefinitions) {
  // The first output of SplitMix64 from state 0, and FNV-1a's offset basis and its value for "a".
  EXPECT_EQ(splitmix64(0), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
}

TEST(ExperimentSeeds, EveryFieldMattersAndNothingElse) {
  const std::uint64_t s = episode_seed(1, "crossroad", 2, 7);
  EXPECT_EQ(s, episode_seed(1, "crossroad", 2, 7));
  EXPECT_NE(s, episode_seed(2, "crossroad", 2, 7));
  EXPECT_NE(s, episode_seed(1, "crossroads", 2, 7));
  EXPECT_NE(s, episode_seed(1, "crossroad", 3, 7));
  EXPECT_NE(s, episode_seed(1, "crossroad", 2, 8));
  // Swapped fields are different episodes.
  EXPECT_NE(episode_seed(1, "m", 2, 3), episode_seed(1, "m", 3, 2));
  // Distinct over a grid of nearby inputs.
  std::set<std::uint64_t> seen;
  for (int k = 0; k < 8; ++k) {
    for (int e = 0; e < 50; ++e) seen.insert(episode_seed(1, "m", k, e));
  }
  EXPECT_EQ(seen.size(), 400u);
}

TEST_F(Experiment, SeedsDoNotDependOnMethodOrPlaceInTheList) {
  const auto all = make_work_list(maps(), kMethods, 3, 5);
  ASSERT_EQ(all.size(), 2u * 3 * 3 * 3);  // maps x methods x strategies x episodes
  for (const auto& it : all) {
    EXPECT_EQ(it.seed, episode_seed(5, maps()[it.map].name, it.strategy, it.episode));
  }
  // Every method meets the same starts.
  std::map<std::tuple<std::size_t, int, int>, std::set<std::uint64_t>> by_key;
  for (const auto& it : all) by_key[{it.map, it.strategy, it.episode}].insert(it.seed);
  for (const auto& [key, seeds] : by_key) EXPECT_EQ(seeds.size(), 1u);
  // Another list (one method, maps reversed) gives the same seed for the same episode.
  const std::vector<StudyMap> reversed{maps()[1], maps()[0]};
  for (const auto& it : make_work_list(reversed, {"random"}, 3, 5)) {
    EXPECT_EQ(it.seed, episode_seed(5, reversed[it.map].name, it.strategy, it.episode));
  }
  // Shards keep their items' seeds.
  for (const auto& it : select_shard(all, {2, 3})) {
    EXPECT_EQ(it.seed, episode_seed(5, maps()[it.map].name, it.strategy, it.episode));
  }
}

// ---- Parsing -----------------------------------------------------------------------------------

TEST(ExperimentParse, Shards) {
  const Shard s = parse_shard("2/4");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(parse_shard("1/1").count, 1);
  for (const char* bad : {"0/3", "4/3", "1/0", "-1/3", "3", "a/b", "1/3x", "", "/"}) {
    SCOPED_TRACE(bad);
    try {
      parse_shard(bad);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + std::string(bad) + "'"), std::string::npos)
          << e.what();
    }
  }
}

TEST(ExperimentParse, Methods) {
  EXPECT_EQ(parse_methods("cdp,distance,random"), kMethods);
  EXPECT_EQ(parse_methods("random, cdp"), (std::vector<std::string>{"random", "cdp"}));
  try {
    parse_methods("cdp,greedy");
    ADD_FAILURE() << "accepted greedy";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'greedy'"), std::string::npos) << m;
    EXPECT_NE(m.find("cdp, distance, random, cdp-watch"), std::string::npos) << m;
  }
  EXPECT_THROW(parse_methods("cdp,cdp"), std::invalid_argument);
  EXPECT_THROW(parse_methods(""), std::invalid_argument);
  EXPECT_THROW(parse_methods("cdp,"), std::invalid_argument);
}

// ---- Running -----------------------------------------------------------------------------------

TEST_F(Experiment, ShardsTogetherAreTheWholeRunRowForRow) {
  const auto all = make_work_list(maps(), kMethods, 2, 1);
  const auto whole = run_work(maps(), all, options(1));
  std::vector<EpisodeRow> parts;
  std::size_t items = 0;
  for (int i = 1; i <= 3; ++i) {
    const auto shard = select_shard(all, {i, 3});
    items += shard.size();
    for (auto& r : run_work(maps(), shard, options(1))) parts.push_back(std::move(r));
  }
  EXPECT_EQ(items, all.size());
  sort_rows(parts);
  expect_same_rows(whole, parts);
  // The runs did play: some catches, and every method planned or not as it should.
  int caught = 0;
  for (const auto& r : whole) {
    caught += r.result.caught;
    EXPECT_LE(r.result.steps, 30);
    if (!r.result.caught) {
      EXPECT_EQ(r.result.steps, 30);  // an escape lasts the whole game
    }
    if (r.method == "random") {
      EXPECT_EQ(r.result.plans, 0);
    }
  }
  EXPECT_GT(caught, 0);
}

TEST_F(Experiment, ThreadCountChangesNothing) {
  const auto all = make_work_list(maps(), kMethods, 2, 7);
  std::size_t calls = 0, last_done = 0;
  const auto one = run_work(maps(), all, options(1));
  const auto two = run_work(maps(), all, options(2), [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_EQ(done, last_done + 1);  // serialised, one call per episode
    EXPECT_EQ(total, all.size());
    last_done = done;
  });
  expect_same_rows(one, two);
  EXPECT_EQ(calls, all.size());
  // Sorted by map, method, strategy, episode.
  auto sorted = two;
  sort_rows(sorted);
  expect_same_rows(two, sorted);
}

TEST_F(Experiment, AnEpisodeErrorIsRethrown) {
  auto items = make_work_list(maps(), {"random"}, 1, 1);
  items[1].method = "no-such-method";  // make_seeker throws for it
  EXPECT_THROW(run_work(maps(), items, options(2)), std::invalid_argument);
}

// ---- Aggregation ---------------------------------------------------------------------------

TEST(ExperimentSummary, MeanAndStandardError) {
  const MeanSe a = mean_and_se({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_DOUBLE_EQ(a.mean, 5);
  // Sample variance 32/7.
  EXPECT_NEAR(a.se, std::sqrt(32.0 / 7) / std::sqrt(8.0), 1e-12);
  EXPECT_EQ(mean_and_se({3}).se, 0);
  EXPECT_EQ(mean_and_se({3}).mean, 3);
  EXPECT_EQ(mean_and_se({}).mean, 0);
}

TEST(ExperimentSummary, HandMadeRows) {
  const std::vector<EpisodeRow> rows{
      row("m1", "cdp", 0, 0, 10, true, 4, 5, 10.0),  row("m1", "cdp", 0, 1, 20, true, -1, 3, 2.0),
      row("m1", "cdp", 1, 0, 100, false, 8, 2, 4.0), row("m1", "random", 0, 0, 40, true),
      row("m1", "random", 1, 0, 100, false),         row("m0", "cdp", 0, 0, 7, true),
  };
  const auto s = summarize(rows);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].map, "m0");  // sorted by map, then method
  EXPECT_EQ(s[1].map, "m1");
  EXPECT_EQ(s[1].method, "cdp");
  EXPECT_EQ(s[2].method, "random");

  const SummaryRow& c = s[1];
  EXPECT_EQ(c.episodes, 3);
  EXPECT_DOUBLE_EQ(c.mean_steps, 130.0 / 3);
  EXPECT_NEAR(c.se_steps, mean_and_se({10, 20, 100}).se, 1e-12);
  EXPECT_DOUBLE_EQ(c.catch_rate, 2.0 / 3);
  ASSERT_TRUE(c.mean_identified_step);
  EXPECT_DOUBLE_EQ(*c.mean_identified_step, 6);  // over the two episodes where it is set
  EXPECT_DOUBLE_EQ(c.identified_rate, 2.0 / 3);
  ASSERT_TRUE(c.mean_planning_ms_per_plan);
  EXPECT_DOUBLE_EQ(*c.mean_planning_ms_per_plan, 16.0 / 10);  // total ms / total plans

  const SummaryRow& r = s[2];
  EXPECT_DOUBLE_EQ(r.mean_steps, 70);
  EXPECT_DOUBLE_EQ(r.catch_rate, 0.5);
  EXPECT_FALSE(r.mean_identified_step);
  EXPECT_EQ(r.identified_rate, 0);
  EXPECT_FALSE(r.mean_planning_ms_per_plan);

  EXPECT_EQ(s[0].se_steps, 0);  // one episode

  const auto k = summarize_by_strategy(rows);
  ASSERT_EQ(k.size(), 5u);  // m0/0/cdp, m1/0/cdp, m1/0/random, m1/1/cdp, m1/1/random
  EXPECT_EQ(k[1].map, "m1");
  EXPECT_EQ(k[1].strategy, 0);
  EXPECT_EQ(k[1].method, "cdp");
  EXPECT_DOUBLE_EQ(k[1].mean_steps, 15);
  EXPECT_EQ(k[1].episodes, 2);
  EXPECT_EQ(k[2].method, "random");
  EXPECT_EQ(k[3].strategy, 1);
}

// ---- Files -----------------------------------------------------------------------------------

TEST(ExperimentFiles, CsvRoundTrip) {
  const auto dir = fresh_dir("csv");
  std::vector<EpisodeRow> rows{row("m1", "cdp", 0, 0, 10, true, 4, 5, 12.345),
                               row("m1", "random", 1, 3, 100, false, -1, 0, 0)};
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
  std::filesystem::remove_all(dir);
}

TEST(ExperimentFiles, CsvErrorsNameFileAndLine) {
  const auto dir = fresh_dir("csv-bad");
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
  std::filesystem::remove_all(dir);
}

TEST(ExperimentFiles, MergeJoinsShardsAndRejectsDuplicates) {
  const auto a = fresh_dir("merge-a"), b = fresh_dir("merge-b"), c = fresh_dir("merge-c");
  write_episodes_csv(a / "episodes.csv",
                     {row("m", "random", 1, 0, 50, true), row("m", "cdp", 0, 0, 10, true)});
  write_episodes_csv(b / "episodes.csv", {row("m", "cdp", 0, 1, 20, true)});
  write_episodes_csv(c / "episodes.csv",
                     {row("m", "cdp", 0, 1, 30, true)});  // the same episode as in b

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
  for (const auto& d : {a, b, c}) std::filesystem::remove_all(d);
}

TEST(ExperimentFiles, OutputsWithoutGnuplot) {
  const auto dir = fresh_dir("outputs");
  const std::vector<EpisodeRow> rows{row("m1", "random", 0, 0, 100, false),
                                     row("m1", "cdp", 0, 0, 10, true, 3, 2, 1.5),
                                     row("m0", "cdp", 0, 0, 7, true)};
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
  std::filesystem::remove_all(dir);
}

TEST(ExperimentFiles, FigureWithGnuplot) {
  if (std::system("gnuplot --version >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "gnuplot is not installed";
  const auto dir = fresh_dir("figure");
  const OutputReport rep =
      write_outputs(dir,
                    {row("m", "cdp", 0, 0, 10, true), row("m", "cdp", 0, 1, 14, true),
                     row("m", "random", 0, 0, 60, true)},
                    100);
  EXPECT_TRUE(rep.figure_drawn) << rep.figure_warning;
  EXPECT_TRUE(std::filesystem::exists(dir / "fig5.png"));
  EXPECT_GT(std::filesystem::file_size(dir / "fig5.png"), 1000u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cdp
