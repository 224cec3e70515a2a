#include "step_stats.hpp"

#include <algorithm>
#include <cmath>

namespace cdp::server {

void StepStats::record(double latency_ms, bool overrun, int period_ms) {
  std::lock_guard lock(mutex_);
  ++steps_;
  if (overrun) ++overruns_;
  if (latency_ms > kLateShare * period_ms) ++late_;
  max_ = std::max(max_, latency_ms);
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
  std::int64_t late = 0;
  double max = 0;
  {
    std::lock_guard lock(mutex_);
    s = samples_;
    steps = steps_;
    overruns = overruns_;
    late = late_;
    max = max_;
  }
  std::sort(s.begin(), s.end());
  auto quantile = [&](double q) {
    if (s.empty()) return 0.0;
    const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(s.size()))) - 1;
    return s[std::min(i, s.size() - 1)];
  };
  return {{"steps", steps},
          {"overruns", overruns},
          {"late", late},
          {"p50_ms", quantile(0.50)},
          {"p90_ms", quantile(0.90)},
          {"p99_ms", quantile(0.99)},
          {"max_ms", max}};
}

void StepStats::clear() {
  std::lock_guard lock(mutex_);
  samples_.clear();
  next_ = 0;
  steps_ = 0;
  overruns_ = 0;
  late_ = 0;
  max_ = 0;
}

}  // namespace cdp::server
