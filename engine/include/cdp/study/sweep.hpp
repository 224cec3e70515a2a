#pragma once
// The sensitivity sweep: the simulation study run over the choices the paper leaves open, to
// show what each changes in the CDP seeker's advantage over Baseline 2.
//
// A sweep is a base setting (rules, seeker, theta, design), `grid` axes that are crossed with
// each other, and `vary` axes whose values are tried one at a time against the base: every
// cell is one combination of the grid's values with either the base ("base") or one value of
// one vary axis ("catch=same-cell-or-swap"). A full factorial of a dozen choices would be
// thousands of cells; crossing only the view (the choice the paper's words leave widest) and
// varying the rest one at a time keeps the sweep to minutes and each cell readable.
//
// Every cell plays the same starts: an episode's seed is episode_seed(base seed, map, strategy,
// episode), whatever the cell, so the cells differ only in their settings (common random
// numbers), and within a cell both methods meet the same start (a paired comparison).
//
// The sweep's files (cells.json, every cell's episodes, the table and the heatmap) are written
// by cdp-sim's report library (engine/sim/report/sweep.hpp).

#include <cstdint>
#include <string>
#include <vector>

#include "cdp/study/experiment.hpp"
#include "cdp/study/paired.hpp"

namespace cdp {

// Everything one cell of a sweep sets.
struct SweepSettings {
  Rules rules;
  SeekerConfig seeker;
  int theta = kPaperTheta;
  EpisodeDesign design;
};

// An axis: a name and the values it takes, as text ("angle" = {"90", "120", "180"}).
struct SweepAxis {
  std::string name;
  std::vector<std::string> values;
};

// The axes a sweep knows, each with what its values mean:
//   angle         the field of view's angle, degrees
//   range         its range, cells, or "unlimited"
//   catch         same-cell | same-cell-or-swap
//   evasion       anywhere | on-the-way
//   noise         the observation noise, a probability
//   likelihood    state | action
//   lambda        lambda1:lambda2 of Eq. 2, e.g. 1:1
//   theta         Eq. 1's threshold
//   cone-penalty  C_task's penalty per step in the hider's cone near a CDP
//   horizon       the RHP horizon D
//   explore-ties  nearest | random | order
//   hider-switch  the simulated hider's probability per step of changing strategy
//   hider-random  the simulated hider's share of random moves
const std::vector<std::string>& sweep_axis_names();

// The settings as JSON (text): the rules, the seeker, theta and the design, each as its own
// JSON says (rules_json, seeker_config_json, episode_design_json). Two settings that give the
// same text play the same episodes.
std::string sweep_settings_json(const SweepSettings& s);

// Sets `value` of axis `name` in `s`. Throws std::invalid_argument naming the axis and the
// value (and the axes, for an unknown name) when it does not apply.
void apply_axis(SweepSettings& s, const std::string& name, const std::string& value);

// Parses "name=v1,v2,...". Throws std::invalid_argument naming the text when it is not of that
// form (an empty value, a trailing comma included), the axis is unknown, a value repeats, or a
// value does not apply (checked on the default settings).
SweepAxis parse_sweep_axis(const std::string& text);

struct SweepSpec {
  std::vector<SweepAxis> grid;
  std::vector<SweepAxis> vary;
  // What else makes the sweep's numbers, recorded in cells.json so that shards of different
  // runs are never merged: the base seed, the episodes per cell, map, method and strategy,
  // and the maps' names.
  std::uint64_t seed = 1;
  int episodes = 0;
  std::vector<std::string> maps;
};

// The sweep of docs/results.md around the paper's rule set: the view angle {90, 120, 180} x
// range {8, 12, unlimited} crossed; one at a time: the project's catch and evasion rules,
// observation noise 0.1, the action likelihood, lambda1:lambda2 0.5:1 and 2:1, theta 5, no cone
// penalty, a hider that switches (0.05 a step) or moves at random (0.1 of its steps).
SweepSpec default_sweep_spec();

struct SweepCell {
  int id = 0;
  std::vector<std::string> grid_values;  // one per grid axis, in the spec's order
  std::string variant;                   // "base" or "axis=value"
  SweepSettings settings;
  std::string column_label() const;  // the grid values joined by "/", e.g. "90/unlimited"
};

// Every grid combination (the first axis slowest) with "base", then with each value of each
// vary axis in order. Values of a vary axis equal to the base's own are skipped (they would
// repeat "base"). Ids count from 0 in this order.
// Throws std::invalid_argument naming the axis when one is given twice, in grid and vary
// together.
std::vector<SweepCell> make_sweep_cells(const SweepSpec& spec, const SweepSettings& base);

// One cell on one map: the paired comparison and what explains it.
struct SweepResult {
  int cell = 0;
  std::string map;
  PairedDifference paired;   // method cdp, baseline distance; pairs 0 when nothing to pair
  double cdp_sightings = 0;  // the CDP seeker's mean sightings per episode
  double cdp_catch_rate = 0;
  double distance_catch_rate = 0;
};

// Per cell and map, from each cell's rows (rows_by_cell[id]).
std::vector<SweepResult> summarize_sweep(const std::vector<SweepCell>& cells,
                                         const std::vector<std::vector<EpisodeRow>>& rows_by_cell,
                                         const BootstrapOptions& bootstrap);

}  // namespace cdp
