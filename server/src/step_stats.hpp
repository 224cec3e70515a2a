#pragma once
// How promptly the rooms step: for every timed step, the time from the step's deadline on the
// room's schedule (room.hpp: the session's start plus a period per step) to its broadcast (after
// the session log's commit), whether the seeker's decision overran the period, and whether the
// step was late by more than a tenth of its period. Measured against the schedule, a server that
// falls behind shows it in every later step, rather than in none. Shared by all rooms; thread-safe.
// GET /api/stats shows it, and the load generator (cdp-server-load) reads it.

#include <cstdint>
#include <mutex>
#include <nlohmann/json.hpp>
#include <vector>

namespace cdp::server {

class StepStats {
 public:
  // Keeps the latest `capacity` samples.
  explicit StepStats(std::size_t capacity = 1 << 20) : capacity_(capacity) {}

  // A step late by more than this share of its period counts as late.
  static constexpr double kLateShare = 0.1;

  void record(double latency_ms, bool overrun, int period_ms);

  // {"steps", "overruns", "late", "p50_ms", "p90_ms", "p99_ms", "max_ms"}: the counts and the
  // largest over every step recorded, the quantiles over the samples kept.
  nlohmann::json summary() const;
  void clear();

 private:
  mutable std::mutex mutex_;
  std::size_t capacity_;
  std::vector<double> samples_;  // a ring once full
  std::size_t next_ = 0;
  std::int64_t steps_ = 0;
  std::int64_t overruns_ = 0;
  std::int64_t late_ = 0;
  double max_ = 0;
};

}  // namespace cdp::server
