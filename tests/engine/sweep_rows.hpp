#pragma once
// The sweep's hand-made rows, shared by the summary's tests (tests/engine/sweep_test.cpp) and
// the files' (tests/sim/report/sweep_test.cpp).

#include <string>
#include <utility>
#include <vector>

#include "cdp/study/episode.hpp"
#include "cdp/study/sweep.hpp"
#include "study_rows.hpp"

namespace cdp::testing {

// The base of most tests: the paper's rule set and the study's design.
inline SweepSettings paper_base() {
  SweepSettings s;
  s.rules = paper_rules();
  s.design = study_design();
  return s;
}

// A row whose plans and planning time follow from its steps.
inline EpisodeRow row(std::string map, std::string method, int strategy, int episode, int steps,
                      bool caught, int sightings = 0) {
  EpisodeRow r = episode_row(std::move(map), std::move(method), strategy, episode, steps, caught,
                             -1, steps / 2, 0.25 * steps);
  r.result.sightings = sightings;
  return r;
}

// Two cells of one map "room", worked out by hand (cdp against distance):
//   cell 0: strategy 0: cdp 10 20, distance 14 20; strategy 1: cdp 30 100, distance 100 100
//           (100: an escape) -> differences -4 0 -70 0, mean -18.5; 2 faster, 2 same, 0 slower;
//           cdp sightings 3 5 0 8 (mean 4), cdp caught 3 of 4, distance 2 of 4
//   cell 1: cdp 8 40, distance 12 30 -> differences -4 +10, mean 3; 1 faster, 1 slower;
//           cdp sightings 2 1 (mean 1.5), both caught every time
// The distance rows' sightings (50) must not count as the CDP seeker's.
struct HandMade {
  SweepSpec spec;
  std::vector<SweepCell> cells;
  std::vector<std::vector<EpisodeRow>> rows;
};

inline HandMade hand_made() {
  HandMade h;
  h.spec.vary = {{"cone-penalty", {"0"}}};
  h.cells = make_sweep_cells(h.spec, paper_base());
  h.rows = {
      {
          row("room", "distance", 1, 1, 100, false, 50),
          row("room", "cdp", 0, 0, 10, true, 3),
          row("room", "cdp", 0, 1, 20, true, 5),
          row("room", "distance", 0, 0, 14, true, 50),
          row("room", "cdp", 1, 0, 30, true, 0),
          row("room", "cdp", 1, 1, 100, false, 8),
          row("room", "distance", 0, 1, 20, true, 50),
          row("room", "distance", 1, 0, 100, false, 50),
      },
      {
          row("room", "cdp", 0, 0, 8, true, 2),
          row("room", "distance", 0, 0, 12, true, 50),
          row("room", "cdp", 1, 0, 40, true, 1),
          row("room", "distance", 1, 0, 30, true, 50),
      },
  };
  return h;
}

inline BootstrapOptions quick_bootstrap() {
  BootstrapOptions b;
  b.resamples = 1000;
  return b;
}

}  // namespace cdp::testing
