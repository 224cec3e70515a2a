#pragma once
// The rules the paper leaves open, as one value that every part of the game reads: the match
// (who is caught), the hider's behaviour trees (when it evades), the policy bank's rollouts and
// the planner's model of the hider (both must play by the rules the real hider plays by), and
// the world's visibility (how far the agents see). Two named sets:
//
// - `project`, the rules the engine has always played and the game server plays: the map's
//   own field of view (90 degrees, 8 cells on every shipped map), a catch on one cell or on a
//   swap, a hider that evades wherever it sees the seeker, exact observations.
// - `paper`, the paper's words read as literally as they allow (docs/game.md quotes each):
//   - view: "fields of view are restricted to all the cells in the direction they face" (IV.B,
//     Fig. 4): a range bounded only by walls; the angle the words leave open, and this set
//     keeps the map's (90 degrees); the sensitivity sweep covers 120 and 180.
//   - catch: an episode "ends when the seeker lands on the same node as the hider" (IV.C):
//     the same cell only, no catch on a swap.
//   - evasion: "if the hider were to spot the seeker while navigating to a pre-defined
//     location, the behavior tree would enable the hider to perform a fixed evasive
//     maneuver" (IV.A): only on the way; a hider at its spot stays hidden.
//
// Observations are exact under both sets. Noise, standing in for the paper's estimated poses
// ("the estimated position of the seeker by the hider", IV.B; the seeker's pinhole-camera
// estimate of the hider), is a property of the simulated sensors, so it belongs to a study's
// design (EpisodeDesign::observation_noise) and applies under either set; observed_pose below
// is its model.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cdp/util/rng.hpp"
#include "cdp/world/map.hpp"

namespace cdp {

class World;

enum class CatchRule {
  SameCellOrSwap,  // the project's: one cell, or passing through each other
  SameCell,        // the paper's: "lands on the same node"
};

enum class EvasionRule {
  Anywhere,  // the project's: the hider evades wherever it sees the seeker, at its spot too
  OnTheWay,  // the paper's: only "while navigating to a pre-defined location"
};

// A view range with no bound but the walls: a number, so that the cone test stays one
// comparison; every map is far smaller.
inline constexpr double kUnlimitedRange = 1e6;

struct Rules {
  CatchRule catch_rule = CatchRule::SameCellOrSwap;
  EvasionRule evasion = EvasionRule::Anywhere;
  // Replaces the map's field of view when set (the paper set's unlimited range); each part
  // that is not set keeps the map's.
  std::optional<double> view_angle_degrees;
  std::optional<double> view_range_cells;
  // The view acts through Environment::build (the world's visibility); a Match or PolicyBank
  // built by hand reads only the catch and evasion rules.
  friend bool operator==(const Rules&, const Rules&) = default;
};

Rules project_rules();
Rules paper_rules();

// The names of the sets, as the command line takes them: "project", "paper".
const std::vector<std::string>& rule_set_names();
// Throws std::invalid_argument naming the value and the choices.
Rules rules_named(std::string_view name);

std::string_view catch_rule_name(CatchRule r);      // "same-cell-or-swap", "same-cell"
std::string_view evasion_rule_name(EvasionRule r);  // "anywhere", "on-the-way"
// Parse the names above; throw std::invalid_argument naming the value and the choices.
CatchRule parse_catch_rule(std::string_view name);
EvasionRule parse_evasion_rule(std::string_view name);

// The field of view under the rules: the map's, with the parts the rules set replaced.
FieldOfView view_under(const Rules& rules, const FieldOfView& map_view);

// Is it a catch when the seeker moves s0 -> s1 and the hider h0 -> h1 in the same step? On
// cells (the match) or on node numbers (the planner's inner loops): the one catch rule for both.
template <typename Place>
constexpr bool is_catch(CatchRule rule, Place s0, Place s1, Place h0, Place h1) {
  // Bitwise on ints, on purpose: no branch in the planner's inner loops.
  const int same_cell = s1 == h1;
  const int swap_rule = rule == CatchRule::SameCellOrSwap;
  const int swapped = static_cast<int>(s1 == h0) & static_cast<int>(h1 == s0);
  return (same_cell | (swap_rule & swapped)) != 0;
}

// Does a hider that sees the seeker (or still stands in the cone where it last saw it) evade,
// given whether it is at its spot? The behaviour trees and the planner's model of them both ask
// this, so the rule is written here once.
constexpr bool evades(EvasionRule rule, bool at_spot) {
  return rule == EvasionRule::Anywhere || !at_spot;
}

// An observed pose as a sensor with noise `noise` reports it (our model; the paper gives none):
// the true pose, or with probability `noise` its cell moved to a legal neighbour drawn
// uniformly (the heading kept), never to `observer`, the observer's own cell (a sensor does not
// report the other on top of itself). Draws from `rng` only when the noise is above 0.
Pose observed_pose(const World& world, double noise, const Pose& truth, Cell observer, Rng& rng);

// The rules as a JSON object (text), for the settings files of a study.
std::string rules_json(const Rules& rules);
// The rules read back from rules_json's text (or an object of it); throws std::invalid_argument
// naming the field and what it must be.
Rules rules_from_json(const std::string& json);

}  // namespace cdp
