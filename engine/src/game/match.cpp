#include "cdp/game/match.hpp"

#include <stdexcept>
#include <string>

namespace cdp {

std::string_view outcome_name(Outcome o) {
  switch (o) {
    case Outcome::Running: return "running";
    case Outcome::Caught: return "caught";
    case Outcome::Escaped: return "escaped";
  }
  return "unknown";
}

Match::Match(std::shared_ptr<const World> world, Pose hider, Pose seeker, int step_limit)
    : world_(std::move(world)), state_{hider, seeker, 0, Outcome::Running}, step_limit_(step_limit) {
  if (!world_) throw std::invalid_argument("Match: no world");
  if (!world_->playable(hider.cell)) throw std::invalid_argument("Match: the hider's start cell is not playable");
  if (!world_->playable(seeker.cell)) throw std::invalid_argument("Match: the seeker's start cell is not playable");
  if (hider.cell == seeker.cell) throw std::invalid_argument("Match: both sides start on one cell");
  if (step_limit_ <= 0) throw std::invalid_argument("Match: the step limit must be positive");
}

Match Match::random_start(std::shared_ptr<const World> world, Rng& rng, int step_limit) {
  const auto& hs = world->hider_spawn();
  const auto& ss = world->seeker_spawn();
  auto heading = [&] { return static_cast<Heading>(rng.uniform_int(0, kHeadingCount - 1)); };
  // Rejection sampling; a map where every pair sees each other falls back to distinct cells.
  constexpr int kTries = 1000;
  for (int attempt = 0; attempt < 2 * kTries; ++attempt) {
    const Pose h{rng.pick(std::span<const Cell>(hs)), heading()};
    const Pose s{rng.pick(std::span<const Cell>(ss)), heading()};
    if (h.cell == s.cell) continue;
    if (attempt < kTries && (world->sees(h, s.cell) || world->sees(s, h.cell))) continue;
    return Match(std::move(world), h, s, step_limit);
  }
  throw std::invalid_argument("Match: the map's spawn cells leave no two distinct start cells");
}

void Match::step(Action hider, Action seeker) {
  if (over()) throw std::invalid_argument("Match::step: the game is over");
  const Grid& g = world_->grid();
  if (!g.is_legal(state_.hider.cell, hider)) {
    throw std::invalid_argument("Match::step: illegal hider action " + std::string(action_name(hider)));
  }
  if (!g.is_legal(state_.seeker.cell, seeker)) {
    throw std::invalid_argument("Match::step: illegal seeker action " + std::string(action_name(seeker)));
  }
  const Pose h0 = state_.hider, s0 = state_.seeker;
  state_.hider = Grid::apply(h0, hider);
  state_.seeker = Grid::apply(s0, seeker);
  ++state_.step;
  const bool same_cell = state_.hider.cell == state_.seeker.cell;
  const bool swapped = state_.hider.cell == s0.cell && state_.seeker.cell == h0.cell;
  if (same_cell || swapped) {
    state_.outcome = Outcome::Caught;
  } else if (state_.step >= step_limit_) {
    state_.outcome = Outcome::Escaped;
  }
}

HiderObservation Match::hider_observation() const {
  HiderObservation o{state_.hider, std::nullopt, state_.step};
  if (hider_sees_seeker()) o.seeker = state_.seeker;
  return o;
}

SeekerObservation Match::seeker_observation() const {
  SeekerObservation o{state_.seeker, std::nullopt, state_.step};
  if (seeker_sees_hider()) o.hider = state_.hider;
  return o;
}

}  // namespace cdp
