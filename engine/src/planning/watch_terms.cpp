#include "watch_terms.hpp"

#include <cmath>
#include <stdexcept>

#include "cdp/inference/belief.hpp"

namespace cdp::detail {

namespace {

int milli(double nats) { return static_cast<int>(std::lround(1000 * nats)); }

}  // namespace

WatchTerms::WatchTerms(const PolicyBank& bank, const RhpConfig& config,
                       const Eigen::VectorXd& belief)
    : bank_(bank), config_(config), on_(config.watch), belief_(belief) {
  if (!on_) return;
  if (belief_.size() != bank_.size()) {
    throw std::invalid_argument("RhpPlanner: the belief has the wrong number of strategies");
  }
  entropy_after_.clear();  // sizes the table
  entropy_now_ = milli(entropy(belief_ / belief_.sum()));
  intercept_.assign(static_cast<std::size_t>(belief_.size()), false);
  for (Eigen::Index i = 0; i < belief_.size(); ++i)
    intercept_[static_cast<std::size_t>(i)] = belief_(i) >= config_.intercept_belief;
}

int WatchTerms::entropy_after(const Pose& hider) const {
  const int index = bank_.state_index(hider);
  if (const int* known = entropy_after_.find(static_cast<std::uint64_t>(index))) return *known;
  // The filter's update (Eq. 3) with the state likelihood, in log space as Belief does.
  const Eigen::VectorXd log_post =
      belief_.array().log().matrix() + bank_.log_state_likelihood(hider);
  Eigen::VectorXd p = (log_post.array() - log_post.maxCoeff()).exp();
  p /= p.sum();
  const int h = milli(entropy(p));
  entropy_after_.insert(static_cast<std::uint64_t>(index), h);
  return h;
}

bool WatchTerms::watched(const Pose& seeker, const Pose& hider) const {
  const World& w = bank_.world();
  return w.sees(seeker, hider.cell) && !w.sees(hider, seeker.cell);
}

void WatchTerms::add_step(CostParts& parts, const Pose& seeker, const Pose& hider) const {
  if (!on_) return;
  if (watched(seeker, hider)) {
    ++parts.watch_steps;
    parts.entropy += entropy_after(hider);
  } else {
    parts.entropy += entropy_now_;
  }
}

const std::vector<int>& WatchTerms::way(int strategy, int hider) const {
  const World& w = bank_.world();
  const long long key = static_cast<long long>(strategy) * w.node_count() + hider;
  auto it = ways_.find(key);
  if (it == ways_.end()) {
    // The strategy's unseen actions until it stays. A path is at most as long as there are
    // nodes, which bounds the walk on any table.
    std::vector<int> nodes{hider};
    for (int step = 0; step < w.node_count(); ++step) {
      const Action a = bank_.unseen_action(strategy, nodes.back());
      if (a == Action::Stay) break;
      nodes.push_back(w.neighbor(nodes.back(), a));
    }
    it = ways_.emplace(key, std::move(nodes)).first;
  }
  return it->second;
}

int WatchTerms::intercept_time(int strategy, int seeker, int hider) const {
  const std::vector<int>& way = this->way(strategy, hider);
  const auto& dist = bank_.world().distances();
  for (std::size_t k = 0; k + 1 < way.size(); ++k) {
    // The hider's way first: its nodes' rows serve every seeker cell of the search.
    if (dist.between(way[k], seeker) <= static_cast<int>(k)) return static_cast<int>(k);
  }
  return std::max(static_cast<int>(way.size()) - 1,
                  static_cast<int>(dist.between(way.back(), seeker)));
}

double WatchTerms::value(const CostParts& p) const {
  if (p.caught) return 0;
  const double base = config_.lambda_cdp * p.cdp_distance + config_.lambda_task * p.task;
  if (!on_) return base;
  // Scaled to milli-nats before the one division, so that with integer (or dyadic) weights the
  // sum is exact and two branches that tie, tie whatever prefix they share: the tree compares
  // whole branches, the exact-state search their continuations (rhp_watch.cpp).
  return (1000 * base + config_.lambda_watch * p.entropy) / 1000.0;
}

}  // namespace cdp::detail
