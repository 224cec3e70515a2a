#include "cdp/hider/strategy.hpp"

#include <array>
#include <charconv>
#include <span>
#include <stdexcept>
#include <string>

namespace cdp {

Action evasive_action(const World& world, Cell hider, const Pose& seeker) {
  return evasive_action(world, world.node_of(hider), world.node_of(seeker.cell), seeker.heading);
}

EvasionMoves evasion_moves(const World& world, int hider, int seeker) {
  EvasionMoves m;
  for (Action a : kAllActions) {
    const int n = world.neighbor(hider, a);
    if (!is_move(a) || n < 0 || n == seeker) continue;
    m.moves[m.count] = a;
    m.to[m.count++] = n;
  }
  // The distances from the seeker to the hider's neighbours, all at once: near the seeker, a
  // search that stops there costs little even on a map without all pairs.
  world.distances().to_few(seeker, std::span<const int>(m.to.data(), m.count),
                           std::span<std::uint16_t>(m.distance.data(), m.count));
  return m;
}

// Out of the seeker's sight first, then the farthest, the first in action order among equals.
Action evasive_action(const World& world, int seeker, Heading seeker_heading,
                      const EvasionMoves& m) {
  const VisibilityTable& vis = world.visibility();
  Action best = Action::Stay;
  bool best_hidden = false;
  int best_distance = -1;
  for (std::size_t k = 0; k < m.count; ++k) {
    const bool hidden = !vis.sees(seeker, seeker_heading, m.to[k]);
    const int d = m.distance[k];
    if (best == Action::Stay || (hidden && !best_hidden) ||
        (hidden == best_hidden && d > best_distance)) {
      best = m.moves[k];
      best_hidden = hidden;
      best_distance = d;
    }
  }
  return best;
}

Action evasive_action(const World& world, int hider, int seeker, Heading seeker_heading) {
  return evasive_action(world, seeker, seeker_heading, evasion_moves(world, hider, seeker));
}

void update_memory(const World& world, const HiderObservation& obs, HiderMemory& memory) {
  if (obs.seeker) {
    memory.seeker_estimate = obs.seeker;
  } else if (memory.seeker_estimate && !world.sees(*memory.seeker_estimate, obs.self.cell)) {
    memory.seeker_estimate.reset();
  }
}

HiderStrategy::HiderStrategy(std::shared_ptr<const World> world, int spot, EvasionRule evasion)
    : world_(std::move(world)), spot_(spot), evasion_(evasion) {
  if (!world_) throw std::invalid_argument("HiderStrategy: no world");
  const auto& spots = world_->map().hiding_spots;
  if (spot < 0 || static_cast<std::size_t>(spot) >= spots.size()) {
    throw std::invalid_argument("HiderStrategy: no hiding spot " + std::to_string(spot));
  }
  const Cell goal = spots[static_cast<std::size_t>(spot)].cell;
  const std::string& name = spots[static_cast<std::size_t>(spot)].name;

  // The paper's rule: a hider evades "if [it] were to spot the seeker while navigating to a
  // pre-defined location", so not at its spot (evades(), rules.hpp); the project's: anywhere.
  const EvasionRule rule = evasion_;
  std::vector<BehaviorPtr> evade;
  evade.push_back(std::make_unique<Condition>(
      rule == EvasionRule::OnTheWay
          ? "seeker in view, or still in the cone where it was last seen, away from " + name
          : std::string("seeker in view, or still in the cone where it was last seen"),
      [rule, goal](const HiderContext& ctx) {
        return ctx.memory.seeker_estimate.has_value() &&
               evades(rule, ctx.observation.self.cell == goal);
      }));
  evade.push_back(std::make_unique<ActionNode>("evasive manoeuvre", [](HiderContext& ctx) {
    return std::optional<ActionNode::Result>(
        {evasive_action(ctx.world, ctx.observation.self.cell, *ctx.memory.seeker_estimate),
         Status::Running});
  }));

  std::vector<BehaviorPtr> hide;
  hide.push_back(std::make_unique<Condition>(
      "at " + name, [goal](const HiderContext& ctx) { return ctx.observation.self.cell == goal; }));
  hide.push_back(std::make_unique<ActionNode>("stay hidden", [](HiderContext&) {
    return std::optional<ActionNode::Result>({Action::Stay, Status::Success});
  }));

  std::vector<BehaviorPtr> root;
  root.push_back(std::make_unique<Sequence>("evade", std::move(evade)));
  root.push_back(std::make_unique<Sequence>("stay hidden", std::move(hide)));
  root.push_back(std::make_unique<ActionNode>(
      "go to " + name + " by the shortest path", [goal](HiderContext& ctx) {
        return std::optional<ActionNode::Result>(
            {ctx.world.step_towards(ctx.observation.self.cell, goal), Status::Running});
      }));
  tree_ = std::make_unique<Selector>("hide at " + name, std::move(root));
}

Action HiderStrategy::act(const HiderObservation& obs, HiderMemory& memory) const {
  update_memory(*world_, obs, memory);
  HiderContext ctx{*world_, obs, memory, std::nullopt};
  tree_->tick(ctx);
  // Every branch of the tree ends in an action node that always answers.
  if (!ctx.action) throw std::logic_error("HiderStrategy: the tree chose no action");
  return *ctx.action;
}

Action HiderStrategy::unseen_action(Cell cell) const {
  HiderMemory none;
  return act(HiderObservation{{cell, Heading::E}, std::nullopt, 0}, none);
}

SimulatedHider::SimulatedHider(std::vector<HiderStrategy> strategies, int start,
                               const HiderModel& model, std::uint64_t seed)
    : strategies_(std::move(strategies)), current_(start), model_(model), rng_(seed) {
  if (start < 0 || static_cast<std::size_t>(start) >= strategies_.size()) {
    throw std::invalid_argument("SimulatedHider: no strategy " + std::to_string(start));
  }
  if (!(model.switch_probability >= 0 && model.switch_probability <= 1) ||
      !(model.random_moves >= 0 && model.random_moves <= 1)) {
    throw std::invalid_argument(
        "SimulatedHider: the switch probability and random-move share must be in [0, 1]");
  }
}

Action SimulatedHider::act(const HiderObservation& obs) {
  const int n = static_cast<int>(strategies_.size());
  if (n > 1 && model_.switch_probability > 0 && rng_.uniform01() < model_.switch_probability) {
    const int other =
        static_cast<int>(rng_.uniform_int(0, n - 2));  // uniform among the n - 1 others
    current_ = other < current_ ? other : other + 1;
    ++switches_;
  }
  const Action planned = strategy().act(obs, memory_);
  if (!(model_.random_moves > 0) || rng_.uniform01() >= model_.random_moves) return planned;
  const Grid& g = strategy().world().grid();
  Action legal[kActionCount];
  int count = 0;
  for (Action a : kAllActions) {
    if (g.is_legal(obs.self.cell, a)) legal[count++] = a;
  }
  return legal[rng_.uniform_int(0, count - 1)];
}

std::vector<HiderStrategy> make_strategies(const std::shared_ptr<const World>& world,
                                           EvasionRule evasion) {
  std::vector<HiderStrategy> out;
  const int n = static_cast<int>(world->map().hiding_spots.size());
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) out.emplace_back(world, k, evasion);
  return out;
}

int find_strategy(const World& world, std::string_view name_or_index) {
  const auto& spots = world.map().hiding_spots;
  for (std::size_t k = 0; k < spots.size(); ++k) {
    if (spots[k].name == name_or_index) return static_cast<int>(k);
  }
  int k = -1;
  const auto* end = name_or_index.data() + name_or_index.size();
  if (auto [p, ec] = std::from_chars(name_or_index.data(), end, k);
      ec == std::errc() && p == end && k >= 0 && static_cast<std::size_t>(k) < spots.size()) {
    return k;
  }
  std::string choices;
  for (std::size_t i = 0; i < spots.size(); ++i) {
    choices += (i ? ", " : "") + std::to_string(i) + " " + spots[i].name;
  }
  throw std::invalid_argument("no strategy '" + std::string(name_or_index) + "' on map '" +
                              world.map().name + "'; the strategies are: " + choices);
}

}  // namespace cdp
