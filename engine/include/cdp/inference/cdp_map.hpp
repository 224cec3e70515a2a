#pragma once
// Critical Decision Points, Eq. 1:
//
//   S_crit = { s_w^(i,j) | strategy_div(P, s^(i,j)) >= theta }
//
// strategy_div at a cell is the number of distinct actions the bank's strategies take there when
// the hider does not see the seeker (paper, IV.B: "we predict the actions that the hider would take
// per a given policy, assuming that the hider cannot see the seeker"), and theta is 4 (IV.B:
// "theta >= 4"). Eq. 1 writes '>' where IV.B writes '>=', we follow IV.B.
//
// For the heatmap we also grade each cell by the normalised entropy of the strategies' actions
// there: 0 where all agree, 1 where every strategy does something else.

#include <vector>

#include "cdp/inference/policy_bank.hpp"

namespace cdp {

inline constexpr int kPaperTheta = 4;

class CdpMap {
 public:
  CdpMap(const PolicyBank& bank, int theta = kPaperTheta);

  int theta() const { return theta_; }
  // strategy_div of a node: how many distinct actions the strategies take on it.
  int divergence(int node) const { return divergence_[static_cast<std::size_t>(node)]; }
  // Normalised entropy of the strategies' actions on a node, in [0, 1].
  double graded(int node) const { return graded_[static_cast<std::size_t>(node)]; }
  bool critical(int node) const { return divergence(node) >= theta_; }
  const std::vector<int>& critical_nodes() const { return critical_; }
  int node_count() const { return static_cast<int>(divergence_.size()); }

 private:
  int theta_;
  std::vector<int> divergence_;
  std::vector<double> graded_;
  std::vector<int> critical_;
};

}  // namespace cdp
