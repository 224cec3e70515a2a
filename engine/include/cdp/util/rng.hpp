#pragma once
// The one source of randomness in the engine. Every random choice (start poses, the random
// seeker's targets, policy-bank rollouts) draws from an Rng that the caller seeds and passes in,
// so one seed replays one game exactly.

#include <cstdint>
#include <random>
#include <span>
#include <stdexcept>

namespace cdp {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // A uniform integer in [lo, hi]. std::uniform_int_distribution is implementation-defined, so
  // a seed would give different games on different standard libraries; this rejection sampler
  // over mt19937_64 (whose output the standard fixes) does not.
  std::int64_t uniform_int(std::int64_t lo, std::int64_t hi) {
    if (hi < lo) throw std::invalid_argument("Rng::uniform_int: empty range");
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
    if (span == 0) return static_cast<std::int64_t>(engine_());  // the full 64-bit range
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % span;
    std::uint64_t x = engine_();
    while (x >= limit) x = engine_();
    return lo + static_cast<std::int64_t>(x % span);
  }

  // A uniform double in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  template <typename T>
  const T& pick(std::span<const T> items) {
    if (items.empty()) throw std::invalid_argument("Rng::pick: no items");
    return items[static_cast<std::size_t>(
        uniform_int(0, static_cast<std::int64_t>(items.size()) - 1))];
  }

  // A fresh seed for a sub-generator, so that independent parts of one run stay independent.
  std::uint64_t split() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace cdp
