// Critical Decision Points (Eq. 1, IV.B): strategy_div on a cell is the number of distinct
// actions the strategies take there when the hider sees no seeker, and the cell is critical when
// it is >= theta. Counted here by hand on tiny maps, from the documented way to a spot
// (World::step_towards): a first move of a shortest path; straight before diagonal; then the end
// nearest to the spot in a straight line; then action order (Stay, E, NE, N, NW, W, SW, S, SE);
// Stay on the strategy's own spot.

#include "cdp/inference/cdp_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "cdp/inference/environment.hpp"
#include "cdp/io/map_file.hpp"
#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::tiny_world;

PolicyBankConfig cheap() {
  PolicyBankConfig c;
  c.rollouts_per_strategy = 5;
  c.rollout_steps = 10;
  return c;
}

// The divergence of every cell as text, '#' where the cell is not playable.
std::vector<std::string> divergence_rows(const World& w, const CdpMap& m) {
  std::vector<std::string> rows;
  for (int r = 0; r < w.grid().rows(); ++r) {
    std::string line;
    for (int c = 0; c < w.grid().cols(); ++c) {
      const int v = w.node_of({r, c});
      line += v < 0 ? '#' : static_cast<char>('0' + m.divergence(v));
    }
    rows.push_back(line);
  }
  return rows;
}

std::set<Cell> critical_cells(const World& w, const CdpMap& m) {
  std::set<Cell> out;
  for (int v : m.critical_nodes()) out.insert(w.cell_of(v));
  return out;
}

// A plus of one-wide corridors, arms of three cells; spots at the ends of the north, east and
// south arms, and one cell short of the west end, so that (3,0) is a dead end behind a spot.
//
//        col 0123456
//   row 0    ###N###      N north (0,3)   E east (3,6)   S south (6,3)   W west (3,1)
//   row 1    ###.###
//   row 2    ###.###      Every move is straight (a diagonal would cut a wall corner).
//   row 3    .W.....      On the north arm: north goes N (Stay on its spot), all others S:
//   row 4    ###.###      2 actions. Likewise on every arm. In the centre (3,3) each goes its
//   row 5    ###.###      own way, N, E, S, W: 4. At (3,0), behind the west spot, all four go E
//   row 6    ###S###      (west to reach its spot, the others through it): 1.
const std::vector<std::string> kPlus{
    "###.###", "###.###", "###.###", ".......", "###.###", "###.###", "###.###",
};
const std::vector<testing::TinySpot> kPlusSpots{
    {"north", 0, 3}, {"east", 3, 6}, {"south", 6, 3}, {"west", 3, 1}};

TEST(CdpMap, PlusCorridorCountedByHand) {
  const auto w = tiny_world(kPlus, kPlusSpots);
  const PolicyBank bank(w, cheap());
  const CdpMap m(bank);
  EXPECT_EQ(m.theta(), kPaperTheta);
  EXPECT_EQ(m.node_count(), 13);
  EXPECT_EQ(divergence_rows(*w, m), (std::vector<std::string>{
                                        "###2###",
                                        "###2###",
                                        "###2###",
                                        "1224222",
                                        "###2###",
                                        "###2###",
                                        "###2###",
                                    }));
  // The actions behind the counts, in the centre and on the arms.
  const int centre = w->node_of({3, 3});
  EXPECT_EQ(bank.unseen_action(0, centre), Action::N);
  EXPECT_EQ(bank.unseen_action(1, centre), Action::E);
  EXPECT_EQ(bank.unseen_action(2, centre), Action::S);
  EXPECT_EQ(bank.unseen_action(3, centre), Action::W);
  EXPECT_EQ(bank.unseen_action(0, w->node_of({0, 3})), Action::Stay);
  EXPECT_EQ(bank.unseen_action(1, w->node_of({0, 3})), Action::S);
  EXPECT_EQ(bank.unseen_action(3, w->node_of({3, 0})), Action::E);
  // theta = 4 (the paper's): the crossing alone.
  EXPECT_EQ(critical_cells(*w, m), (std::set<Cell>{{3, 3}}));
  EXPECT_TRUE(m.critical(centre));
  EXPECT_FALSE(m.critical(w->node_of({2, 3})));
}

TEST(CdpMap, ThetaChangesTheSet) {
  const auto w = tiny_world(kPlus, kPlusSpots);
  const PolicyBank bank(w, cheap());
  EXPECT_EQ(CdpMap(bank, 1).critical_nodes().size(), 13u);  // every cell
  EXPECT_EQ(CdpMap(bank, 2).critical_nodes().size(), 12u);  // all but the dead end (3,0)
  EXPECT_FALSE(CdpMap(bank, 2).critical(w->node_of({3, 0})));
  EXPECT_EQ(critical_cells(*w, CdpMap(bank, 3)), (std::set<Cell>{{3, 3}}));
  EXPECT_EQ(critical_cells(*w, CdpMap(bank, 4)), (std::set<Cell>{{3, 3}}));
  EXPECT_TRUE(CdpMap(bank, 5).critical_nodes().empty());  // more than there are strategies
  EXPECT_TRUE(CdpMap(bank, 9).critical_nodes().empty());
  // theta does not change the counts.
  for (int v = 0; v < w->node_count(); ++v)
    EXPECT_EQ(CdpMap(bank, 1).divergence(v), CdpMap(bank, 5).divergence(v));
}

TEST(CdpMap, GradedIsTheNormalisedEntropyOfTheActions) {
  const auto w = tiny_world(kPlus, kPlusSpots);
  const PolicyBank bank(w, cheap());
  const CdpMap m(bank);
  // All agree at the dead end: 0. All differ in the centre: log 4 / log 4 = 1. On the arms one
  // strategy against three: (1/4 log 4 + 3/4 log 4/3) / log 4.
  EXPECT_EQ(m.graded(w->node_of({3, 0})), 0.0);
  EXPECT_NEAR(m.graded(w->node_of({3, 3})), 1.0, 1e-12);
  const double arm = (0.25 * std::log(4.0) + 0.75 * std::log(4.0 / 3.0)) / std::log(4.0);
  for (Cell c : {Cell{0, 3}, Cell{2, 3}, Cell{3, 1}, Cell{3, 2}, Cell{3, 5}, Cell{6, 3}}) {
    EXPECT_NEAR(m.graded(w->node_of(c)), arm, 1e-12);
  }
}

// An open 5 x 5 room with a spot in each corner. With no obstacles a shortest path to a spot
// d_r rows and d_c columns away is max(|d_r|, |d_c|) long, and the rules give: the straight
// move along the larger offset when |d_r| != |d_c| (the diagonal would be as short, but straight
// goes first), the diagonal when |d_r| == |d_c|. So on the room's two diagonals every strategy
// goes its own way (4), and elsewhere two of them share a straight move (3). For example at
// (0,1): nw W, ne E, sw S (4 rows, 1 column: straight south), se S (4 rows, 3 columns): 3.
// At (1,1): nw NW, ne E, sw S, se SE: 4.
TEST(CdpMap, OpenRoomCountedByHand) {
  const auto w = tiny_world({".....", ".....", ".....", ".....", "....."},
                            {{"nw", 0, 0}, {"ne", 0, 4}, {"sw", 4, 0}, {"se", 4, 4}});
  const PolicyBank bank(w, cheap());
  const CdpMap m(bank);
  EXPECT_EQ(divergence_rows(*w, m), (std::vector<std::string>{
                                        "43334",
                                        "34343",
                                        "33433",
                                        "34343",
                                        "43334",
                                    }));
  // Straight before diagonal: at (0,1) the south-west strategy goes S, not SW; at (1,0) the
  // north-east strategy goes E, not NE.
  EXPECT_EQ(bank.unseen_action(2, w->node_of({0, 1})), Action::S);
  EXPECT_EQ(bank.unseen_action(1, w->node_of({1, 0})), Action::E);
  EXPECT_EQ(bank.unseen_action(3, w->node_of({1, 1})), Action::SE);
  EXPECT_EQ(
      critical_cells(*w, m),
      (std::set<Cell>{{0, 0}, {0, 4}, {1, 1}, {1, 3}, {2, 2}, {3, 1}, {3, 3}, {4, 0}, {4, 4}}));
  // Graded: 1 on the diagonals; counts (2, 1, 1) elsewhere: 1.5 log 2 / log 4 = 0.75.
  EXPECT_NEAR(m.graded(w->node_of({2, 2})), 1.0, 1e-12);
  EXPECT_NEAR(m.graded(w->node_of({0, 1})), 0.75, 1e-12);
}

// Two rings around a wall, where two ways to a spot are equally short and both straight.
//
//   ring A (3 x 3)      From (0,0) to se (2,2): E to (0,1) or S to (1,0), both 3 steps from it
//     . . ne             and both sqrt(5) in a straight line: action order, E. From (2,0) to
//     . # .              ne (0,2): E or N, equal again: E. So at (0,0) and (2,0) both strategies
//     . . se             go E: 1; where they part, 2.
//
//   ring B (4 x 3)      From (0,0) to se (3,2), 5 steps either way: E to (0,1) (3 rows, 1 column
//     . . ne             from it, squared 10) or S to (1,0) (2 and 2, squared 8): nearest in a
//     . # .              straight line, S, although E comes first in action order; ne goes E: 2.
//     . # .              From (3,0) to ne (0,2): N to (2,0) (8) before E to (3,1) (10): N, while
//     . . se             se goes E: 2.
TEST(CdpMap, TiesBetweenStraightMovesRingsCountedByHand) {
  const auto a = tiny_world({"...", ".#.", "..."}, {{"se", 2, 2}, {"ne", 0, 2}});
  const PolicyBank bank_a(a, cheap());
  const CdpMap ma(bank_a, 2);
  EXPECT_EQ(divergence_rows(*a, ma), (std::vector<std::string>{"112", "2#2", "112"}));
  EXPECT_EQ(bank_a.unseen_action(0, a->node_of({0, 0})), Action::E);
  EXPECT_EQ(bank_a.unseen_action(1, a->node_of({2, 0})), Action::E);
  EXPECT_EQ(bank_a.unseen_action(0, a->node_of({1, 0})), Action::S);
  EXPECT_EQ(critical_cells(*a, ma), (std::set<Cell>{{0, 2}, {1, 0}, {1, 2}, {2, 2}}));

  const auto b = tiny_world({"...", ".#.", ".#.", "..."}, {{"se", 3, 2}, {"ne", 0, 2}});
  const PolicyBank bank_b(b, cheap());
  const CdpMap mb(bank_b, 2);
  EXPECT_EQ(divergence_rows(*b, mb), (std::vector<std::string>{"212", "2#2", "2#2", "212"}));
  EXPECT_EQ(bank_b.unseen_action(0, b->node_of({0, 0})), Action::S);
  EXPECT_EQ(bank_b.unseen_action(1, b->node_of({3, 0})), Action::N);
}

TEST(CdpMap, OnEveryShippedMapTheSetIsTheCellsAtOrAboveTheta) {
  for (const auto& file : list_map_files(CDP_MAPS_DIR)) {
    SCOPED_TRACE(file.stem().string());
    const auto w = World::build(load_map_file(file));
    const PolicyBank bank(w, cheap());
    const int n = bank.size();
    for (int theta = 1; theta <= kActionCount + 1; ++theta) {
      const CdpMap m(bank, theta);
      ASSERT_EQ(m.node_count(), w->node_count());
      std::vector<int> expected;
      for (int v = 0; v < w->node_count(); ++v) {
        // The count, redone from the bank's actions.
        std::set<Action> distinct;
        for (int i = 0; i < n; ++i) distinct.insert(bank.unseen_action(i, v));
        ASSERT_EQ(m.divergence(v), static_cast<int>(distinct.size())) << "node " << v;
        ASSERT_GE(m.divergence(v), 1);
        ASSERT_LE(m.divergence(v), std::min(n, kActionCount));
        ASSERT_EQ(m.critical(v), m.divergence(v) >= theta);
        if (m.divergence(v) >= theta) expected.push_back(v);
        // Graded: in [0, 1], 0 exactly where all agree, 1 where all differ.
        const double g = m.graded(v);
        ASSERT_GE(g, 0.0);
        ASSERT_LE(g, 1.0 + 1e-12);
        ASSERT_EQ(g == 0.0, m.divergence(v) == 1) << "node " << v << " graded " << g;
        if (m.divergence(v) == n && n <= kActionCount) {
          ASSERT_NEAR(g, 1.0, 1e-12);
        }
      }
      EXPECT_EQ(m.critical_nodes(), expected) << "theta " << theta;  // in node order
    }
  }
}

TEST(CdpMap, TheMediumRoomHasTheSparseCriticalPointsTheDocsState) {
  // docs/game.md: with straight moves first, 121 of the medium room's 399 cells are CDPs at
  // theta = 4.
  const auto env = Environment::build(
      load_map_file(std::string(CDP_MAPS_DIR) + "/medium-dense-room.yaml"), cheap());
  EXPECT_EQ(env->cdp->node_count(), 399);
  EXPECT_EQ(env->cdp->critical_nodes().size(), 121u);
  EXPECT_EQ(env->cdp->theta(), kPaperTheta);
}

TEST(CdpMap, OneStrategyHasNoDivergence) {
  const auto w = tiny_world({".....", "....."}, {{"only", 0, 0}});
  const PolicyBank bank(w, cheap());
  const CdpMap m(bank, 1);
  for (int v = 0; v < w->node_count(); ++v) {
    EXPECT_EQ(m.divergence(v), 1);
    EXPECT_EQ(m.graded(v), 0.0);
  }
  EXPECT_TRUE(CdpMap(bank, 2).critical_nodes().empty());
}

TEST(CdpMap, RejectsThetaBelowOne) {
  const auto w = tiny_world(kPlus, kPlusSpots);
  const PolicyBank bank(w, cheap());
  EXPECT_THROW(CdpMap(bank, 0), std::invalid_argument);
  EXPECT_THROW(CdpMap(bank, -4), std::invalid_argument);
}

}  // namespace
}  // namespace cdp
