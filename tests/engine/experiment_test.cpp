// The study runner: seeds that make a paired comparison, shards and thread counts that change
// nothing, and the aggregation behind Fig. 5. The files are tests/sim/report/'s.

#include "cdp/study/experiment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "study_rows.hpp"
#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::episode_row;
using testing::expect_same_rows;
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
    maps_ = new std::vector<StudyMap>{{"room-a", tiny_env("room-a"), std::nullopt},
                                      {"room-b", tiny_env("room-b"), std::nullopt}};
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

// A map with its own step limit plays to it, whatever the design's: every game on room-b ends
// by step 6, while room-a's go on to the design's 30.
TEST_F(Experiment, AMapsOwnStepLimitOverridesTheDesigns) {
  std::vector<StudyMap> own = maps();
  own[1].step_limit = 6;
  const auto rows = run_work(own, make_work_list(own, {"random"}, 3, 5), options(2));
  int longest_a = 0;
  for (const auto& r : rows) {
    if (r.map == "room-b") {
      EXPECT_LE(r.result.steps, 6);
      if (!r.result.caught) {
        EXPECT_EQ(r.result.steps, 6);
      }
    } else {
      longest_a = std::max(longest_a, r.result.steps);
    }
  }
  EXPECT_GT(longest_a, 6);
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
      episode_row("m1", "cdp", 0, 0, 10, true, 4, 5, 10.0),
      episode_row("m1", "cdp", 0, 1, 20, true, -1, 3, 2.0),
      episode_row("m1", "cdp", 1, 0, 100, false, 8, 2, 4.0),
      episode_row("m1", "random", 0, 0, 40, true),
      episode_row("m1", "random", 1, 0, 100, false),
      episode_row("m0", "cdp", 0, 0, 7, true),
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

}  // namespace
}  // namespace cdp
