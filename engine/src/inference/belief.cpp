#include "cdp/inference/belief.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace cdp {

std::string_view likelihood_name(Likelihood l) {
  return l == Likelihood::Action ? "action" : "state";
}

Likelihood parse_likelihood(std::string_view name) {
  if (name == "state") return Likelihood::StateVisitation;
  if (name == "action") return Likelihood::Action;
  throw std::invalid_argument("no likelihood '" + std::string(name) + "' (choices: state, action)");
}

Belief::Belief(int strategies, const BeliefConfig& config) : config_(config) {
  if (strategies <= 0) throw std::invalid_argument("Belief: no strategies");
  if (!(config_.floor >= 0 && config_.floor * strategies < 1)) {
    throw std::invalid_argument("Belief: the floor must be in [0, 1/n)");
  }
  if (!(config_.switching >= 0 && config_.switching <= 1))
    throw std::invalid_argument("Belief: switching must be in [0, 1]");
  log_ = Eigen::VectorXd::Constant(strategies, -std::log(static_cast<double>(strategies)));
}

void Belief::predict() {
  if (config_.switching <= 0) return;  // the identity transition of Eq. 3
  const double e = config_.switching;
  const Eigen::VectorXd b = (1 - e) * probabilities().array() + e / static_cast<double>(size());
  log_ = b.array().log();
}

void Belief::update(const Eigen::VectorXd& log_likelihood) {
  if (log_likelihood.size() != log_.size())
    throw std::invalid_argument("Belief::update: wrong number of strategies");
  log_ += log_likelihood;
  normalise_with_floor();
}

void Belief::step(const PolicyBank& bank, const std::optional<Pose>& observed,
                  const std::optional<Pose>& previous) {
  predict();
  if (!observed) return;
  if (config_.likelihood == Likelihood::Action && previous) {
    // The move between the two observations; a jump of more than one cell (impossible in one
    // step) cannot be an action, and then the state likelihood stands in.
    const int dr = observed->cell.row - previous->cell.row,
              dc = observed->cell.col - previous->cell.col;
    if (std::abs(dr) <= 1 && std::abs(dc) <= 1) {
      Action a = Action::Stay;
      for (Action m : kAllActions) {
        if (is_move(m) && heading_offset(action_heading(m)).drow == dr &&
            heading_offset(action_heading(m)).dcol == dc)
          a = m;
      }
      update(bank.log_action_likelihood(*previous, a));
      return;
    }
  }
  update(bank.log_state_likelihood(*observed));
}

void Belief::normalise_with_floor() {
  // Log-sum-exp, so that long games of small likelihoods do not underflow.
  const double top = log_.maxCoeff();
  Eigen::VectorXd p = (log_.array() - top).exp();
  p /= p.sum();
  if (config_.floor > 0) {
    // Lift the strategies below the floor to it and take the mass from the others in
    // proportion. Scaling the others down can push one of them below the floor in turn, so
    // repeat until none is; each round fixes at least one more strategy, so it ends.
    std::vector<bool> fixed(static_cast<std::size_t>(p.size()), false);
    for (;;) {
      int lifted = 0;
      double rest = 0;
      bool changed = false;
      for (Eigen::Index i = 0; i < p.size(); ++i) {
        if (!fixed[static_cast<std::size_t>(i)] && p(i) < config_.floor) {
          fixed[static_cast<std::size_t>(i)] = true;
          changed = true;
        }
        if (fixed[static_cast<std::size_t>(i)]) {
          ++lifted;
        } else {
          rest += p(i);
        }
      }
      if (!changed || rest <= 0) break;
      const double scale = (1 - lifted * config_.floor) / rest;
      for (Eigen::Index i = 0; i < p.size(); ++i) {
        p(i) = fixed[static_cast<std::size_t>(i)] ? config_.floor : p(i) * scale;
      }
    }
  }
  log_ = p.array().log();
}

Eigen::VectorXd Belief::probabilities() const {
  Eigen::VectorXd p = log_.array().exp();
  return p / p.sum();
}

int Belief::most_likely() const {
  Eigen::Index i = 0;
  log_.maxCoeff(&i);  // the first of equal maxima
  return static_cast<int>(i);
}

double entropy(const Eigen::VectorXd& p) {
  double h = 0;
  for (double x : p) {
    if (x > 0) h -= x * std::log(x);
  }
  return h;
}

}  // namespace cdp
