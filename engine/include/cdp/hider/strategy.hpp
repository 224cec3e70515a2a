#pragma once
// The hider's strategies, one per hiding spot, each a behaviour tree (paper, IV.A "Policy Bank"):
//
//   selector  "hide at <spot>"
//     sequence  "evade"
//       condition "seeker in view, or still in the cone where it was last seen"
//       action    "evasive manoeuvre"
//     sequence  "stay hidden"
//       condition "at the hiding spot"
//       action    "stay"
//     action    "go to <spot> by the shortest path"
//
// The evasive manoeuvre is the same for every strategy (the paper calls it "fixed"): it depends
// only on the hider's cell and where it believes the seeker is, never on the spot it is going
// to. So while a hider evades, its moves say nothing about its strategy; only its moves when it
// does not see the seeker do, which is why the Critical Decision Points are computed from those.
//
// The rule, where the paper gives none: among the legal moves that do not step onto the
// seeker's cell, take the first by (1) ending outside the seeker's field of view as the hider
// last saw it, (2) the longest shortest-path distance from that seeker cell, (3) action order.
// The hider keeps evading until its cell is out of that estimated field of view, then resumes.
//
// Under the paper's evasion rule (EvasionRule::OnTheWay, rules.hpp) the hider evades only
// "while navigating to a pre-defined location": the evade condition also asks that it is away
// from its spot (evades()), so a hider at its spot stays hidden whatever it sees.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cdp/game/rules.hpp"
#include "cdp/hider/behavior_tree.hpp"
#include "cdp/util/rng.hpp"

namespace cdp {

// The evasive step away from a seeker believed to be at `seeker`. Stay only when boxed in.
Action evasive_action(const World& world, Cell hider, const Pose& seeker);
// The same on nodes, for the planner's inner loop.
Action evasive_action(const World& world, int hider, int seeker, Heading seeker_heading);
// The hider's moves from one node away from a seeker on another, with each one's distance to
// the seeker: what the evasive step reads whatever the seeker's heading.
struct EvasionMoves {
  std::array<Action, kActionCount> moves{};
  std::array<int, kActionCount> to{};
  std::array<std::uint16_t, kActionCount> distance{};
  std::size_t count = 0;
};
EvasionMoves evasion_moves(const World& world, int hider, int seeker);
// The evasive step from those moves, for a seeker with this heading (so that a table of the
// steps for every heading finds the distances once).
Action evasive_action(const World& world, int seeker, Heading seeker_heading,
                      const EvasionMoves& moves);

// Brings the memory up to date with what the hider sees now: a seen seeker replaces the
// estimate; an estimate whose field of view no longer holds the hider is forgotten.
void update_memory(const World& world, const HiderObservation& obs, HiderMemory& memory);

class HiderStrategy {
 public:
  // Precondition: spot is an index into world->map().hiding_spots.
  HiderStrategy(std::shared_ptr<const World> world, int spot,
                EvasionRule evasion = EvasionRule::Anywhere);

  int spot_index() const { return spot_; }
  EvasionRule evasion() const { return evasion_; }
  const World& world() const { return *world_; }
  const HidingSpot& spot() const {
    return world_->map().hiding_spots[static_cast<std::size_t>(spot_)];
  }
  const std::string& name() const { return spot().name; }
  const BehaviorNode& tree() const { return *tree_; }

  // One step of the strategy: updates the memory, ticks the tree, returns a legal action.
  Action act(const HiderObservation& obs, HiderMemory& memory) const;

  // What the strategy does on `cell` when it does not see the seeker and remembers none: the
  // behaviour that Eq. 1 compares across strategies.
  Action unseen_action(Cell cell) const;

 private:
  std::shared_ptr<const World> world_;
  int spot_;
  EvasionRule evasion_;
  std::shared_ptr<const BehaviorNode> tree_;  // immutable, so copies of a strategy share it
};

// One strategy per hiding spot, in the map's order.
std::vector<HiderStrategy> make_strategies(const std::shared_ptr<const World>& world,
                                           EvasionRule evasion = EvasionRule::Anywhere);

// Finds a strategy by the spot's name or by its index written as a number.
// Throws std::invalid_argument naming the value and the choices when there is none.
int find_strategy(const World& world, std::string_view name_or_index);

// How a simulated hider departs from the bank's model of it: the paper's own limits (V: "relax
// the assumption that the human's strategy is constant and sampled from a fixed policy bank").
// With both 0 the hider is exactly one strategy of the bank, as in the paper's study.
struct HiderModel {
  // Per step, the probability that the hider drops its strategy for another of the bank,
  // drawn uniformly among the others, before it acts. Its memory of the seeker is kept.
  double switch_probability = 0;
  // Per step, the probability that the hider takes a legal action drawn uniformly (stay
  // included) instead of its tree's: a hider the bank does not predict exactly.
  double random_moves = 0;
  friend bool operator==(const HiderModel&, const HiderModel&) = default;
};

// A hider played by a strategy: the strategy plus the memory it carries through one game.
class SimulatedHider {
 public:
  explicit SimulatedHider(HiderStrategy strategy) : strategies_{std::move(strategy)}, rng_(0) {}
  // A hider that starts with strategies[start] and departs from it as `model` says, drawing
  // from its own generator (seeded here), so that its choices do not depend on the seeker's.
  SimulatedHider(std::vector<HiderStrategy> strategies, int start, const HiderModel& model,
                 std::uint64_t seed);

  Action act(const HiderObservation& obs);
  const HiderStrategy& strategy() const { return strategies_[static_cast<std::size_t>(current_)]; }
  // The index of the strategy it follows now, into the strategies it was given.
  int strategy_index() const { return current_; }
  int switches() const { return switches_; }
  const HiderMemory& memory() const { return memory_; }
  bool evading() const { return memory_.seeker_estimate.has_value(); }

 private:
  std::vector<HiderStrategy> strategies_;
  int current_ = 0;
  HiderModel model_;
  Rng rng_;
  int switches_ = 0;
  HiderMemory memory_;
};

}  // namespace cdp
