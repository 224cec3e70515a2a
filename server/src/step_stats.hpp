#pragma once
// How promptly the rooms step: for every timed step, the time from the step's deadline (the end of
// its period) to its broadcast (after the session log's commit), and whether the seeker's
// decision overran the period. Shared by all rooms; thread-safe. GET /api/stats shows it, and the
// load generator (cdp-server-load) reads it.

#include <cstdint>
#include <mutex>
#include <nlohmann/json.hpp>
#include <vector>

namespace cdp::server {

class StepStats {
 public:
  // Keeps the latest `capacity` samples.
  explicit StepStats(std::size_t capacity = 1 << 20) : capacity_(capacity) {}

  void record(double latency_ms, bool overrun);

  // {"steps", "overruns", "p50_ms", "p90_ms", "p99_ms", "max_ms"} over the samples kept.
  nlohmann::json summary() const;
  void clear();

 private:
  mutable std::mutex mutex_;
  std::size_t capacity_;
  std::vector<double> samples_;  // a ring once full
  std::size_t next_ = 0;
  std::int64_t steps_ = 0;
  std::int64_t overruns_ = 0;
};

}  // namespace cdp::server
