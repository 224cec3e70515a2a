// The policy bank (paper III "Problem Definition", IV.A "Policy Bank", Eq. 3's P(s | pi)): one
// strategy per hiding spot, the strategies' unseen actions for Eq. 1, and the smoothed visitation
// tables gathered from rollouts.

#include "cdp/inference/policy_bank.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "cdp/io/map_file.hpp"
#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::tiny_world;

// A straight corridor, one cell wide, with a spot at each end: "west" at column 0, "east" at
// column 13. Walls above and below, so the only moves are E, W and Stay.
const std::vector<std::string> kCorridor{
    "##############",
    "..............",
    "##############",
};
constexpr int kWest = 0, kEast = 1;

std::shared_ptr<const World> corridor() {
  return tiny_world(kCorridor, {{"west", 1, 0}, {"east", 1, 13}});
}

PolicyBankConfig small_config(std::uint64_t seed = 7) {
  PolicyBankConfig c;
  c.rollouts_per_strategy = 60;
  c.rollout_steps = 60;
  c.seed = seed;
  return c;
}

std::vector<std::filesystem::path> shipped_maps() { return list_map_files(CDP_MAPS_DIR); }

TEST(PolicyBank, OneStrategyPerSpotInTheMapsOrder) {
  for (const auto& file : shipped_maps()) {
    SCOPED_TRACE(file.stem().string());
    const auto w = World::build(load_map_file(file));
    const PolicyBank bank(w, small_config());
    ASSERT_EQ(bank.size(), static_cast<int>(w->map().hiding_spots.size()));
    ASSERT_EQ(static_cast<int>(bank.strategies().size()), bank.size());
    for (int i = 0; i < bank.size(); ++i) {
      EXPECT_EQ(bank.strategy(i).spot_index(), i);
      EXPECT_EQ(bank.strategy(i).name(), w->map().hiding_spots[static_cast<std::size_t>(i)].name);
    }
    EXPECT_EQ(&bank.world(), w.get());
    EXPECT_EQ(bank.state_count(), w->node_count() * kHeadingCount);
    EXPECT_EQ(bank.visit_totals().size(), bank.size());
    EXPECT_GT(bank.reached_states(), 0);
    EXPECT_LE(bank.reached_states(), bank.state_count());
  }
}

TEST(PolicyBank, UnseenActionIsTheStrategysActionOnEveryNode) {
  for (const auto& file : shipped_maps()) {
    SCOPED_TRACE(file.stem().string());
    const auto w = World::build(load_map_file(file));
    const PolicyBank bank(w, small_config());
    for (int i = 0; i < bank.size(); ++i) {
      const HiderStrategy fresh(w, i);  // built apart from the bank
      for (int v = 0; v < w->node_count(); ++v) {
        const Cell c = w->cell_of(v);
        const Action a = bank.unseen_action(i, v);
        ASSERT_EQ(a, fresh.unseen_action(c)) << "strategy " << i << " node " << v;
        ASSERT_EQ(a, bank.strategy(i).unseen_action(c));
        // ... which is the way to the spot, or Stay on it.
        ASSERT_EQ(a, w->step_towards(c, fresh.spot().cell));
        // The tree does the same whatever the hider's heading when it sees no seeker.
        for (int h = 0; h < kHeadingCount; ++h) {
          HiderMemory none;
          ASSERT_EQ(fresh.act({{c, static_cast<Heading>(h)}, std::nullopt, 0}, none), a);
        }
      }
    }
  }
}

// The table of evasive steps holds evasive_action for every hider node, seeker node and heading
// within its square, and evasive_step computes the rest: the same step everywhere.
TEST(PolicyBank, EvasiveStepIsEvasiveActionEverywhere) {
  for (const char* name : {"small-dense-room", "crossroad"}) {
    SCOPED_TRACE(name);
    const auto w = World::build(
        load_map_file(std::filesystem::path(CDP_MAPS_DIR) / (std::string(name) + ".yaml")));
    const PolicyBank bank(w, small_config());
    long compared = 0, differ_by_heading = 0;
    for (int v = 0; v < w->node_count(); ++v) {
      for (int s = 0; s < w->node_count(); ++s) {
        const Action first = bank.evasive_step(v, s, Heading::E);
        for (int h = 0; h < kHeadingCount; ++h) {
          const Action a = bank.evasive_step(v, s, static_cast<Heading>(h));
          ASSERT_EQ(a, evasive_action(*w, v, s, static_cast<Heading>(h)))
              << "hider " << v << " seeker " << s << " heading " << h;
          differ_by_heading += a != first;
          ++compared;
        }
      }
    }
    EXPECT_GT(differ_by_heading, 0);  // the seeker's heading matters, and the table keeps it
    EXPECT_EQ(compared, static_cast<long>(w->node_count()) * w->node_count() * kHeadingCount);
  }
}

TEST(PolicyBank, VisitsConcentrateOnEachStrategysOwnPath) {
  // A short sight (2 cells): evasions are brief, and what the counts show is the way to each
  // spot. (With the default 8 cells, see the next test, a seeker chasing a hider down the
  // corridor pushes it to the far end, and evasions dominate the counts near the ends.)
  const auto w = tiny_world(kCorridor, {{"west", 1, 0}, {"east", 1, 13}}, 90, 2);
  const PolicyBank bank(w);
  ASSERT_EQ(bank.size(), 2);
  // Heading west on its way west is what the west strategy does; the east strategy faces west
  // only while it evades. And the other way round.
  for (int col = 1; col <= 12; ++col) {
    SCOPED_TRACE("column " + std::to_string(col));
    const int west_bound = bank.state_index({{1, col}, Heading::W});
    const int east_bound = bank.state_index({{1, col}, Heading::E});
    EXPECT_GT(bank.visits(west_bound, kWest), bank.visits(west_bound, kEast));
    EXPECT_GT(bank.visits(east_bound, kEast), bank.visits(east_bound, kWest));
    // And so the likelihoods: a hider seen heading west is more likely going west.
    EXPECT_GT(bank.log_state_likelihood({{1, col}, Heading::W})(kWest),
              bank.log_state_likelihood({{1, col}, Heading::W})(kEast));
    EXPECT_GT(bank.log_state_likelihood({{1, col}, Heading::E})(kEast),
              bank.log_state_likelihood({{1, col}, Heading::E})(kWest));
  }
  // Each strategy spends most of its time at its own spot, facing the way it came in.
  const int at_west = bank.state_index({{1, 0}, Heading::W});
  const int at_east = bank.state_index({{1, 13}, Heading::E});
  EXPECT_GT(bank.visits(at_west, kWest), 10 * bank.visits(at_west, kEast) + 10);
  EXPECT_GT(bank.visits(at_east, kEast), 10 * bank.visits(at_east, kWest) + 10);
  // Diagonal headings are impossible in a one-wide corridor away from the ends (where a hider
  // that starts facing north may stay): no visits at all.
  for (int col = 1; col <= 12; ++col) {
    for (Heading h : {Heading::NE, Heading::N, Heading::NW, Heading::SW, Heading::S, Heading::SE}) {
      for (int i = 0; i < bank.size(); ++i)
        EXPECT_EQ(bank.visits(bank.state_index({{1, col}, h}), i), 0.0);
    }
  }
  // Every step of every rollout is counted once.
  const Eigen::RowVectorXd totals = bank.visit_totals();
  for (int i = 0; i < bank.size(); ++i) {
    EXPECT_GT(totals(i), 0);
    EXPECT_LE(totals(i),
              PolicyBankConfig{}.rollouts_per_strategy * PolicyBankConfig{}.rollout_steps);
  }
}

TEST(PolicyBank, WithTheDefaultSightTheCountsStillFavourTheOwnWayOverall) {
  // The default cone of 8 cells: summed over the corridor, heading west is still mostly the west
  // strategy, and each spot mostly its own strategy. Cell by cell it is not so: near the west
  // end a hider heading west is more often an east hider that a seeker chased there (seed
  // 20240501: at column 1, 337 visits heading west under the east strategy, 109 under the west
  // one), so a sighting there favours the wrong strategy. That is the state-visitation
  // likelihood of Eq. 3 at work, not a fault of the bank.
  const auto w = corridor();
  const PolicyBank bank(w);
  double west_w = 0, west_e = 0, east_e = 0, east_w = 0;
  for (int col = 1; col <= 12; ++col) {
    west_w += bank.visits(bank.state_index({{1, col}, Heading::W}), kWest);
    west_e += bank.visits(bank.state_index({{1, col}, Heading::W}), kEast);
    east_e += bank.visits(bank.state_index({{1, col}, Heading::E}), kEast);
    east_w += bank.visits(bank.state_index({{1, col}, Heading::E}), kWest);
  }
  EXPECT_GT(west_w, west_e);
  EXPECT_GT(east_e, east_w);
  const int at_west = bank.state_index({{1, 0}, Heading::W});
  const int at_east = bank.state_index({{1, 13}, Heading::E});
  EXPECT_GT(bank.visits(at_west, kWest), 2 * bank.visits(at_west, kEast));
  EXPECT_GT(bank.visits(at_east, kEast), 2 * bank.visits(at_east, kWest));
}

TEST(PolicyBank, StateActionCountsFollowTheStrategy) {
  // P(a | s, pi): on the corridor's middle cell, heading west, the west strategy's most likely
  // action is to keep going west; heading east, the east strategy's is to keep going east.
  const auto w = corridor();
  const PolicyBank bank(w, small_config());
  const Pose p{{1, 6}, Heading::W};
  int best = 0;
  for (int a = 1; a < kActionCount; ++a) {
    if (bank.log_action_likelihood(p, static_cast<Action>(a))(kWest) >
        bank.log_action_likelihood(p, static_cast<Action>(best))(kWest)) {
      best = a;
    }
  }
  EXPECT_EQ(static_cast<Action>(best), Action::W);
  const Pose q{{1, 6}, Heading::E};
  EXPECT_GT(bank.log_action_likelihood(q, Action::E)(kEast),
            bank.log_action_likelihood(q, Action::W)(kEast));
}

TEST(PolicyBank, LikelihoodsAreFiniteAndNormalised) {
  for (const auto& file : shipped_maps()) {
    SCOPED_TRACE(file.stem().string());
    const auto w = World::build(load_map_file(file));
    const PolicyBank bank(w, small_config());
    const int n = bank.size();
    Eigen::VectorXd state_mass = Eigen::VectorXd::Zero(n);
    for (int v = 0; v < w->node_count(); ++v) {
      for (int h = 0; h < kHeadingCount; ++h) {
        const Pose p{w->cell_of(v), static_cast<Heading>(h)};
        ASSERT_EQ(bank.state_index(p), v * kHeadingCount + h);
        const Eigen::VectorXd ls = bank.log_state_likelihood(p);
        ASSERT_EQ(ls.size(), n);
        Eigen::VectorXd action_mass = Eigen::VectorXd::Zero(n);
        for (int i = 0; i < n; ++i) {
          // Smoothing: never log 0, never more than certainty.
          ASSERT_TRUE(std::isfinite(ls(i)))
              << "node " << v << " heading " << h << " strategy " << i;
          ASSERT_LT(ls(i), 0.0);
          state_mass(i) += std::exp(ls(i));
        }
        for (Action a : kAllActions) {
          const Eigen::VectorXd la = bank.log_action_likelihood(p, a);
          ASSERT_EQ(la.size(), n);
          for (int i = 0; i < n; ++i) {
            ASSERT_TRUE(std::isfinite(la(i)));
            ASSERT_LT(la(i), 0.0);
            action_mass(i) += std::exp(la(i));
          }
        }
        for (int i = 0; i < n; ++i)
          ASSERT_NEAR(action_mass(i), 1.0, 1e-9) << "node " << v << " heading " << h;
      }
    }
    // Each strategy's P(s | pi) is a distribution over all states.
    for (int i = 0; i < n; ++i) EXPECT_NEAR(state_mass(i), 1.0, 1e-9) << "strategy " << i;
  }
}

TEST(PolicyBank, AdditiveSmoothingByThePseudoCount) {
  const auto w = corridor();
  for (double a : {1.0, 0.25}) {
    PolicyBankConfig c = small_config();
    c.pseudo_count = a;
    const PolicyBank bank(w, c);
    const int states = w->node_count() * kHeadingCount;
    for (int i = 0; i < bank.size(); ++i) {
      const double total = bank.visit_totals()(i);
      for (int v = 0; v < w->node_count(); ++v) {
        for (int h = 0; h < kHeadingCount; ++h) {
          const Pose p{w->cell_of(v), static_cast<Heading>(h)};
          const double count = bank.visits(bank.state_index(p), i);
          EXPECT_NEAR(bank.log_state_likelihood(p)(i), std::log((count + a) / (total + a * states)),
                      1e-12);
        }
      }
      // An unvisited state (a diagonal heading in the corridor) gets exactly the pseudo-count.
      EXPECT_NEAR(bank.log_state_likelihood({{1, 5}, Heading::N})(i),
                  std::log(a / (total + a * states)), 1e-12);
    }
  }
}

// Every state's counts, states x strategies.
PolicyBank::Table all_visits(const PolicyBank& bank) {
  PolicyBank::Table t(bank.state_count(), bank.size());
  for (int st = 0; st < bank.state_count(); ++st) {
    for (int i = 0; i < bank.size(); ++i) t(st, i) = bank.visits(st, i);
  }
  return t;
}

TEST(PolicyBank, OneSeedOneBank) {
  const auto w = World::build(load_map_file(std::string(CDP_MAPS_DIR) + "/small-dense-room.yaml"));
  const PolicyBank a(w, small_config(1)), b(w, small_config(1)), c(w, small_config(2));
  EXPECT_EQ(all_visits(a), all_visits(b));
  EXPECT_NE(all_visits(a), all_visits(c));
  const Pose p{w->cell_of(w->node_count() / 2), Heading::N};
  EXPECT_EQ(a.log_state_likelihood(p), b.log_state_likelihood(p));
  // A bank built on another copy of the same map is the same bank.
  const auto w2 = World::build(load_map_file(std::string(CDP_MAPS_DIR) + "/small-dense-room.yaml"));
  EXPECT_EQ(all_visits(PolicyBank(w2, small_config(1))), all_visits(a));
  // The default seed is fixed: two default banks agree.
  const auto tiny = corridor();
  EXPECT_EQ(all_visits(PolicyBank(tiny)), all_visits(PolicyBank(tiny)));
  EXPECT_EQ(PolicyBank(tiny).config().seed, PolicyBankConfig{}.seed);
}

TEST(PolicyBank, RejectsBadConfig) {
  const auto w = corridor();
  const auto with = [&](auto change) {
    PolicyBankConfig c = small_config();
    change(c);
    return c;
  };
  EXPECT_THROW(PolicyBank(nullptr, small_config()), std::invalid_argument);
  EXPECT_THROW(PolicyBank(w, with([](auto& c) { c.rollouts_per_strategy = 0; })),
               std::invalid_argument);
  EXPECT_THROW(PolicyBank(w, with([](auto& c) { c.rollouts_per_strategy = -3; })),
               std::invalid_argument);
  EXPECT_THROW(PolicyBank(w, with([](auto& c) { c.rollout_steps = 0; })), std::invalid_argument);
  EXPECT_THROW(PolicyBank(w, with([](auto& c) { c.pseudo_count = 0; })), std::invalid_argument);
  EXPECT_THROW(PolicyBank(w, with([](auto& c) { c.pseudo_count = -1; })), std::invalid_argument);
  EXPECT_THROW(PolicyBank(w, with([](auto& c) {
                            c.pseudo_count = std::numeric_limits<double>::quiet_NaN();
                          })),
               std::invalid_argument);
  EXPECT_NO_THROW(PolicyBank(w, with([](auto& c) {
                               c.rollouts_per_strategy = 1;
                               c.rollout_steps = 1;
                             })));
  // A map of one playable cell leaves no game to roll out.
  EXPECT_THROW(PolicyBank(tiny_world({"###", "#.#", "###"}), small_config()),
               std::invalid_argument);
}

}  // namespace
}  // namespace cdp
