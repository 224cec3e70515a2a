// The rules the paper leaves open (game/rules.hpp) and the study's design around them: each
// rule of the paper's set on a tiny map, the start draw, the simulated hider's departures from
// the bank, observation noise and the exploration's tie-break.

#include "cdp/game/rules.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "cdp/inference/environment.hpp"
#include "cdp/study/episode.hpp"
#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::tiny_map_yaml;
using testing::tiny_world;
using testing::TinySpot;

std::shared_ptr<const Environment> tiny_env(const std::vector<std::string>& rows,
                                            const std::vector<TinySpot>& spots,
                                            const Rules& rules) {
  PolicyBankConfig c;
  c.rules = rules;
  c.rollouts_per_strategy = 20;
  c.rollout_steps = 30;
  return Environment::build(parse_map(tiny_map_yaml(rows, spots), "tiny.yaml"), c);
}

TEST(Rules, TheNamedSets) {
  const Rules project = rules_named("project");
  EXPECT_EQ(project, Rules{});
  EXPECT_EQ(project.catch_rule, CatchRule::SameCellOrSwap);
  EXPECT_EQ(project.evasion, EvasionRule::Anywhere);
  EXPECT_FALSE(project.view_range_cells.has_value());
  const Rules paper = rules_named("paper");
  EXPECT_EQ(paper.catch_rule, CatchRule::SameCell);
  EXPECT_EQ(paper.evasion, EvasionRule::OnTheWay);
  ASSERT_TRUE(paper.view_range_cells.has_value());
  EXPECT_GE(*paper.view_range_cells, kUnlimitedRange);
  EXPECT_FALSE(paper.view_angle_degrees.has_value());  // the map's angle
  try {
    rules_named("strict");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'strict'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("project, paper"), std::string::npos);
  }
  EXPECT_EQ(parse_catch_rule(catch_rule_name(CatchRule::SameCell)), CatchRule::SameCell);
  EXPECT_EQ(parse_evasion_rule(evasion_rule_name(EvasionRule::OnTheWay)), EvasionRule::OnTheWay);
  EXPECT_THROW(parse_catch_rule("touch"), std::invalid_argument);
}

// A corridor 20 cells long with a wall across its far end's approach: the paper's unlimited
// range sees down the whole corridor, the project's 8 cells do not, and the wall stops both.
TEST(Rules, UnlimitedSightIsStoppedByWallsOnly) {
  const std::vector<std::string> rows{
      "......................",
      "................#.....",
      "......................",
  };
  const std::vector<TinySpot> spots{{"far", 0, 21}};
  const auto paper = tiny_env(rows, spots, paper_rules());
  const auto project = tiny_env(rows, spots, project_rules());
  const Pose viewer{{1, 0}, Heading::E};
  EXPECT_TRUE(paper->world->sees(viewer, {1, 15}));     // 15 cells down the corridor
  EXPECT_FALSE(project->world->sees(viewer, {1, 15}));  // beyond 8 cells
  EXPECT_FALSE(paper->world->sees(viewer, {1, 20}));    // behind the wall at column 16
  EXPECT_TRUE(paper->world->sees(viewer, {0, 20}));     // past it, along the open row
  EXPECT_FALSE(paper->world->sees(Pose{{1, 0}, Heading::W}, {1, 15}));  // behind the viewer
  EXPECT_GE(paper->world->map().field_of_view.range_cells, kUnlimitedRange);
  EXPECT_EQ(paper->world->map().field_of_view.angle_degrees, 90);
}

TEST(Rules, NoCatchOnASwapUnderThePapersCatchRule) {
  const auto w = tiny_world({".....", "....."});
  Match paper(w, {{0, 0}, Heading::E}, {{0, 1}, Heading::W}, 100, paper_rules());
  paper.step(Action::E, Action::W);  // they pass through each other
  EXPECT_EQ(paper.state().outcome, Outcome::Running);
  paper.step(Action::Stay, Action::E);  // the seeker steps back onto the hider
  EXPECT_EQ(paper.state().outcome, Outcome::Caught);
  Match project(w, {{0, 0}, Heading::E}, {{0, 1}, Heading::W}, 100, project_rules());
  project.step(Action::E, Action::W);
  EXPECT_EQ(project.state().outcome, Outcome::Caught);
  EXPECT_TRUE(is_catch<Cell>(CatchRule::SameCell, {0, 1}, {0, 2}, {0, 3}, {0, 2}));
  EXPECT_FALSE(is_catch<Cell>(CatchRule::SameCell, {0, 1}, {0, 2}, {0, 2}, {0, 1}));
  EXPECT_TRUE(is_catch<Cell>(CatchRule::SameCellOrSwap, {0, 1}, {0, 2}, {0, 2}, {0, 1}));
}

// A hider on its spot that sees the seeker: under the paper's rule it stays hidden, under the
// project's it flees; on its way, both evade.
TEST(Rules, AHiderAtItsSpotStaysUnderThePapersEvasionRule) {
  const auto w = tiny_world({".......", ".......", "......."}, {{"corner", 1, 0}});
  const Pose seeker{{1, 3}, Heading::W};
  const HiderObservation at_spot{{{1, 0}, Heading::E}, seeker, 1};
  HiderMemory m1, m2;
  EXPECT_EQ(HiderStrategy(w, 0, EvasionRule::OnTheWay).act(at_spot, m1), Action::Stay);
  EXPECT_TRUE(m1.seeker_estimate.has_value());  // it saw the seeker all the same
  EXPECT_NE(HiderStrategy(w, 0, EvasionRule::Anywhere).act(at_spot, m2), Action::Stay);
  const HiderObservation on_way{{{1, 1}, Heading::E}, seeker, 1};
  HiderMemory m3, m4;
  const Action a3 = HiderStrategy(w, 0, EvasionRule::OnTheWay).act(on_way, m3);
  const Action a4 = HiderStrategy(w, 0, EvasionRule::Anywhere).act(on_way, m4);
  EXPECT_EQ(a3, a4);
  EXPECT_EQ(a3, evasive_action(*w, Cell{1, 1}, seeker));
}

// The bank's evasive-step table covers the unlimited range (cut to the grid) and gives the
// computed step everywhere.
TEST(Rules, TheEvasionTableUnderUnlimitedRangeIsTheComputedStep) {
  const auto env = tiny_env({"..........", "...TT.....", "......B...", ".........."},
                            {{"a", 0, 0}, {"b", 3, 9}}, paper_rules());
  const World& w = *env->world;
  for (int h = 0; h < w.node_count(); ++h) {
    for (int s = 0; s < w.node_count(); ++s) {
      for (int hd = 0; hd < kHeadingCount; ++hd) {
        ASSERT_EQ(env->bank->evasive_step(h, s, static_cast<Heading>(hd)),
                  evasive_action(w, h, s, static_cast<Heading>(hd)));
      }
    }
  }
}

// ---- The start draw ---------------------------------------------------------------------------

const std::vector<std::string> kHall{
    "................", "....TT.....B....", "................",
    "........TT......", "................", ".h..........s...",
};

TEST(Starts, DrawnOverTheMapDistinctOutOfViewAndApart) {
  const auto w = tiny_world(kHall, {{"a", 0, 0}, {"b", 5, 15}});
  StartRule rule;
  rule.whole_map = true;
  rule.min_distance = 6;
  Rng rng(3);
  std::set<std::pair<int, int>> cells;
  for (int k = 0; k < 400; ++k) {
    const auto [h, s] = draw_start(*w, rng, rule);
    ASSERT_NE(h.cell, s.cell);
    ASSERT_GE(w->distance(h.cell, s.cell), 6);
    ASSERT_FALSE(w->sees(h, s.cell));
    ASSERT_FALSE(w->sees(s, h.cell));
    cells.insert({w->node_of(h.cell), w->node_of(s.cell)});
  }
  // Spread over the map, not the two one-cell spawn areas.
  EXPECT_GT(cells.size(), 300u);
  // The game's own rule keeps to the spawn areas.
  const auto [h, s] = draw_start(*w, rng, StartRule{});
  EXPECT_EQ(h.cell, (Cell{5, 1}));
  EXPECT_EQ(s.cell, (Cell{5, 12}));
}

// A person's hider faces the way that shows most of the floor, still out of the seeker's view.
TEST(Starts, APersonsHiderFacesTheMostOpenWay) {
  const auto w = tiny_world({"............", "............", "............", "............"},
                            {{"a", 0, 0}, {"b", 3, 11}});
  StartRule open;
  open.whole_map = true;
  open.hider_faces_open = true;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    Rng a(seed);
    const auto [h, s] = draw_start(*w, a, open);
    const int node = w->node_of(h.cell);
    int most = 0;
    for (int k = 0; k < kHeadingCount; ++k)
      most = std::max(most, w->visibility().visible(node, static_cast<Heading>(k)).count());
    EXPECT_EQ(w->visibility().visible(node, h.heading).count(), most) << "seed " << seed;
    // Still out of each other's view, with the heading it faces.
    EXPECT_FALSE(w->sees(h, s.cell)) << "seed " << seed;
    EXPECT_FALSE(w->sees(s, h.cell)) << "seed " << seed;
  }
}

TEST(Starts, AnImpossibleDistanceIsAClearError) {
  const auto w = tiny_world({"....", "...."});
  Rng rng(1);
  try {
    draw_start(*w, rng, StartRule{true, 50, false});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'tiny'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("50 steps"), std::string::npos);
  }
}

TEST(Starts, EveryMethodMeetsTheSameStart) {
  const auto env = tiny_env(kHall, {{"a", 0, 0}, {"b", 5, 15}, {"c", 2, 8}}, paper_rules());
  EpisodeDesign design = study_design(20);
  design.start.min_distance = 6;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    std::map<std::string, MatchState> first;
    for (const std::string method : {"cdp", "distance", "random"}) {
      bool seen = false;
      run_episode(*env, method, 1, seed, {}, design,
                  [&](const Match& m, const SimulatedHider&, const SeekerController&) {
                    if (!seen) first[method] = m.state();
                    seen = true;
                  });
    }
    EXPECT_EQ(first["cdp"].hider, first["distance"].hider);
    EXPECT_EQ(first["cdp"].seeker, first["distance"].seeker);
    EXPECT_EQ(first["cdp"].hider, first["random"].hider);
    EXPECT_EQ(first["cdp"].seeker, first["random"].seeker);
  }
}

// ---- The simulated hider ----------------------------------------------------------------------

TEST(SimulatedHider, ASwitchingHiderReallySwitches) {
  const auto w = tiny_world(kHall, {{"a", 0, 0}, {"b", 5, 15}, {"c", 2, 8}});
  const auto strategies = make_strategies(w);
  HiderModel model;
  model.switch_probability = 0.2;
  SimulatedHider hider(strategies, 0, model, 7);
  std::set<int> followed;
  Pose self{{4, 4}, Heading::E};
  int changes = 0, previous = hider.strategy_index();
  for (int t = 0; t < 500; ++t) {
    const Action a = hider.act({self, std::nullopt, t});
    // Its move is the strategy it follows now.
    ASSERT_EQ(
        a, strategies[static_cast<std::size_t>(hider.strategy_index())].unseen_action(self.cell));
    changes += hider.strategy_index() != previous;
    previous = hider.strategy_index();
    followed.insert(hider.strategy_index());
    self = Grid::apply(self, a);
  }
  EXPECT_EQ(changes, hider.switches());  // a switch always goes to another strategy
  EXPECT_GT(hider.switches(), 70);       // about 100 expected
  EXPECT_LT(hider.switches(), 130);
  EXPECT_EQ(followed.size(), 3u);
  // Without a model it never switches.
  SimulatedHider still(strategies, 2, HiderModel{}, 7);
  for (int t = 0; t < 100; ++t) still.act({{{4, 4}, Heading::E}, std::nullopt, t});
  EXPECT_EQ(still.strategy_index(), 2);
  EXPECT_THROW(SimulatedHider(strategies, 3, HiderModel{}, 1), std::invalid_argument);
  EXPECT_THROW(SimulatedHider(strategies, 0, HiderModel{1.5, 0}, 1), std::invalid_argument);
}

TEST(SimulatedHider, ANoisyHiderTakesRandomLegalMoves) {
  const auto w = tiny_world(kHall, {{"a", 0, 0}});
  const auto strategies = make_strategies(w);
  HiderModel model;
  model.random_moves = 0.5;
  SimulatedHider hider(strategies, 0, model, 11);
  const Pose self{{2, 6}, Heading::E};  // always the same cell: the strategy's move is fixed
  const Action planned = strategies[0].unseen_action(self.cell);
  std::map<Action, int> counts;
  for (int t = 0; t < 900; ++t) ++counts[hider.act({self, std::nullopt, t})];
  // Half the steps the planned move, the other half spread over the legal actions (one of
  // which is the planned move again; a table blocks one of the nine here).
  int legal = 0;
  for (Action a : kAllActions) legal += w->grid().is_legal(self.cell, a);
  ASSERT_EQ(legal, 8);
  EXPECT_NEAR(counts[planned], 900 * (0.5 + 0.5 / legal), 60);
  EXPECT_EQ(counts.size(), 8u);
  const Pose corner{{0, 0}, Heading::E};
  for (int t = 0; t < 100; ++t)
    ASSERT_TRUE(w->grid().is_legal(corner.cell, hider.act({corner, std::nullopt, t})));
}

// ---- Observation noise ------------------------------------------------------------------------

TEST(Rules, ObservationNoiseMovesAPoseOneCellNeverOntoTheObserver) {
  const auto w = tiny_world({".....", ".....", "....."});
  double r = 0;
  const Pose truth{{1, 1}, Heading::N};
  Rng rng(5);
  EXPECT_EQ(observed_pose(*w, r, truth, {1, 2}, rng), truth);  // no noise: the truth
  r = 1;
  std::set<std::pair<int, int>> seen;
  for (int k = 0; k < 400; ++k) {
    const Pose p = observed_pose(*w, r, truth, {1, 2}, rng);
    ASSERT_EQ(p.heading, truth.heading);
    ASSERT_EQ(std::max(std::abs(p.cell.row - 1), std::abs(p.cell.col - 1)), 1);
    ASSERT_NE(p.cell, (Cell{1, 2}));
    seen.insert({p.cell.row, p.cell.col});
  }
  EXPECT_EQ(seen.size(), 7u);  // the eight neighbours but the observer's cell
  r = 0.25;
  int off = 0;
  for (int k = 0; k < 2000; ++k) off += observed_pose(*w, r, truth, {1, 2}, rng) != truth;
  EXPECT_NEAR(off, 500, 80);
}

// ---- Exploration among equally likely spots ---------------------------------------------------

// Under the uniform belief at the start, the exploring seeker heads for the nearest spot by
// default, for the first in the file with `order`.
TEST(Exploration, TiesGoToTheNearestSpotNotTheFilesFirst) {
  const auto env = tiny_env({"..........", "..........", ".........."},
                            {{"far", 0, 0}, {"near", 2, 8}}, project_rules());
  const SeekerObservation obs{{{2, 5}, Heading::E}, std::nullopt, 0};
  Rng rng(1);
  SeekerConfig nearest;
  const auto a = make_seeker("distance", *env->bank, *env->cdp, nearest)->act(obs, rng);
  EXPECT_EQ(a, env->world->step_towards({2, 5}, {2, 8}));
  SeekerConfig order;
  order.explore_ties = ExploreTies::Order;
  const auto b = make_seeker("distance", *env->bank, *env->cdp, order)->act(obs, rng);
  EXPECT_EQ(b, env->world->step_towards({2, 5}, {0, 0}));
  // A drawn tie-break reaches both spots first over seeds, and keeps its target once drawn.
  SeekerConfig random;
  random.explore_ties = ExploreTies::Random;
  std::set<Action> firsts;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Rng r(seed);
    auto seeker = make_seeker("cdp", *env->bank, *env->cdp, random);
    const Action first = seeker->act(obs, r);
    firsts.insert(first);
    Pose at = Grid::apply(obs.self, first);
    const Cell goal = first == env->world->step_towards({2, 5}, {2, 8}) ? Cell{2, 8} : Cell{0, 0};
    for (int t = 1; t < 3; ++t) {
      const Action next = seeker->act({at, std::nullopt, t}, r);
      ASSERT_EQ(next, env->world->step_towards(at.cell, goal)) << "seed " << seed;
      at = Grid::apply(at, next);
    }
  }
  EXPECT_EQ(firsts.size(), 2u);
  EXPECT_THROW(parse_explore_ties("closest"), std::invalid_argument);
}

}  // namespace
}  // namespace cdp
