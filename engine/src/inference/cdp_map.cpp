#include "cdp/inference/cdp_map.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace cdp {

CdpMap::CdpMap(const PolicyBank& bank, int theta) : theta_(theta) {
  if (theta < 1) throw std::invalid_argument("CdpMap: theta must be at least 1");
  const int nodes = bank.world().node_count();
  const int n = bank.size();
  divergence_.assign(static_cast<std::size_t>(nodes), 0);
  graded_.assign(static_cast<std::size_t>(nodes), 0.0);
  for (int v = 0; v < nodes; ++v) {
    std::array<int, kActionCount> votes{};
    for (int i = 0; i < n; ++i) ++votes[static_cast<std::size_t>(bank.unseen_action(i, v))];
    int distinct = 0;
    double h = 0;
    for (int c : votes) {
      if (c == 0) continue;
      ++distinct;
      const double p = static_cast<double>(c) / n;
      h -= p * std::log(p);
    }
    divergence_[static_cast<std::size_t>(v)] = distinct;
    graded_[static_cast<std::size_t>(v)] =
        n > 1 ? h / std::log(static_cast<double>(std::min(n, kActionCount))) : 0.0;
    if (distinct >= theta_) critical_.push_back(v);
  }
}

}  // namespace cdp
