#pragma once
// The seeker's belief over the policy bank, Eq. 3:
//
//   bel(pi_i^t) = P(pi_i | s^1 ... s^t)  proportional to  P(s^t | pi_i) bel(pi_i^{t-1})
//
// a Bayes filter with an identity transition (the paper assumes the hider keeps its strategy).
// Uniform at the start; updated whenever the hider is observed; kept in log space, and after each
// update no strategy falls below a floor, so that one surprising observation (an evasion, a
// detour) cannot rule a strategy out for the rest of the game. The floor is ours; the paper
// gives none.
//
// Options, off by default so that the paper's method stays the default:
// - action likelihood: P(a | s, pi) of the move between two consecutive observations instead of
//   the visitation P(s | pi);
// - switching: a hider that may change strategy, each step with probability `switching`, to a
//   uniformly drawn one (the transition becomes (1 - e) I + e/n; the paper's future work).

#include <Eigen/Core>
#include <optional>
#include <string_view>

#include "cdp/inference/policy_bank.hpp"

namespace cdp {

enum class Likelihood { StateVisitation, Action };
std::string_view likelihood_name(Likelihood l);
// Throws std::invalid_argument naming the value and the choices.
Likelihood parse_likelihood(std::string_view name);

// Shannon entropy in nats of a probability vector (0 log 0 = 0): how settled a belief is. The
// belief, the watch term's information gain and the debugger's breakpoint all count it so.
double entropy(const Eigen::VectorXd& p);

struct BeliefConfig {
  Likelihood likelihood = Likelihood::StateVisitation;
  double floor = 1e-4;     // the least probability a strategy keeps after an update
  double switching = 0.0;  // the probability per step that the hider changes strategy
};

class Belief {
 public:
  Belief(int strategies, const BeliefConfig& config = {});

  // One step of the filter for a step of the game: the transition (identity unless switching),
  // then, when the hider was observed, the update with the bank's likelihood. `previous` is the
  // hider's pose observed one step before, if it was; the action likelihood needs it and falls
  // back to the state likelihood without it.
  void step(const PolicyBank& bank, const std::optional<Pose>& observed,
            const std::optional<Pose>& previous);

  // The update alone, from log-likelihoods (one per strategy).
  void update(const Eigen::VectorXd& log_likelihood);
  // The transition alone.
  void predict();

  Eigen::VectorXd probabilities() const;
  double probability(int i) const { return probabilities()(i); }
  int most_likely() const;
  int size() const { return static_cast<int>(log_.size()); }
  const BeliefConfig& config() const { return config_; }
  // Shannon entropy in nats, for judging how settled the belief is.
  double entropy() const { return cdp::entropy(probabilities()); }

 private:
  void normalise_with_floor();
  BeliefConfig config_;
  Eigen::VectorXd log_;
};

}  // namespace cdp
