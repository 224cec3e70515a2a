#include "cdp/game/match.hpp"

#include <stdexcept>
#include <string>

namespace cdp {

std::string_view outcome_name(Outcome o) {
  switch (o) {
    case Outcome::Running:
      return "running";
    case Outcome::Caught:
      return "caught";
    case Outcome::Escaped:
      return "escaped";
  }
  return "unknown";
}

Match::Match(std::shared_ptr<const World> world, Pose hider, Pose seeker, int step_limit,
             const Rules& rules)
    : world_(std::move(world)),
      state_{hider, seeker, 0, Outcome::Running},
      step_limit_(step_limit),
      rules_(rules) {
  if (!world_) throw std::invalid_argument("Match: no world");
  if (!world_->playable(hider.cell))
    throw std::invalid_argument("Match: the hider's start cell is not playable");
  if (!world_->playable(seeker.cell))
    throw std::invalid_argument("Match: the seeker's start cell is not playable");
  if (hider.cell == seeker.cell) throw std::invalid_argument("Match: both sides start on one cell");
  if (step_limit_ <= 0) throw std::invalid_argument("Match: the step limit must be positive");
}

namespace {

// The heading from `cell` whose cone sees the most cells; of equals the first counter-clockwise
// from `drawn`.
Heading most_open(const World& world, Cell cell, Heading drawn) {
  const int node = world.node_of(cell);
  Heading best = drawn;
  int most = -1;
  for (int k = 0; k < kHeadingCount; ++k) {
    const auto h = static_cast<Heading>((static_cast<int>(drawn) + k) % kHeadingCount);
    const int seen = world.visibility().visible(node, h).count();
    if (seen > most) {
      most = seen;
      best = h;
    }
  }
  return best;
}

}  // namespace

std::pair<Pose, Pose> draw_start(const World& world, Rng& rng, const StartRule& start) {
  const auto& hs = start.whole_map ? world.nodes() : world.hider_spawn();
  const auto& ss = start.whole_map ? world.nodes() : world.seeker_spawn();
  auto heading = [&] { return static_cast<Heading>(rng.uniform_int(0, kHeadingCount - 1)); };
  // Rejection sampling. The game's own rule falls back to distinct cells on a map where every
  // pair sees each other; a study's distance is a promise about every start, so it never does.
  const bool strict = start.min_distance > 0;
  const int tries = strict ? 100000 : 1000;
  for (int attempt = 0; attempt < (strict ? tries : 2 * tries); ++attempt) {
    Pose h{rng.pick(std::span<const Cell>(hs)), heading()};
    const Pose s{rng.pick(std::span<const Cell>(ss)), heading()};
    // The same draws either way, so the rest of a seeded game's randomness is unchanged.
    if (start.hider_faces_open) h.heading = most_open(world, h.cell, h.heading);
    if (h.cell == s.cell) continue;
    if (strict && world.distances().closer_than(world.node_of(h.cell), world.node_of(s.cell),
                                                start.min_distance))
      continue;
    if (attempt < tries && (world.sees(h, s.cell) || world.sees(s, h.cell))) continue;
    return {h, s};
  }
  if (strict) {
    throw std::invalid_argument("map '" + world.map().name + "': no two start cells " +
                                (start.whole_map ? "on the playable area" : "of the spawn areas") +
                                " out of each other's view and at least " +
                                std::to_string(start.min_distance) + " steps apart");
  }
  throw std::invalid_argument("Match: the map's spawn cells leave no two distinct start cells");
}

Match Match::random_start(std::shared_ptr<const World> world, Rng& rng, int step_limit,
                          const Rules& rules, const StartRule& start) {
  const auto [h, s] = draw_start(*world, rng, start);
  return Match(std::move(world), h, s, step_limit, rules);
}

void Match::step(Action hider, Action seeker) {
  if (over()) throw std::invalid_argument("Match::step: the game is over");
  const Grid& g = world_->grid();
  if (!g.is_legal(state_.hider.cell, hider)) {
    throw std::invalid_argument("Match::step: illegal hider action " +
                                std::string(action_name(hider)));
  }
  if (!g.is_legal(state_.seeker.cell, seeker)) {
    throw std::invalid_argument("Match::step: illegal seeker action " +
                                std::string(action_name(seeker)));
  }
  const Pose h0 = state_.hider, s0 = state_.seeker;
  state_.hider = Grid::apply(h0, hider);
  state_.seeker = Grid::apply(s0, seeker);
  ++state_.step;
  if (is_catch(rules_.catch_rule, s0.cell, state_.seeker.cell, h0.cell, state_.hider.cell)) {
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
