#include "step_stats.hpp"

#include <algorithm>
#include <cmath>

namespace cdp::server {

void StepStats::record(double latency_ms, bool overrun) {
  std::lock_guard lock(mutex_);
  ++steps_;
  if (overrun) ++overruns_;
  if (samples_.size() < capacity_) {
    samples_.push_back(latency_ms);
  } else {
    samples_[next_] = latency_ms;
    next_ = (next_ + 1) % capacity_;
  }
}

nlohmann::json StepStats::summary() const {
  std::vector<double> s;
  std::int64_t steps = 0;
  std::int64_t overruns = 0;
  {
    std::lock_guard lock(mutex_);
    s = samples_;
    steps = steps_;
    overruns = overruns_;
  }
  std::sort(s.begin(), s.end());
  auto quantile = [&](double q) {
    if (s.empty()) return 0.0;
    const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(s.size()))) - 1;
    return s[std::min(i, s.size() - 1)];
  };
  return {{"steps", steps},           {"overruns", overruns},
          {"p50_ms", quantile(0.50)}, {"p90_ms", quantile(0.90)},
          {"p99_ms", quantile(0.99)}, {"max_ms", s.empty() ? 0.0 : s.back()}};
}

void StepStats::clear() {
  std::lock_guard lock(mutex_);
  samples_.clear();
  next_ = 0;
  steps_ = 0;
  overruns_ = 0;
}

}  // namespace cdp::server
