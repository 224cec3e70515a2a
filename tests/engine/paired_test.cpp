// The paired comparison of seeker methods: pairing by start on a sample worked out by hand, the
// percentile ranks, and the stratified bootstrap interval's behaviour (points, shifts, strata,
// seeds, coverage). The tables and JSON that report it are tests/sim/report/paired_test.cpp's.

#include "cdp/study/paired.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "cdp/util/rng.hpp"

namespace cdp {
namespace {

constexpr int kLimit = 40;  // the step limit of the hand-made sample: an escape's steps

EpisodeRow row(std::string map, std::string method, int strategy, int episode, int steps) {
  EpisodeRow r;
  r.map = std::move(map);
  r.method = std::move(method);
  r.strategy = strategy;
  r.strategy_name = strategy == 0 ? "east" : "south";
  r.episode = episode;
  r.seed = static_cast<std::uint64_t>(1000 * strategy + episode);
  r.result.steps = steps;
  r.result.caught = steps < kLimit;
  return r;
}

// Worked out by hand, on map "room" (cdp against distance):
//   strategy 0: cdp 10 20 30, distance 15 20 25 -> differences -5  0  +5
//   strategy 1: cdp 12 40  8, distance 40 40 10 -> differences -28 0  -2 (40: an escape)
// pooled: 6 pairs, mean cdp 20, mean distance 25, mean difference -5; 3 faster, 2 same, 1 slower.
// random played strategy 1 only, escaping every time: differences -28 0 -32, mean -20.
// "hall" has no cdp rows; "zoo" one pair. Unpaired rows would change every number above.
std::vector<EpisodeRow> sample() {
  std::vector<EpisodeRow> rows;
  const int cdp_steps[2][3] = {{10, 20, 30}, {12, 40, 8}};
  const int distance_steps[2][3] = {{15, 20, 25}, {40, 40, 10}};
  for (int k = 0; k < 2; ++k) {
    for (int e = 0; e < 3; ++e) {
      rows.push_back(row("room", "distance", k, e, distance_steps[k][e]));
      rows.push_back(row("room", "cdp", k, e, cdp_steps[k][e]));
      rows.push_back(row("hall", "distance", k, e, 5));
      rows.push_back(row("hall", "random", k, e, 9));
    }
    rows.push_back(row("room", "random", 1, k, kLimit));
  }
  rows.push_back(row("room", "random", 1, 2, kLimit));
  rows.push_back(row("room", "cdp", 0, 3, 1));       // unpaired: distance has no episode 3
  rows.push_back(row("room", "distance", 1, 5, 1));  // unpaired: cdp has no episode 5
  rows.push_back(row("room", "random", 0, 7, 1));    // unpaired
  rows.push_back(row("zoo", "distance", 0, 0, 7));
  rows.push_back(row("zoo", "cdp", 0, 0, 9));
  std::reverse(rows.begin(), rows.end());  // the output's order must not come from the input's
  return rows;
}

BootstrapOptions quick(std::uint64_t seed = 1, int resamples = 2000) {
  BootstrapOptions o;
  o.resamples = resamples;
  o.seed = seed;
  return o;
}

double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// Approximately normal (Irwin-Hall: the sum of 12 uniforms, minus 6), mean `mu`, sd `sd`.
std::vector<double> normalish(Rng& rng, int n, double mu, double sd) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) {
    double s = -6;
    for (int j = 0; j < 12; ++j) s += rng.uniform01();
    v.push_back(mu + sd * s);
  }
  return v;
}

// ---- Pairing -----------------------------------------------------------------------------------

TEST(PairedDifferences, HandMadeSampleGivesTheNumbersWorkedOutByHand) {
  const auto d = paired_differences(sample(), "cdp", quick());
  ASSERT_EQ(d.size(), 7u);  // room: distance pooled, 0, 1; random pooled, 1. zoo: pooled, 0.

  const auto expect = [&](std::size_t i, const char* map, const char* baseline, int strategy,
                          int pairs, double mm, double mb, double diff, int f, int s, int sl) {
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_EQ(d[i].map, map);
    EXPECT_EQ(d[i].method, "cdp");
    EXPECT_EQ(d[i].baseline, baseline);
    EXPECT_EQ(d[i].strategy, strategy);
    EXPECT_EQ(d[i].strategy_name, strategy == -1 ? "" : strategy == 0 ? "east" : "south");
    EXPECT_EQ(d[i].pairs, pairs);
    EXPECT_DOUBLE_EQ(d[i].mean_method, mm);
    EXPECT_DOUBLE_EQ(d[i].mean_baseline, mb);
    EXPECT_DOUBLE_EQ(d[i].mean_difference, diff);
    EXPECT_EQ(d[i].faster, f);
    EXPECT_EQ(d[i].same, s);
    EXPECT_EQ(d[i].slower, sl);
    if (pairs > 1) {
      EXPECT_LE(d[i].ci.low, d[i].mean_difference);
      EXPECT_GE(d[i].ci.high, d[i].mean_difference);
    }
  };
  expect(0, "room", "distance", -1, 6, 20, 25, -5, 3, 2, 1);
  expect(1, "room", "distance", 0, 3, 20, 20, 0, 1, 1, 1);
  expect(2, "room", "distance", 1, 3, 20, 30, -10, 2, 1, 0);
  expect(3, "room", "random", -1, 3, 20, 40, -20, 2, 1, 0);
  expect(4, "room", "random", 1, 3, 20, 40, -20, 2, 1, 0);
  expect(5, "zoo", "distance", -1, 1, 9, 7, 2, 0, 0, 1);
  expect(6, "zoo", "distance", 0, 1, 9, 7, 2, 0, 0, 1);
  // One pair: it resamples only to itself, so there is no interval to give (NaN), not a point
  // that would read as certain.
  EXPECT_TRUE(std::isnan(d[5].ci.low));
  EXPECT_TRUE(std::isnan(d[5].ci.high));
  EXPECT_TRUE(std::isnan(d[6].ci.low));
}

TEST(PairedDifferences, PooledIntervalIsStratifiedByStrategy) {
  const BootstrapOptions o = quick(7);
  const auto d = paired_differences(sample(), "cdp", o);
  const Interval pooled = stratified_bootstrap_mean_ci({{-5, 0, 5}, {-28, 0, -2}}, o);
  EXPECT_DOUBLE_EQ(d[0].ci.low, pooled.low);
  EXPECT_DOUBLE_EQ(d[0].ci.high, pooled.high);
  const Interval east = stratified_bootstrap_mean_ci({{-5, 0, 5}}, o);
  EXPECT_DOUBLE_EQ(d[1].ci.low, east.low);
  EXPECT_DOUBLE_EQ(d[1].ci.high, east.high);
  EXPECT_DOUBLE_EQ(d[0].level, 0.95);
}

TEST(PairedDifferences, UnpairedRowsAreIgnored) {
  // Without the unpaired rows, every number is the same.
  auto rows = sample();
  const auto with = paired_differences(rows, "cdp", quick());
  std::erase_if(rows, [](const EpisodeRow& r) { return r.result.steps == 1; });
  const auto without = paired_differences(rows, "cdp", quick());
  ASSERT_EQ(with.size(), without.size());
  for (std::size_t i = 0; i < with.size(); ++i) {
    EXPECT_EQ(with[i].pairs, without[i].pairs);
    EXPECT_DOUBLE_EQ(with[i].mean_difference, without[i].mean_difference);
    EXPECT_EQ(std::isnan(with[i].ci.low), std::isnan(without[i].ci.low));
    if (!std::isnan(with[i].ci.low)) {
      EXPECT_DOUBLE_EQ(with[i].ci.low, without[i].ci.low);
      EXPECT_DOUBLE_EQ(with[i].ci.high, without[i].ci.high);
    }
  }
  // A baseline that shares no start with the method gives no rows.
  const std::vector<EpisodeRow> apart{row("m", "cdp", 0, 0, 3), row("m", "random", 0, 1, 4)};
  EXPECT_TRUE(paired_differences(apart, "cdp").empty());
}

TEST(PairedDifferences, MapsWithoutTheMethodAndOtherMethodsAsTheSubject) {
  EXPECT_TRUE(paired_differences({}, "cdp").empty());
  // From distance's side on "hall", random is its only baseline; cdp is no baseline there.
  const auto d = paired_differences(sample(), "distance", quick());
  std::vector<std::string> keys;
  for (const auto& r : d)
    keys.push_back(r.map + "/" + r.baseline + "/" + std::to_string(r.strategy));
  const std::vector<std::string> expected{
      "hall/random/-1", "hall/random/0",  "hall/random/1", "room/cdp/-1", "room/cdp/0",
      "room/cdp/1",     "room/random/-1", "room/random/1", "zoo/cdp/-1",  "zoo/cdp/0"};
  EXPECT_EQ(keys, expected);
  EXPECT_DOUBLE_EQ(d[0].mean_difference, 5 - 9);
  EXPECT_EQ(d[0].faster, 6);
  EXPECT_DOUBLE_EQ(d[3].mean_difference, 5);  // the mirror of cdp - distance
}

TEST(PairedDifferences, RefusesARepeatedStart) {
  auto rows = sample();
  rows.push_back(row("room", "cdp", 0, 1, 11));
  EXPECT_THROW(paired_differences(rows, "cdp"), std::invalid_argument);
}

// ---- The bootstrap -----------------------------------------------------------------------------

TEST(PercentileInterval, TakesTheDocumentedRanks) {
  std::vector<double> v(100);
  std::iota(v.begin(), v.end(), 0.0);
  std::reverse(v.begin(), v.end());  // any order
  // 90%: ranks floor(0.05 * 100) = 5 and ceil(0.95 * 100) - 1 = 94, despite the rounding of
  // (1 - 0.9) / 2 * 100 to just under 5.
  const Interval i90 = percentile_interval(v, 0.9);
  EXPECT_EQ(i90.low, 5);
  EXPECT_EQ(i90.high, 94);
  std::vector<double> w(10000);
  std::iota(w.begin(), w.end(), 0.0);
  const Interval i95 = percentile_interval(w, 0.95);
  EXPECT_EQ(i95.low, 250);
  EXPECT_EQ(i95.high, 9749);
  std::vector<double> one{3.5};
  EXPECT_EQ(percentile_interval(one, 0.95).low, 3.5);
  EXPECT_EQ(percentile_interval(one, 0.95).high, 3.5);
}

TEST(StratifiedBootstrap, ContainsTheMeanAndShrinksAsTheSampleGrows) {
  Rng rng(11);
  const auto small = normalish(rng, 20, 3, 2);
  const auto large = normalish(rng, 2000, 3, 2);
  const Interval a = stratified_bootstrap_mean_ci({small}, quick());
  const Interval b = stratified_bootstrap_mean_ci({large}, quick());
  EXPECT_LT(a.low, mean(small));
  EXPECT_GT(a.high, mean(small));
  EXPECT_LT(b.low, mean(large));
  EXPECT_GT(b.high, mean(large));
  // The width goes as 1 / sqrt(n): 10 times narrower for 100 times the values.
  const double ratio = (a.high - a.low) / (b.high - b.low);
  EXPECT_GT(ratio, 6);
  EXPECT_LT(ratio, 15);
}

TEST(StratifiedBootstrap, IdenticalValuesGiveAPoint) {
  const Interval i = stratified_bootstrap_mean_ci({std::vector<double>(50, -4.25)}, quick());
  EXPECT_EQ(i.low, -4.25);
  EXPECT_EQ(i.high, -4.25);
  const Interval single = stratified_bootstrap_mean_ci({{}, {7.0}, {}}, quick());
  EXPECT_EQ(single.low, 7.0);
  EXPECT_EQ(single.high, 7.0);
}

TEST(StratifiedBootstrap, AShiftOfEveryValueShiftsTheInterval) {
  Rng rng(5);
  std::vector<std::vector<double>> strata{normalish(rng, 30, 0, 3), normalish(rng, 30, 10, 1)};
  const Interval before = stratified_bootstrap_mean_ci(strata, quick(3));
  for (auto& s : strata) {
    for (double& v : s) v += 7.5;
  }
  const Interval after = stratified_bootstrap_mean_ci(strata, quick(3));
  EXPECT_NEAR(after.low, before.low + 7.5, 1e-9);
  EXPECT_NEAR(after.high, before.high + 7.5, 1e-9);
  EXPECT_GT(before.high - before.low, 0.5);  // a real interval, not a point that shifts trivially
}

TEST(StratifiedBootstrap, ConstantStrataGiveAPointWhereAPooledResampleWouldNot) {
  // Each resample keeps 10 threes, 10 tens and 20 minus-fours, so its mean never moves.
  std::vector<std::vector<double>> strata{
      std::vector<double>(10, 3.0), std::vector<double>(10, 10.0), std::vector<double>(20, -4.0)};
  const Interval stratified = stratified_bootstrap_mean_ci(strata, quick());
  EXPECT_EQ(stratified.low, stratified.high);
  EXPECT_DOUBLE_EQ(stratified.low, (30.0 + 100.0 - 80.0) / 40);
  // The same 40 values as one stratum: the mix varies between resamples.
  std::vector<double> pooled;
  for (const auto& s : strata) pooled.insert(pooled.end(), s.begin(), s.end());
  const Interval unstratified = stratified_bootstrap_mean_ci({pooled}, quick());
  EXPECT_GT(unstratified.high - unstratified.low, 1.0);
  EXPECT_LT(unstratified.low, mean(pooled));
  EXPECT_GT(unstratified.high, mean(pooled));
}

TEST(StratifiedBootstrap, TheSeedFixesTheInterval) {
  Rng rng(9);
  const std::vector<std::vector<double>> strata{normalish(rng, 60, 1, 2)};
  const Interval a = stratified_bootstrap_mean_ci(strata, quick(42));
  const Interval b = stratified_bootstrap_mean_ci(strata, quick(42));
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  const Interval c = stratified_bootstrap_mean_ci(strata, quick(43));
  EXPECT_TRUE(a.low != c.low || a.high != c.high);
  // Only Monte Carlo noise: a few percent of the width.
  const double width = a.high - a.low;
  EXPECT_NEAR(c.low, a.low, 0.1 * width);
  EXPECT_NEAR(c.high, a.high, 0.1 * width);
}

TEST(StratifiedBootstrap, A95PercentIntervalCoversTheTrueMeanAbout95PercentOfTheTime) {
  Rng rng(2024);
  const double mu = 3;
  int covered = 0;
  constexpr int kRepetitions = 200;
  for (int k = 0; k < kRepetitions; ++k) {
    const auto sample = normalish(rng, 40, mu, 2);
    const Interval i = stratified_bootstrap_mean_ci({sample}, quick(rng.split(), 500));
    covered += (i.low <= mu && mu <= i.high) ? 1 : 0;
  }
  // Binomial(200, 0.95) has sd 3.1; the percentile interval runs a little short at n = 40.
  EXPECT_GE(covered, 180);
  EXPECT_LE(covered, 198);
}

TEST(StratifiedBootstrap, RefusesEmptyInputAndBadOptions) {
  EXPECT_THROW(stratified_bootstrap_mean_ci({}, quick()), std::invalid_argument);
  EXPECT_THROW(stratified_bootstrap_mean_ci({{}, {}}, quick()), std::invalid_argument);
  EXPECT_THROW(stratified_bootstrap_mean_ci({{1.0, 2.0}}, quick(1, 0)), std::invalid_argument);
  BootstrapOptions level;
  level.level = 1;
  EXPECT_THROW(stratified_bootstrap_mean_ci({{1.0, 2.0}}, level), std::invalid_argument);
  EXPECT_THROW(paired_differences(sample(), "cdp", level), std::invalid_argument);
  std::vector<double> none;
  EXPECT_THROW(percentile_interval(none, 0.95), std::invalid_argument);
}

}  // namespace
}  // namespace cdp
