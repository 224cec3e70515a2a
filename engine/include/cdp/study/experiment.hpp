#pragma once
// The paper's simulation study (IV.C-D, Fig. 5) as a batch: every map x seeker method x
// ground-truth hider strategy x episode, run over threads, optionally split into shards that
// run on different machines and are merged afterwards, then aggregated into the numbers of the
// study's table and of Fig. 5.
//
// Reproducibility is the point of the design:
// - An episode's seed comes from (base seed, map name, strategy index, episode number) only.
//   It does not depend on the method, so every method meets the same starts (a paired
//   comparison), nor on the episode's place in the work list, so any shard split and any thread
//   count give the same rows.
// - Rows come sorted (sort_rows), so a run, its shards merged, and any --jobs give the same rows
//   in the same order, equal except for the planning times (wall-clock).
//
// The study's files (episodes.csv, which merge reads back, the summary, Fig. 5, the paired
// comparison and the mechanism's table) are written by cdp-sim's report library
// (engine/sim/report/experiment.hpp).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cdp/study/episode.hpp"

namespace cdp {

// ---- Seeds ---------------------------------------------------------------------------------

// SplitMix64's output function (Steele, Lea and Flood 2014; the seeding function of
// xoshiro): a bijection on 64-bit words whose outputs pass BigCrush for consecutive inputs.
std::uint64_t splitmix64(std::uint64_t x);

// FNV-1a, 64-bit, over the bytes of `s`. Fixed by its definition, unlike std::hash, whose
// values differ between standard libraries and would change the seeds with the compiler.
std::uint64_t fnv1a64(std::string_view s);

// The seed of one episode. Promised: a pure function of its four arguments, the same on every
// platform and in every release that does not say otherwise (it fixes every published number),
// and independent of the seeker method and of sharding. Defined as
//   h = splitmix64(base); h = splitmix64(h ^ fnv1a64(map)); h = splitmix64(h ^ strategy);
//   h = splitmix64(h ^ episode)
// so that nearby inputs (episode 3 and 4) give unrelated seeds.
std::uint64_t episode_seed(std::uint64_t base_seed, std::string_view map, int strategy,
                           int episode);

// ---- The work list ---------------------------------------------------------------------------

// One map of a study: its name (the rows' `map` field, and part of every seed) and its
// environment, built once per process and shared read-only by every thread.
struct StudyMap {
  std::string name;
  std::shared_ptr<const Environment> env;
  // The map's own step limit, for a study that plays each map to its file's (a real floor's
  // start areas can be farther apart than the paper's 100 steps); unset: the design's.
  std::optional<int> step_limit;
};

// One episode to play.
struct WorkItem {
  std::size_t map = 0;  // index into the study's maps
  std::string method;
  int strategy = 0;  // the hider's ground-truth strategy, an index into the map's bank
  int episode = 0;   // 0 .. episodes-1
  std::uint64_t seed = 0;
};

// Which part of the work list one process runs: every `count`-th item, starting with item
// `index - 1` (1-based, as written on the command line: "2/4").
struct Shard {
  int index = 1;
  int count = 1;
};

// Parses "i/N". Throws std::invalid_argument naming the value unless it is two integers with
// 1 <= i <= N.
Shard parse_shard(std::string_view text);

// Parses a comma list of method names. Throws std::invalid_argument naming the bad value and
// the choices (seeker_methods()) for an unknown or repeated name, or an empty list.
std::vector<std::string> parse_methods(std::string_view text);

// The full work list, in this order: map (as given), method (as given), strategy, episode.
// Each map contributes one item per method, strategy of its bank and episode in [0, episodes).
// Every item's seed is episode_seed(base_seed, map name, strategy, episode).
std::vector<WorkItem> make_work_list(const std::vector<StudyMap>& maps,
                                     const std::vector<std::string>& methods, int episodes,
                                     std::uint64_t base_seed);

// The items of one shard: those whose position k in `all` has k % count == index - 1. The
// shards 1/N .. N/N together hold every item exactly once, and interleaving spreads every map
// and method over all of them, so shards take about equally long.
std::vector<WorkItem> select_shard(const std::vector<WorkItem>& all, const Shard& shard);

// ---- Running -----------------------------------------------------------------------------------

// One finished episode: what identifies it, and what happened.
struct EpisodeRow {
  std::string map;
  std::string method;
  int strategy = 0;
  std::string strategy_name;  // the strategy's hiding spot, for readers of the CSV
  int episode = 0;
  std::uint64_t seed = 0;
  EpisodeResult result;  // planning_ms is rounded to the microsecond
};

struct RunOptions {
  int jobs = 1;                           // threads; values below 1 count as 1
  EpisodeDesign design = study_design();  // starts over the whole map, the paper's hider
  SeekerConfig config;
};

// Called after every finished episode with (episodes done, episodes in all), never by two
// threads at once, so it may print without locking.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total)>;

// Plays every item over `options.jobs` threads (a shared atomic index into `items` is the work
// queue) and returns the rows sorted as sort_rows does. Promised: the rows do not depend on the
// thread count or on the items' order, except for planning_ms. The first exception from an
// episode stops the other threads after their current episode and is rethrown here.
std::vector<EpisodeRow> run_work(const std::vector<StudyMap>& maps,
                                 const std::vector<WorkItem>& items, const RunOptions& options,
                                 const ProgressCallback& progress = {});

// Calls play(k) for every k in [0, count) over `jobs` threads (a shared atomic index is the work
// queue), and progress after each. The first exception stops the other threads after their
// current call and is rethrown here. run_work and the sweep run on it.
void run_parallel(std::size_t count, int jobs, const std::function<void(std::size_t)>& play,
                  const ProgressCallback& progress = {});

// One item played: its row, planning time rounded to the microsecond.
EpisodeRow play_item(const std::vector<StudyMap>& maps, const WorkItem& item,
                     const SeekerConfig& config, const EpisodeDesign& design);

// Sorts by (map, method, strategy, episode), names compared as strings: the order of every
// study file, and one that merge can reproduce from the rows alone.
void sort_rows(std::vector<EpisodeRow>& rows);

// ---- Aggregation ---------------------------------------------------------------------------

// One bar of Fig. 5 and the numbers around it, over all strategies and episodes of a
// (map, method). Steps of an escape are the step limit, as in the paper's averages.
struct SummaryRow {
  std::string map;
  std::string method;
  int episodes = 0;
  double mean_steps = 0;
  double se_steps = 0;                         // sample standard deviation / sqrt(n); 0 when n < 2
  double catch_rate = 0;                       // caught / episodes
  std::optional<double> mean_identified_step;  // over the episodes where it is set; none if none
  double identified_rate = 0;                  // share of the episodes where it is set
  // Total planning time / total planning decisions: the cost of one plan. None when the
  // method never planned (the random seeker).
  std::optional<double> mean_planning_ms_per_plan;
};

// One cell of the per-strategy table: mean steps of a (map, strategy, method).
struct StrategySummaryRow {
  std::string map;
  int strategy = 0;
  std::string strategy_name;
  std::string method;
  int episodes = 0;
  double mean_steps = 0;
  double se_steps = 0;
};

// Mean and standard error of the mean (sample sd / sqrt(n), 0 when n < 2; mean 0 when empty).
struct MeanSe {
  double mean = 0;
  double se = 0;
};
MeanSe mean_and_se(const std::vector<double>& values);

// One row per (map, method) present in `rows`, sorted by map then method.
std::vector<SummaryRow> summarize(const std::vector<EpisodeRow>& rows);

// One row per (map, strategy, method) present in `rows`, sorted in that order.
std::vector<StrategySummaryRow> summarize_by_strategy(const std::vector<EpisodeRow>& rows);

}  // namespace cdp
