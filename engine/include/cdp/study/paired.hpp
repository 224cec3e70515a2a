#pragma once
// Paired comparison of seeker methods in the simulation study. Every method meets the same start
// for the same (map, hider strategy, episode) (see episode_seed in experiment.hpp), so a method is
// best compared with a baseline start by start: the difference "method minus baseline" in steps
// to catch removes the variation between starts that separate means would carry. Per map, this
// gives the mean difference with a stratified bootstrap confidence interval, and how many starts
// the method won, tied and lost, pooled over the map's strategies and per strategy.
//
// Steps are EpisodeResult::steps, so an escape counts as the step limit, as in summarize.
//
// Reproducibility: every interval is drawn from a fresh Rng(BootstrapOptions::seed), so a row's
// interval depends only on its own pairs and the options, not on which other maps, methods or
// strategies the report holds. The report's tables and files are cdp-sim's
// (engine/sim/report/paired.hpp).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "cdp/study/experiment.hpp"

namespace cdp {

struct Interval {
  double low = 0;
  double high = 0;
};

struct BootstrapOptions {
  int resamples = 10000;  // B; at least 1
  double level = 0.95;    // two-sided percentile interval; in (0, 1)
  std::uint64_t seed = 1;
};

// The percentile interval of `values` (B resampled means, in any order; sorted in place) at
// `level`: the values at ranks floor((1 - level) / 2 * B) and ceil((1 + level) / 2 * B) - 1 of the
// sorted list, 0-based and clamped to [0, B - 1]. With B = 10000 and level 0.95: ranks 250 and
// 9749, so 250 means lie below the interval and 250 above. Throws std::invalid_argument when
// `values` is empty or the level is outside (0, 1).
Interval percentile_interval(std::vector<double>& values, double level);

// The percentile bootstrap interval of the mean of the pooled values, resampled within each
// stratum: a resample draws, with replacement, as many values from every stratum as it holds, so
// every resample keeps the design's share of each stratum (here a stratum is one hider strategy).
// Empty strata are skipped. Throws std::invalid_argument when there is no value at all, or the
// options are out of range. A single value v gives {v, v}.
Interval stratified_bootstrap_mean_ci(const std::vector<std::vector<double>>& strata,
                                      const BootstrapOptions& o);

// One comparison of a method with a baseline on one map, pooled or for one strategy.
struct PairedDifference {
  std::string map, method, baseline;
  int strategy = -1;          // -1: pooled over all the map's strategies
  std::string strategy_name;  // empty when pooled
  int pairs = 0;
  double mean_method = 0, mean_baseline = 0;  // mean steps over the pairs
  // Mean of (method steps - baseline steps) over the pairs; negative: the method catches sooner.
  double mean_difference = 0;
  // Bootstrap interval of mean_difference; pooled: stratified by strategy. NaN at both ends
  // when a strategy has fewer than 2 pairs (one start resamples only to itself).
  Interval ci;
  double level = 0.95;                   // the interval's level, BootstrapOptions::level
  int faster = 0, same = 0, slower = 0;  // pairs where the method caught sooner / same step / later
};

// For every map in `rows` and every other method present on that map (the baselines, in name
// order): the pooled row, then one row per strategy that has pairs. A pair is a (map, strategy,
// episode) key present for both methods; unpaired rows are ignored, and a baseline with no pair
// at all gives no rows. A map without `method` gives no rows. Sorted by map, baseline, then
// strategy (-1 first). Throws std::invalid_argument when a (map, method, strategy, episode) key
// appears twice, since it could not say which row to pair (a merge of shards refuses such input
// too).
std::vector<PairedDifference> paired_differences(const std::vector<EpisodeRow>& rows,
                                                 const std::string& method,
                                                 const BootstrapOptions& o = {});

}  // namespace cdp
