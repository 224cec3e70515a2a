// The sensitivity sweep: the cells a spec makes (their count, order, labels and settings), every
// axis's setter and its errors, the parsing of an axis on the command line, the default spec,
// the per-cell summary on hand-made rows, and the common random numbers that make the cells
// comparable (every cell plays the same starts). The files are tests/sim/report/sweep_test.cpp's.

#include "cdp/study/sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "cdp/inference/environment.hpp"
#include "cdp/study/episode.hpp"
#include "sweep_rows.hpp"
#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::hand_made;
using testing::HandMade;
using testing::paper_base;
using testing::quick_bootstrap;
using testing::row;
using testing::tiny_map_yaml;
using testing::TinySpot;

SweepSettings project_base() {
  SweepSettings s;
  s.rules = project_rules();
  s.design = study_design();
  return s;
}

// The message of the std::invalid_argument that `f` throws, or "" (and a failure) if none.
template <typename F>
std::string invalid_argument_of(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument";
  return "";
}

// ---- The cells -------------------------------------------------------------------------------

TEST(SweepCells, CountOrderLabelsAndSettings) {
  SweepSpec spec;
  spec.grid = {{"angle", {"90", "120", "180"}}, {"range", {"8", "unlimited"}}};
  // catch=same-cell is the paper's own rule: skipped. Three variants remain besides the base.
  spec.vary = {{"catch", {"same-cell", "same-cell-or-swap"}},
               {"lambda", {"2:1"}},
               {"hider-switch", {"0.05"}}};
  const SweepSettings base = paper_base();
  const std::vector<SweepCell> cells = make_sweep_cells(spec, base);
  ASSERT_EQ(cells.size(), 6u * 4u);  // 3 x 2 grid values, times the base and 3 variants

  const std::vector<std::string> variants{"base", "catch=same-cell-or-swap", "lambda=2:1",
                                          "hider-switch=0.05"};
  const std::vector<std::vector<std::string>> combos{{"90", "8"},  {"90", "unlimited"},
                                                     {"120", "8"}, {"120", "unlimited"},
                                                     {"180", "8"}, {"180", "unlimited"}};
  for (std::size_t v = 0; v < variants.size(); ++v) {
    for (std::size_t k = 0; k < combos.size(); ++k) {
      const SweepCell& c = cells[v * combos.size() + k];
      SCOPED_TRACE("cell " + std::to_string(c.id));
      EXPECT_EQ(c.id, static_cast<int>(v * combos.size() + k));
      EXPECT_EQ(c.variant, variants[v]);
      EXPECT_EQ(c.grid_values, combos[k]);
      EXPECT_EQ(c.column_label(), combos[k][0] + "/" + combos[k][1]);
      // The grid's values.
      ASSERT_TRUE(c.settings.rules.view_angle_degrees.has_value());
      EXPECT_EQ(*c.settings.rules.view_angle_degrees, std::stod(combos[k][0]));
      ASSERT_TRUE(c.settings.rules.view_range_cells.has_value());
      EXPECT_EQ(*c.settings.rules.view_range_cells,
                combos[k][1] == "unlimited" ? kUnlimitedRange : 8.0);
      // The variant, and the base everywhere else.
      EXPECT_EQ(c.settings.rules.catch_rule,
                v == 1 ? CatchRule::SameCellOrSwap : CatchRule::SameCell);
      EXPECT_EQ(c.settings.seeker.rhp.lambda_cdp, v == 2 ? 2.0 : base.seeker.rhp.lambda_cdp);
      EXPECT_EQ(c.settings.seeker.rhp.lambda_task, base.seeker.rhp.lambda_task);
      EXPECT_EQ(c.settings.design.hider.switch_probability, v == 3 ? 0.05 : 0.0);
      EXPECT_EQ(c.settings.rules.evasion, EvasionRule::OnTheWay);
      EXPECT_EQ(c.settings.theta, kPaperTheta);
      EXPECT_EQ(c.settings.design.start, base.design.start);
      EXPECT_EQ(c.settings.seeker.rhp.cone_penalty, base.seeker.rhp.cone_penalty);
    }
  }
}

TEST(SweepCells, LambdaSetsBothWeights) {
  SweepSpec spec;
  spec.vary = {{"lambda", {"2:1", "0.5:3"}}};
  const auto cells = make_sweep_cells(spec, paper_base());
  ASSERT_EQ(cells.size(), 3u);
  EXPECT_EQ(cells[1].variant, "lambda=2:1");
  EXPECT_EQ(cells[1].settings.seeker.rhp.lambda_cdp, 2.0);
  EXPECT_EQ(cells[1].settings.seeker.rhp.lambda_task, 1.0);
  EXPECT_EQ(cells[2].variant, "lambda=0.5:3");
  EXPECT_EQ(cells[2].settings.seeker.rhp.lambda_cdp, 0.5);
  EXPECT_EQ(cells[2].settings.seeker.rhp.lambda_task, 3.0);
}

TEST(SweepCells, AVaryValueEqualToTheBaseIsSkipped) {
  SweepSpec spec;
  spec.vary = {{"catch", {"same-cell", "same-cell-or-swap"}}};
  // Under the paper's rules same-cell is the base's own catch; under the project's, the swap is.
  const auto paper = make_sweep_cells(spec, paper_base());
  ASSERT_EQ(paper.size(), 2u);
  EXPECT_EQ(paper[0].variant, "base");
  EXPECT_EQ(paper[1].variant, "catch=same-cell-or-swap");
  const auto project = make_sweep_cells(spec, project_base());
  ASSERT_EQ(project.size(), 2u);
  EXPECT_EQ(project[1].variant, "catch=same-cell");
  EXPECT_EQ(project[1].settings.rules.catch_rule, CatchRule::SameCell);
  // Numbers equal to the base's are skipped too (the paper's horizon is 5, the cone penalty 4).
  spec.vary = {{"horizon", {"5", "3"}}, {"cone-penalty", {"4"}}, {"range", {"unlimited"}}};
  const auto numbers = make_sweep_cells(spec, paper_base());
  ASSERT_EQ(numbers.size(), 2u);
  EXPECT_EQ(numbers[1].variant, "horizon=3");
  EXPECT_EQ(numbers[1].settings.seeker.rhp.horizon, 3);
}

TEST(SweepCells, AnEmptyGridIsOneColumn) {
  SweepSpec spec;
  spec.vary = {{"cone-penalty", {"0"}}, {"range", {"unlimited", "12"}}};
  const SweepSettings base = paper_base();
  const auto cells = make_sweep_cells(spec, base);
  ASSERT_EQ(cells.size(), 3u);  // base, cone-penalty=0, range=12 (unlimited is the base's)
  for (std::size_t i = 0; i < cells.size(); ++i) {
    EXPECT_EQ(cells[i].id, static_cast<int>(i));
    EXPECT_TRUE(cells[i].grid_values.empty());
    EXPECT_EQ(cells[i].column_label(), "");
  }
  EXPECT_EQ(cells[0].variant, "base");
  EXPECT_EQ(cells[1].variant, "cone-penalty=0");
  EXPECT_EQ(cells[1].settings.seeker.rhp.cone_penalty, 0);
  EXPECT_EQ(cells[2].variant, "range=12");
  EXPECT_EQ(cells[2].settings.rules.view_range_cells, 12.0);

  // No grid and no variants: the base alone.
  const auto one = make_sweep_cells({}, base);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].id, 0);
  EXPECT_EQ(one[0].variant, "base");
  EXPECT_EQ(one[0].settings.rules, base.rules);
  EXPECT_EQ(one[0].settings.design, base.design);
}

// ---- The axes --------------------------------------------------------------------------------

TEST(SweepAxes, TheNamesAreTheDocumentedOnes) {
  EXPECT_EQ(sweep_axis_names(),
            (std::vector<std::string>{"angle", "range", "catch", "evasion", "noise", "likelihood",
                                      "lambda", "theta", "cone-penalty", "horizon", "explore-ties",
                                      "hider-switch", "hider-random"}));
}

TEST(SweepAxes, EveryAxisChangesWhatItNames) {
  struct Case {
    std::string axis, value;
    std::function<bool(const SweepSettings&)> holds;
  };
  const std::vector<Case> cases{
      {"angle", "120", [](const SweepSettings& s) { return s.rules.view_angle_degrees == 120.0; }},
      {"range", "12", [](const SweepSettings& s) { return s.rules.view_range_cells == 12.0; }},
      {"catch", "same-cell-or-swap",
       [](const SweepSettings& s) { return s.rules.catch_rule == CatchRule::SameCellOrSwap; }},
      {"evasion", "anywhere",
       [](const SweepSettings& s) { return s.rules.evasion == EvasionRule::Anywhere; }},
      {"noise", "0.1", [](const SweepSettings& s) { return s.design.observation_noise == 0.1; }},
      {"likelihood", "action",
       [](const SweepSettings& s) { return s.seeker.belief.likelihood == Likelihood::Action; }},
      {"lambda", "0.5:2",
       [](const SweepSettings& s) {
         return s.seeker.rhp.lambda_cdp == 0.5 && s.seeker.rhp.lambda_task == 2.0;
       }},
      {"theta", "5", [](const SweepSettings& s) { return s.theta == 5; }},
      {"cone-penalty", "0", [](const SweepSettings& s) { return s.seeker.rhp.cone_penalty == 0; }},
      {"horizon", "3", [](const SweepSettings& s) { return s.seeker.rhp.horizon == 3; }},
      {"explore-ties", "random",
       [](const SweepSettings& s) { return s.seeker.explore_ties == ExploreTies::Random; }},
      {"hider-switch", "0.05",
       [](const SweepSettings& s) { return s.design.hider.switch_probability == 0.05; }},
      {"hider-random", "0.1",
       [](const SweepSettings& s) { return s.design.hider.random_moves == 0.1; }},
  };
  // One case per axis, and no axis left out.
  ASSERT_EQ(cases.size(), sweep_axis_names().size());
  for (const std::string& name : sweep_axis_names()) {
    EXPECT_EQ(
        std::count_if(cases.begin(), cases.end(), [&](const Case& c) { return c.axis == name; }), 1)
        << name;
  }
  const SweepSettings base = paper_base();
  for (const Case& c : cases) {
    SCOPED_TRACE(c.axis + "=" + c.value);
    EXPECT_FALSE(c.holds(base));  // the value is not the base's, so a no-op would fail
    SweepSettings s = base;
    apply_axis(s, c.axis, c.value);
    EXPECT_TRUE(c.holds(s));
  }
  // The values' other forms.
  SweepSettings s = project_base();
  apply_axis(s, "range", "unlimited");
  EXPECT_EQ(s.rules.view_range_cells, kUnlimitedRange);
  apply_axis(s, "likelihood", "action");
  apply_axis(s, "likelihood", "state");
  EXPECT_EQ(s.seeker.belief.likelihood, Likelihood::StateVisitation);
  apply_axis(s, "catch", "same-cell");
  EXPECT_EQ(s.rules.catch_rule, CatchRule::SameCell);
  apply_axis(s, "evasion", "on-the-way");
  EXPECT_EQ(s.rules.evasion, EvasionRule::OnTheWay);
  apply_axis(s, "explore-ties", "order");
  EXPECT_EQ(s.seeker.explore_ties, ExploreTies::Order);
  apply_axis(s, "angle", "360");
  EXPECT_EQ(s.rules.view_angle_degrees, 360.0);
}

TEST(SweepAxes, AnUnknownAxisListsTheAxes) {
  SweepSettings s = paper_base();
  const std::string m = invalid_argument_of([&] { apply_axis(s, "colour", "red"); });
  EXPECT_NE(m.find("'colour'"), std::string::npos) << m;
  for (const std::string& name : sweep_axis_names()) {
    EXPECT_NE(m.find(name), std::string::npos) << name << " not in: " << m;
  }
  EXPECT_NE(m.find("angle, range, catch"), std::string::npos) << m;
}

TEST(SweepAxes, BadValuesNameTheAxisAndTheValue) {
  const std::vector<std::pair<std::string, std::string>> bad{
      {"angle", "0"},         {"angle", "400"},  {"angle", "wide"},       {"range", "-1"},
      {"range", "0"},         {"range", "far"},  {"catch", "touch"},      {"evasion", "never"},
      {"noise", "2"},         {"noise", "-0.1"}, {"likelihood", "both"},  {"lambda", "1"},
      {"theta", "0"},         {"theta", "4.5"},  {"theta", "10"},         {"cone-penalty", "-1"},
      {"horizon", "0"},       {"horizon", "13"}, {"explore-ties", "far"}, {"hider-switch", "1.5"},
      {"hider-random", "-1"}, {"angle", ""},
  };
  for (const auto& [axis, value] : bad) {
    SCOPED_TRACE(axis + "=" + value);
    SweepSettings s = paper_base();
    // Named copies: a lambda may not capture structured bindings in C++20 (clang refuses).
    const std::string& a = axis;
    const std::string& v = value;
    const std::string m = invalid_argument_of([&] { apply_axis(s, a, v); });
    EXPECT_NE(m.find(axis), std::string::npos) << m;
    EXPECT_NE(m.find("'" + value + "'"), std::string::npos) << m;
  }
}

// A lambda with one bad half names the value as written, not only the half: "bad value ''"
// would not tell a user which of their values is wrong.
TEST(SweepAxes, ALambdaErrorNamesTheWholeValue) {
  for (const std::string value : {"1:x", ":1", "1:", "-1:1"}) {
    SCOPED_TRACE(value);
    SweepSettings s = paper_base();
    const std::string m = invalid_argument_of([&] { apply_axis(s, "lambda", value); });
    EXPECT_NE(m.find("lambda"), std::string::npos) << m;
    EXPECT_NE(m.find("'" + value + "'"), std::string::npos) << m;
  }
}

TEST(SweepAxes, ParseAnAxis) {
  const SweepAxis a = parse_sweep_axis("angle=90,120");
  EXPECT_EQ(a.name, "angle");
  EXPECT_EQ(a.values, (std::vector<std::string>{"90", "120"}));
  const SweepAxis r = parse_sweep_axis("range=8,unlimited");
  EXPECT_EQ(r.name, "range");
  EXPECT_EQ(r.values, (std::vector<std::string>{"8", "unlimited"}));
  const SweepAxis l = parse_sweep_axis("lambda=0.5:1,2:1");
  EXPECT_EQ(l.values, (std::vector<std::string>{"0.5:1", "2:1"}));
  EXPECT_EQ(parse_sweep_axis("catch=same-cell").values.size(), 1u);

  // Not of the form, an empty value, a repeated value: the message names the whole text.
  for (const std::string text :
       {"angle", "=90", "angle=", "angle=90,,120", "angle=,90", "angle=90,120,90"}) {
    SCOPED_TRACE(text);
    const std::string m = invalid_argument_of([&] { parse_sweep_axis(text); });
    EXPECT_NE(m.find("'" + text + "'"), std::string::npos) << m;
  }
  EXPECT_NE(invalid_argument_of([] { parse_sweep_axis("angle=90,120,90"); }).find("'90'"),
            std::string::npos);
  // An unknown axis names the axis and lists the axes; a value that does not apply names it.
  const std::string unknown = invalid_argument_of([] { parse_sweep_axis("colour=red"); });
  EXPECT_NE(unknown.find("'colour'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("hider-random"), std::string::npos) << unknown;
  const std::string value = invalid_argument_of([] { parse_sweep_axis("angle=90,0"); });
  EXPECT_NE(value.find("angle"), std::string::npos) << value;
  EXPECT_NE(value.find("'0'"), std::string::npos) << value;
}

// "angle=90," is not name=value,value,...: its last value is empty, as "angle=90,,120"'s
// middle one is.
TEST(SweepCells, AnAxisGivenTwiceIsRefused) {
  SweepSettings base;
  SweepSpec both;
  both.grid = {{"range", {"8", "12"}}};
  both.vary = {{"range", {"12"}}};
  try {
    make_sweep_cells(both, base);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("range given twice"), std::string::npos) << e.what();
  }
  SweepSpec twice;
  twice.grid = {{"angle", {"90"}}, {"angle", {"180"}}};
  EXPECT_THROW(make_sweep_cells(twice, base), std::invalid_argument);
}

TEST(SweepAxes, ATrailingCommaIsAnEmptyValue) {
  EXPECT_THROW(parse_sweep_axis("angle=90,"), std::invalid_argument);
  EXPECT_THROW(parse_sweep_axis("angle=90,120,"), std::invalid_argument);
}

TEST(SweepAxes, TheDefaultSpecIsTheDocumentedSweep) {
  const SweepSpec spec = default_sweep_spec();
  ASSERT_EQ(spec.grid.size(), 2u);
  EXPECT_EQ(spec.grid[0].name, "angle");
  EXPECT_EQ(spec.grid[0].values, (std::vector<std::string>{"90", "120", "180"}));
  EXPECT_EQ(spec.grid[1].name, "range");
  EXPECT_EQ(spec.grid[1].values, (std::vector<std::string>{"8", "12", "unlimited"}));
  const std::vector<std::pair<std::string, std::vector<std::string>>> vary{
      {"catch", {"same-cell-or-swap"}}, {"evasion", {"anywhere"}},    {"noise", {"0.1"}},
      {"likelihood", {"action"}},       {"lambda", {"0.5:1", "2:1"}}, {"theta", {"5"}},
      {"cone-penalty", {"0"}},          {"hider-switch", {"0.05"}},   {"hider-random", {"0.1"}},
  };
  ASSERT_EQ(spec.vary.size(), vary.size());
  for (std::size_t i = 0; i < vary.size(); ++i) {
    EXPECT_EQ(spec.vary[i].name, vary[i].first);
    EXPECT_EQ(spec.vary[i].values, vary[i].second);
  }
  // Around the paper's rules every one of its ten variants changes the base: 9 x 11 cells.
  const auto cells = make_sweep_cells(spec, paper_base());
  EXPECT_EQ(cells.size(), 9u * 11u);
  EXPECT_EQ(cells.front().column_label(), "90/8");
  EXPECT_EQ(cells.back().column_label(), "180/unlimited");
  EXPECT_EQ(cells.back().variant, "hider-random=0.1");
}

// ---- The summary -----------------------------------------------------------------------------

// On the hand-made rows of sweep_rows.hpp, whose numbers its comment works out.
TEST(SweepSummary, HandMadeRows) {
  const HandMade h = hand_made();
  ASSERT_EQ(h.cells.size(), 2u);
  const auto results = summarize_sweep(h.cells, h.rows, quick_bootstrap());
  ASSERT_EQ(results.size(), 2u);

  const SweepResult& a = results[0];
  EXPECT_EQ(a.cell, 0);
  EXPECT_EQ(a.map, "room");
  EXPECT_EQ(a.paired.method, "cdp");
  EXPECT_EQ(a.paired.baseline, "distance");
  EXPECT_EQ(a.paired.strategy, -1);  // pooled
  EXPECT_EQ(a.paired.pairs, 4);
  EXPECT_DOUBLE_EQ(a.paired.mean_method, 40);
  EXPECT_DOUBLE_EQ(a.paired.mean_baseline, 58.5);
  EXPECT_DOUBLE_EQ(a.paired.mean_difference, -18.5);
  EXPECT_EQ(a.paired.faster, 2);
  EXPECT_EQ(a.paired.same, 2);
  EXPECT_EQ(a.paired.slower, 0);
  EXPECT_LE(a.paired.ci.low, a.paired.mean_difference);
  EXPECT_GE(a.paired.ci.high, a.paired.mean_difference);
  EXPECT_DOUBLE_EQ(a.cdp_sightings, 4);
  EXPECT_DOUBLE_EQ(a.cdp_catch_rate, 0.75);
  EXPECT_DOUBLE_EQ(a.distance_catch_rate, 0.5);

  const SweepResult& b = results[1];
  EXPECT_EQ(b.cell, 1);
  EXPECT_EQ(b.map, "room");
  EXPECT_EQ(b.paired.pairs, 2);
  EXPECT_DOUBLE_EQ(b.paired.mean_method, 24);
  EXPECT_DOUBLE_EQ(b.paired.mean_baseline, 21);
  EXPECT_DOUBLE_EQ(b.paired.mean_difference, 3);
  EXPECT_EQ(b.paired.faster, 1);
  EXPECT_EQ(b.paired.same, 0);
  EXPECT_EQ(b.paired.slower, 1);
  EXPECT_DOUBLE_EQ(b.cdp_sightings, 1.5);
  EXPECT_DOUBLE_EQ(b.cdp_catch_rate, 1);
  EXPECT_DOUBLE_EQ(b.distance_catch_rate, 1);

  // The interval is paired.hpp's pooled one, from the cell's rows alone.
  for (std::size_t c = 0; c < 2; ++c) {
    const auto direct = paired_differences(h.rows[c], "cdp", quick_bootstrap());
    ASSERT_FALSE(direct.empty());
    EXPECT_EQ(direct[0].strategy, -1);
    EXPECT_EQ(std::isnan(results[c].paired.ci.low), std::isnan(direct[0].ci.low));
    if (!std::isnan(direct[0].ci.low)) {
      EXPECT_EQ(results[c].paired.ci.low, direct[0].ci.low);
      EXPECT_EQ(results[c].paired.ci.high, direct[0].ci.high);
    }
  }
}

TEST(SweepSummary, PerMapAndCellsWithoutPairs) {
  HandMade h = hand_made();
  // Cell 1 gains a map with CDP rows only: a result with no pairs, and no distance rows.
  h.rows[1].push_back(row("hall", "cdp", 0, 0, 6, true, 4));
  h.rows[1].push_back(row("hall", "cdp", 0, 1, 100, false, 2));
  const auto results = summarize_sweep(h.cells, h.rows, quick_bootstrap());
  ASSERT_EQ(results.size(), 3u);
  EXPECT_EQ(results[0].cell, 0);
  EXPECT_EQ(results[1].cell, 1);
  EXPECT_EQ(results[1].map, "hall");  // maps in name order within a cell
  EXPECT_EQ(results[1].paired.pairs, 0);
  EXPECT_DOUBLE_EQ(results[1].cdp_sightings, 3);
  EXPECT_DOUBLE_EQ(results[1].cdp_catch_rate, 0.5);
  EXPECT_DOUBLE_EQ(results[1].distance_catch_rate, 0);
  EXPECT_EQ(results[2].map, "room");
  EXPECT_DOUBLE_EQ(results[2].paired.mean_difference, 3);  // unchanged by the other map

  // A cell without rows gives no result.
  h.rows[0].clear();
  const auto fewer = summarize_sweep(h.cells, h.rows, quick_bootstrap());
  ASSERT_EQ(fewer.size(), 2u);
  EXPECT_EQ(fewer[0].cell, 1);
}

// distance_catch_rate is Baseline 2's: rows of another method are not Baseline 2's catches.
TEST(SweepSummary, TheDistanceCatchRateCountsOnlyDistanceRows) {
  HandMade h = hand_made();
  h.rows[1].push_back(row("room", "random", 0, 0, 100, false));
  h.rows[1].push_back(row("room", "random", 1, 0, 100, false));
  const auto results = summarize_sweep(h.cells, h.rows, quick_bootstrap());
  ASSERT_EQ(results.size(), 2u);
  EXPECT_DOUBLE_EQ(results[1].distance_catch_rate, 1);
  EXPECT_DOUBLE_EQ(results[1].cdp_catch_rate, 1);
  EXPECT_DOUBLE_EQ(results[1].paired.mean_difference, 3);
}

// ---- Common random numbers ---------------------------------------------------------------------

// Two cells that differ in the seeker (the cone penalty) and the simulated hider (switching)
// meet the same start for the same seed.
TEST(SweepStarts, EveryCellPlaysTheSameStarts) {
  PolicyBankConfig bank;
  bank.rules = paper_rules();
  bank.rollouts_per_strategy = 20;
  bank.rollout_steps = 30;
  const auto env = Environment::build(
      parse_map(tiny_map_yaml({"................", "....TT.....B....", "................",
                               "........TT......", "................", ".h..........s..."},
                              {{"a", 0, 0}, {"b", 5, 15}, {"c", 2, 8}}),
                "tiny.yaml"),
      bank);
  SweepSettings base = paper_base();
  base.design = study_design(20);
  base.design.start.min_distance = 6;
  SweepSpec spec;
  spec.vary = {{"cone-penalty", {"0"}}, {"hider-switch", {"0.2"}}};
  const auto cells = make_sweep_cells(spec, base);
  ASSERT_EQ(cells.size(), 3u);
  ASSERT_EQ(cells[0].settings.seeker.rhp.cone_penalty, 4);
  ASSERT_EQ(cells[1].settings.seeker.rhp.cone_penalty, 0);

  std::set<std::pair<int, int>> starts;  // over the seeds: the draws do differ
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::vector<MatchState> first;
    for (const SweepCell& c : cells) {
      bool seen = false;
      run_episode(*env, "cdp", 1, seed, c.settings.seeker, c.settings.design,
                  [&](const Match& m, const SimulatedHider&, const SeekerController&) {
                    if (!seen) first.push_back(m.state());
                    seen = true;
                  });
    }
    ASSERT_EQ(first.size(), cells.size());
    for (std::size_t k = 1; k < first.size(); ++k) {
      EXPECT_EQ(first[k].hider, first[0].hider) << "cell " << k;
      EXPECT_EQ(first[k].seeker, first[0].seeker) << "cell " << k;
      EXPECT_EQ(first[k].step, 0);
    }
    starts.insert(
        {env->world->node_of(first[0].hider.cell), env->world->node_of(first[0].seeker.cell)});
  }
  EXPECT_GT(starts.size(), 1u);
}

}  // namespace
}  // namespace cdp
