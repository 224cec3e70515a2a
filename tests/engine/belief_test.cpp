// The belief over the policy bank (Eq. 3): bel(pi_i^t) proportional to P(s^t | pi_i)
// bel(pi_i^{t-1}), worked by hand on explicit likelihoods, with the floor, the switching transition
// and the per-step filter on a bank.

#include "cdp/inference/belief.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::tiny_world;

Eigen::VectorXd logs(std::initializer_list<double> p) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(p.size()));
  Eigen::Index i = 0;
  for (double x : p) v(i++) = std::log(x);
  return v;
}

Eigen::VectorXd vec(std::initializer_list<double> p) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(p.size()));
  Eigen::Index i = 0;
  for (double x : p) v(i++) = x;
  return v;
}

void expect_probabilities(const Belief& b, const Eigen::VectorXd& expected, double tol = 1e-12) {
  const Eigen::VectorXd p = b.probabilities();
  ASSERT_EQ(p.size(), expected.size());
  for (Eigen::Index i = 0; i < p.size(); ++i)
    EXPECT_NEAR(p(i), expected(i), tol) << "strategy " << i;
  EXPECT_NEAR(p.sum(), 1.0, 1e-12);
  for (Eigen::Index i = 0; i < p.size(); ++i)
    EXPECT_NEAR(b.probability(static_cast<int>(i)), p(i), 1e-15);
}

BeliefConfig no_floor() {
  BeliefConfig c;
  c.floor = 0;
  return c;
}

TEST(Belief, StartsUniform) {
  for (int n : {1, 2, 3, 8}) {
    const Belief b(n);
    EXPECT_EQ(b.size(), n);
    expect_probabilities(b, Eigen::VectorXd::Constant(n, 1.0 / n));
    EXPECT_EQ(b.most_likely(), 0);
    // The defaults are the paper's method: the state likelihood, no switching.
    EXPECT_EQ(b.config().likelihood, Likelihood::StateVisitation);
    EXPECT_EQ(b.config().switching, 0.0);
  }
}

TEST(Belief, OneUpdateIsTheLikelihoodTimesTheUniformPrior) {
  // bel = P(s | pi) * 1/3, normalised: (0.5, 0.25, 0.25) / 3 / (1/3) = (0.5, 0.25, 0.25).
  Belief b(3);
  b.update(logs({0.5, 0.25, 0.25}));
  expect_probabilities(b, vec({0.5, 0.25, 0.25}));
  // Only ratios matter: likelihoods ten times smaller give the same belief.
  Belief c(3);
  c.update(logs({0.05, 0.025, 0.025}));
  expect_probabilities(c, vec({0.5, 0.25, 0.25}));
}

TEST(Belief, TwoUpdatesMultiply) {
  // (0.5, 0.25, 0.25) * (0.5, 0.25, 0.25) = (0.25, 0.0625, 0.0625), over 0.375: (2/3, 1/6, 1/6).
  Belief b(3);
  b.update(logs({0.5, 0.25, 0.25}));
  b.update(logs({0.5, 0.25, 0.25}));
  expect_probabilities(b, vec({2.0 / 3, 1.0 / 6, 1.0 / 6}));
  // Then (0.1, 0.6, 0.3): (2/30, 6/60, 3/60) = (0.0667, 0.1, 0.05), over 0.2167.
  b.update(logs({0.1, 0.6, 0.3}));
  const double z = 2.0 / 30 + 6.0 / 60 + 3.0 / 60;
  expect_probabilities(b, vec({2.0 / 30 / z, 6.0 / 60 / z, 3.0 / 60 / z}));
  // The order of the evidence does not matter (no floor is hit).
  Belief c(3);
  c.update(logs({0.1, 0.6, 0.3}));
  c.update(logs({0.5, 0.25, 0.25}));
  c.update(logs({0.5, 0.25, 0.25}));
  expect_probabilities(c, b.probabilities());
}

TEST(Belief, TheFloorHoldsExactlyAndTheBeliefStillSumsToOne) {
  // From uniform, likelihoods (1, 1e-6, 1): without a floor (0.5, 5e-7, 0.5). With a floor of
  // 0.01 the low one is lifted to 0.01 and the other two give up the 0.01 in proportion:
  // (0.495, 0.01, 0.495).
  BeliefConfig cfg;
  cfg.floor = 0.01;
  Belief b(3, cfg);
  b.update(logs({1, 1e-6, 1}));
  expect_probabilities(b, vec({0.495, 0.01, 0.495}));
  // Several below the floor: n = 4, floor 0.05, (1, 1e-9, 1e-9, 1e-9): (0.85, 0.05, 0.05, 0.05).
  BeliefConfig cfg4;
  cfg4.floor = 0.05;
  Belief four(4, cfg4);
  four.update(logs({1, 1e-9, 1e-9, 1e-9}));
  expect_probabilities(four, vec({0.85, 0.05, 0.05, 0.05}));
  // The floor holds through a long run of damning evidence, and nothing underflows.
  for (int t = 0; t < 5000; ++t) four.update(logs({1, 1e-3, 1e-3, 1e-3}));
  expect_probabilities(four, vec({0.85, 0.05, 0.05, 0.05}));
  // The default floor is 1e-4.
  Belief d(2);
  for (int t = 0; t < 100; ++t) d.update(logs({0.9, 0.01}));
  expect_probabilities(d, vec({1 - 1e-4, 1e-4}));
}

TEST(Belief, TheFloorHoldsForAStrategyJustAboveIt) {
  // Lifting the low strategies takes their mass from the others in proportion, which can push
  // a strategy that was just above the floor below it; the lift must repeat. Floor 0.3, n = 3,
  // from uniform with likelihoods (0.5, 0.3, 0.2): the belief before the floor is
  // (0.5, 0.3, 0.2); lifting the third alone would give (0.4375, 0.2625, 0.3), with the second
  // now below the floor. The floor as documented ("after each update no strategy falls below a
  // floor") requires (0.4, 0.3, 0.3).
  BeliefConfig cfg;
  cfg.floor = 0.3;
  Belief b(3, cfg);
  b.update(logs({0.5, 0.3, 0.2}));
  const Eigen::VectorXd p = b.probabilities();
  EXPECT_NEAR(p.sum(), 1.0, 1e-12);
  for (int i = 0; i < 3; ++i) EXPECT_GE(p(i), cfg.floor - 1e-12) << "strategy " << i;
  expect_probabilities(b, vec({0.4, 0.3, 0.3}));
  // The same with the default floor (1e-4): a strategy at 1.00001e-4 before the floor and one at
  // 1e-9 must end at >= 1e-4 both (the code gives the first 0.99991e-4).
  Belief d(3);
  d.update(logs({1 - 1.00001e-4 - 1e-9, 1.00001e-4, 1e-9}));
  const Eigen::VectorXd q = d.probabilities();
  for (int i = 0; i < 3; ++i)
    EXPECT_GE(q(i), BeliefConfig{}.floor * (1 - 1e-12)) << "strategy " << i;
}

TEST(Belief, AStrategyAtTheFloorRecoversWithEvidence) {
  BeliefConfig cfg;
  cfg.floor = 0.01;
  Belief b(3, cfg);
  b.update(logs({1, 1e-6, 1}));  // (0.495, 0.01, 0.495), as above
  // Evidence for the second: (0.01, 1, 0.01) -> (0.00495, 0.01, 0.00495) / 0.0199.
  b.update(logs({0.01, 1, 0.01}));
  const double z = 0.00495 + 0.01 + 0.00495;
  expect_probabilities(b, vec({0.00495 / z, 0.01 / z, 0.00495 / z}));
  EXPECT_EQ(b.most_likely(), 1);
  // Without the floor the same evidence leaves it all but ruled out.
  Belief c(3, no_floor());
  c.update(logs({1, 1e-6, 1}));
  c.update(logs({0.01, 1, 0.01}));
  EXPECT_LT(c.probability(1), 1e-3);
  EXPECT_NE(c.most_likely(), 1);
}

TEST(Belief, SwitchingMixesTowardsUniform) {
  // b' = (1 - e) b + e / n. With e = 0.2, n = 4 and b = (0.7, 0.1, 0.1, 0.1):
  // (0.8 * 0.7 + 0.05, 0.8 * 0.1 + 0.05, ...) = (0.61, 0.13, 0.13, 0.13).
  BeliefConfig cfg = no_floor();
  cfg.switching = 0.2;
  Belief b(4, cfg);
  b.update(logs({0.7, 0.1, 0.1, 0.1}));
  expect_probabilities(b, vec({0.7, 0.1, 0.1, 0.1}));
  b.predict();
  expect_probabilities(b, vec({0.61, 0.13, 0.13, 0.13}));
  b.predict();
  expect_probabilities(
      b, vec({0.8 * 0.61 + 0.05, 0.8 * 0.13 + 0.05, 0.8 * 0.13 + 0.05, 0.8 * 0.13 + 0.05}));
  // Repeated, it forgets everything.
  for (int t = 0; t < 500; ++t) b.predict();
  expect_probabilities(b, Eigen::VectorXd::Constant(4, 0.25), 1e-9);
  // e = 1 is uniform at once.
  cfg.switching = 1;
  Belief u(4, cfg);
  u.update(logs({0.7, 0.1, 0.1, 0.1}));
  u.predict();
  expect_probabilities(u, Eigen::VectorXd::Constant(4, 0.25));
  // A strategy with no mass gets e / n back.
  cfg.switching = 0.2;
  Belief z(2, cfg);
  z.update(vec({0.0, -std::numeric_limits<double>::infinity()}));
  expect_probabilities(z, vec({1, 0}));
  z.predict();
  expect_probabilities(z, vec({0.9, 0.1}));
}

TEST(Belief, NoSwitchingIsTheIdentity) {
  Belief b(3, no_floor());
  b.update(logs({0.5, 0.3, 0.2}));
  const Eigen::VectorXd before = b.probabilities();
  for (int t = 0; t < 10; ++t) b.predict();
  EXPECT_EQ(b.probabilities(), before);
}

TEST(Belief, MostLikelyIsTheFirstOfEqualMaxima) {
  Belief b(4);
  EXPECT_EQ(b.most_likely(), 0);
  b.update(logs({0.25, 0.5, 0.5, 0.1}));
  EXPECT_EQ(b.most_likely(), 1);
  b.update(logs({0.1, 0.1, 0.2, 0.2}));
  EXPECT_EQ(b.most_likely(), 2);
  b.update(logs({1, 1, 1, 100}));
  EXPECT_EQ(b.most_likely(), 3);
}

TEST(Belief, EntropyInNats) {
  for (int n : {1, 2, 5, 8}) EXPECT_NEAR(Belief(n).entropy(), std::log(n), 1e-12);
  // (0.5, 0.25, 0.25): 0.5 log 2 + 2 * 0.25 log 4 = 1.5 log 2.
  Belief b(3);
  b.update(logs({0.5, 0.25, 0.25}));
  EXPECT_NEAR(b.entropy(), 1.5 * std::log(2.0), 1e-12);
  // A certain belief (no floor) has none.
  Belief c(3, no_floor());
  c.update(
      vec({0, -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}));
  EXPECT_NEAR(c.entropy(), 0.0, 1e-15);
}

TEST(Belief, RejectsBadConfigsAndInputs) {
  const auto with = [](auto change) {
    BeliefConfig c;
    change(c);
    return c;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Belief(0), std::invalid_argument);
  EXPECT_THROW(Belief(-2), std::invalid_argument);
  EXPECT_THROW(Belief(3, with([](auto& c) { c.floor = -0.01; })), std::invalid_argument);
  EXPECT_THROW(Belief(4, with([](auto& c) { c.floor = 0.25; })),
               std::invalid_argument);  // n * floor must be < 1
  EXPECT_THROW(Belief(3, with([nan](auto& c) { c.floor = nan; })), std::invalid_argument);
  EXPECT_THROW(Belief(3, with([](auto& c) { c.switching = -0.1; })), std::invalid_argument);
  EXPECT_THROW(Belief(3, with([](auto& c) { c.switching = 1.1; })), std::invalid_argument);
  EXPECT_THROW(Belief(3, with([nan](auto& c) { c.switching = nan; })), std::invalid_argument);
  EXPECT_NO_THROW(Belief(4, with([](auto& c) { c.floor = 0.24; })));
  EXPECT_NO_THROW(Belief(4, with([](auto& c) { c.switching = 1; })));
  Belief b(3);
  EXPECT_THROW(b.update(Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(b.update(Eigen::VectorXd::Zero(4)), std::invalid_argument);
  expect_probabilities(b,
                       Eigen::VectorXd::Constant(3, 1.0 / 3));  // a rejected update changes nothing
  EXPECT_EQ(likelihood_name(Likelihood::StateVisitation), "state");
  EXPECT_EQ(likelihood_name(Likelihood::Action), "action");
}

// Belief::step on a real bank: a corridor along row 1 of a small room, two spots.
class BeliefStep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = new std::shared_ptr<const World>(tiny_world(
        {
            "..........",
            "..........",
            "..........",
        },
        {{"west", 1, 0}, {"east", 1, 9}}));
    PolicyBankConfig c;
    c.rollouts_per_strategy = 80;
    bank_ = new PolicyBank(*world_, c);
  }
  static void TearDownTestSuite() {
    delete bank_;
    delete world_;
  }
  static std::shared_ptr<const World>* world_;
  static PolicyBank* bank_;
};
std::shared_ptr<const World>* BeliefStep::world_ = nullptr;
PolicyBank* BeliefStep::bank_ = nullptr;

TEST_F(BeliefStep, StateLikelihoodOnASighting) {
  const Pose seen{{1, 4}, Heading::W};
  Belief stepped(2), updated(2);
  stepped.step(*bank_, seen, std::nullopt);
  updated.update(bank_->log_state_likelihood(seen));
  expect_probabilities(stepped, updated.probabilities(), 0);
  // With the state likelihood a previous pose changes nothing.
  Belief with_previous(2);
  with_previous.step(*bank_, seen, Pose{{1, 5}, Heading::W});
  expect_probabilities(with_previous, updated.probabilities(), 0);
  // The evidence points the right way: heading west mid-way is the west strategy.
  EXPECT_EQ(stepped.most_likely(), 0);
}

TEST_F(BeliefStep, NoSightingNoUpdate) {
  Belief b(2);
  b.update(logs({0.6, 0.4}));
  const Eigen::VectorXd before = b.probabilities();
  b.step(*bank_, std::nullopt, std::nullopt);
  b.step(*bank_, std::nullopt, Pose{{1, 5}, Heading::W});
  EXPECT_EQ(b.probabilities(), before);
  // With switching, the step still applies the transition.
  BeliefConfig cfg = no_floor();
  cfg.switching = 0.5;
  Belief s(2, cfg);
  s.update(logs({0.8, 0.2}));
  s.step(*bank_, std::nullopt, std::nullopt);
  expect_probabilities(s, vec({0.5 * 0.8 + 0.25, 0.5 * 0.2 + 0.25}));
}

TEST_F(BeliefStep, ActionLikelihoodUsesTheMoveBetweenTwoObservations) {
  BeliefConfig cfg;
  cfg.likelihood = Likelihood::Action;
  struct Case {
    Pose previous, observed;
    Action move;
  };
  const std::vector<Case> cases{
      {{{1, 5}, Heading::W}, {{1, 4}, Heading::W}, Action::W},
      {{{1, 4}, Heading::E}, {{1, 5}, Heading::E}, Action::E},
      {{{1, 4}, Heading::E}, {{0, 5}, Heading::NE}, Action::NE},
      {{{1, 4}, Heading::E}, {{0, 4}, Heading::N}, Action::N},
      {{{1, 4}, Heading::E}, {{0, 3}, Heading::NW}, Action::NW},
      {{{1, 4}, Heading::E}, {{2, 3}, Heading::SW}, Action::SW},
      {{{1, 4}, Heading::E}, {{2, 4}, Heading::S}, Action::S},
      {{{1, 4}, Heading::E}, {{2, 5}, Heading::SE}, Action::SE},
      {{{1, 4}, Heading::E}, {{1, 4}, Heading::E}, Action::Stay},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(action_name(c.move)));
    Belief stepped(2, cfg), updated(2, cfg);
    stepped.step(*bank_, c.observed, c.previous);
    updated.update(bank_->log_action_likelihood(c.previous, c.move));
    expect_probabilities(stepped, updated.probabilities(), 0);
  }
  // The action differs from the state likelihood, or the test above proves nothing.
  const Pose prev{{1, 5}, Heading::W}, now{{1, 4}, Heading::W};
  EXPECT_NE(bank_->log_action_likelihood(prev, Action::W), bank_->log_state_likelihood(now));
}

TEST_F(BeliefStep, ActionLikelihoodFallsBackToTheStateWithoutAPreviousPoseOrAfterAJump) {
  BeliefConfig cfg;
  cfg.likelihood = Likelihood::Action;
  const Pose now{{1, 4}, Heading::W};
  Belief expected(2, cfg);
  expected.update(bank_->log_state_likelihood(now));
  Belief first(2, cfg);
  first.step(*bank_, now, std::nullopt);
  expect_probabilities(first, expected.probabilities(), 0);
  // Two cells in one step cannot be an action.
  Belief jump(2, cfg);
  jump.step(*bank_, now, Pose{{1, 6}, Heading::W});
  expect_probabilities(jump, expected.probabilities(), 0);
}

}  // namespace
}  // namespace cdp
