// How the rooms' step latencies are summed up for GET /api/stats: nearest-rank quantiles over the
// samples kept, every step and overrun counted even once old samples make way for new ones, and
// clear() starting over.

#include "step_stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

namespace cdp::server {
namespace {

TEST(StepStats, EmptyIsAllZero) {
  const StepStats stats;
  const auto s = stats.summary();
  EXPECT_EQ(s.at("steps"), 0);
  EXPECT_EQ(s.at("overruns"), 0);
  for (const char* key : {"p50_ms", "p90_ms", "p99_ms", "max_ms"}) EXPECT_EQ(s.at(key), 0.0) << key;
}

TEST(StepStats, NearestRankQuantilesWhateverTheOrder) {
  std::vector<double> samples(100);
  std::iota(samples.begin(), samples.end(), 1.0);  // 1 .. 100 ms
  std::shuffle(samples.begin(), samples.end(), std::mt19937(7));
  StepStats stats;
  for (double ms : samples) stats.record(ms, ms > 95, 200);
  const auto s = stats.summary();
  EXPECT_EQ(s.at("steps"), 100);
  EXPECT_EQ(s.at("overruns"), 5);
  EXPECT_EQ(s.at("p50_ms"), 50.0);
  EXPECT_EQ(s.at("p90_ms"), 90.0);
  EXPECT_EQ(s.at("p99_ms"), 99.0);
  EXPECT_EQ(s.at("max_ms"), 100.0);
}

TEST(StepStats, OneSampleIsEveryQuantile) {
  StepStats stats;
  stats.record(3.5, false, 200);
  const auto s = stats.summary();
  for (const char* key : {"p50_ms", "p90_ms", "p99_ms", "max_ms"}) EXPECT_EQ(s.at(key), 3.5) << key;
}

// Once full, the oldest sample makes way for the newest; the counts go on over all steps.
TEST(StepStats, KeepsTheLatestSamplesAndCountsAllSteps) {
  StepStats stats(3);
  for (double ms : {100.0, 1.0, 2.0, 3.0, 50.0, 60.0}) stats.record(ms, ms == 100.0, 200);
  const auto s = stats.summary();
  EXPECT_EQ(s.at("steps"), 6);
  EXPECT_EQ(s.at("overruns"), 1);    // the overrun stays counted after its sample went
  EXPECT_EQ(s.at("max_ms"), 100.0);  // and so does the largest
  EXPECT_EQ(s.at("p50_ms"), 50.0);   // of 3, 50, 60
}

// Late is more than a tenth of the step's own period behind the schedule.
TEST(StepStats, CountsTheStepsLateByMoreThanATenthOfTheirPeriod) {
  StepStats stats;
  stats.record(5.0, false, 200);
  stats.record(20.0, false, 200);  // a tenth exactly: not late
  stats.record(20.5, false, 200);
  stats.record(20.5, false, 1000);  // a tenth of a second is 100 ms
  stats.record(300.0, true, 200);
  const auto s = stats.summary();
  EXPECT_EQ(s.at("steps"), 5);
  EXPECT_EQ(s.at("late"), 2);
  EXPECT_EQ(s.at("overruns"), 1);
}

TEST(StepStats, ClearStartsOver) {
  StepStats stats(2);
  for (int i = 0; i < 5; ++i) stats.record(10.0 + i, true, 200);
  stats.clear();
  EXPECT_EQ(stats.summary(), StepStats().summary());
  stats.record(1.0, false, 200);
  stats.record(2.0, false, 200);
  stats.record(3.0, false, 200);  // the ring starts again at its beginning: 1.0 goes first
  const auto s = stats.summary();
  EXPECT_EQ(s.at("steps"), 3);
  EXPECT_EQ(s.at("overruns"), 0);
  EXPECT_EQ(s.at("p50_ms"), 2.0);
  EXPECT_EQ(s.at("max_ms"), 3.0);
}

// Every room records from its own strand: no step is lost when they do so at once.
TEST(StepStats, RecordsFromManyThreadsAreAllCounted) {
  StepStats stats;
  std::vector<std::thread> rooms;
  for (int r = 0; r < 4; ++r) {
    rooms.emplace_back([&stats, r] {
      for (int i = 0; i < 1000; ++i) stats.record(r, i % 10 == 0, 200);
    });
  }
  for (auto& t : rooms) t.join();
  const auto s = stats.summary();
  EXPECT_EQ(s.at("steps"), 4000);
  EXPECT_EQ(s.at("overruns"), 400);
  EXPECT_EQ(s.at("max_ms"), 3.0);
}

}  // namespace
}  // namespace cdp::server
