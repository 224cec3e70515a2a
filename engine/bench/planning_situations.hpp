#pragma once
// What the planning benchmarks time a decision in (cdp-bench, cdp-debugger-bench): situations in
// which the seeker sees the hider, the only ones in which it plans, drawn from a fixed seed, with
// a random belief kept away from zero.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "cdp/inference/environment.hpp"
#include "cdp/util/rng.hpp"

namespace cdp::bench {

struct Situation {
  Pose seeker;
  Pose hider;
  Eigen::VectorXd belief;
};

inline std::vector<Situation> planning_situations(const Environment& env, int count,
                                                  std::uint64_t seed) {
  const World& w = *env.world;
  Rng rng(seed);
  std::vector<Situation> out;
  while (static_cast<int>(out.size()) < count) {
    const auto pose = [&] {
      return Pose{w.cell_of(static_cast<int>(rng.uniform_int(0, w.node_count() - 1))),
                  static_cast<Heading>(rng.uniform_int(0, kHeadingCount - 1))};
    };
    const Pose s = pose(), h = pose();
    if (s.cell == h.cell || !w.sees(s, h.cell)) continue;
    Eigen::VectorXd b(env.bank->size());
    for (int i = 0; i < b.size(); ++i) b(i) = 0.05 + rng.uniform01();
    out.push_back({s, h, b / b.sum()});
  }
  return out;
}

}  // namespace cdp::bench
