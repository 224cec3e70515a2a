#pragma once
// The seeker's motion in the paper's Baseline 1: "the seeker randomly explores the environment".
// Our reading: pick a playable cell uniformly at random, walk to it by the shortest path, pick
// the next on arrival. A random walk would stay near its start; goals spread the search over the
// whole map, which is what exploring means. A seen hider does not change the motion (Baseline 1
// only updates its belief, which the inference layer adds).

#include <memory>
#include <optional>

#include "cdp/planning/seeker_controller.hpp"

namespace cdp {

class RandomExploration final : public SeekerController {
 public:
  explicit RandomExploration(std::shared_ptr<const World> world);
  std::string_view name() const override { return "random"; }
  Action act(const SeekerObservation& obs, Rng& rng) override;
  std::optional<Cell> target() const { return target_; }

 private:
  std::shared_ptr<const World> world_;
  std::optional<Cell> target_;
};

}  // namespace cdp
