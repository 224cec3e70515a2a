#include "cdp/planning/random_exploration.hpp"

#include <stdexcept>

namespace cdp {

RandomExploration::RandomExploration(std::shared_ptr<const World> world)
    : world_(std::move(world)) {
  if (!world_) throw std::invalid_argument("RandomExploration: no world");
}

Action RandomExploration::act(const SeekerObservation& obs, Rng& rng) {
  // A map with one playable cell leaves nothing to explore.
  if (world_->node_count() < 2) return Action::Stay;
  while (!target_ || *target_ == obs.self.cell) {
    target_ = world_->cell_of(static_cast<int>(rng.uniform_int(0, world_->node_count() - 1)));
  }
  return world_->step_towards(obs.self.cell, *target_);
}

}  // namespace cdp
