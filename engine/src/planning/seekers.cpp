#include "cdp/planning/seekers.hpp"

#include <algorithm>
#include <stdexcept>

namespace cdp {

PlanningSeeker::PlanningSeeker(const PolicyBank& bank, const CdpMap& cdp,
                               const SeekerConfig& config)
    : bank_(bank),
      planner_(bank, cdp, config.rhp),
      config_(config),
      belief_(bank.size(), config.belief),
      tried_(static_cast<std::size_t>(bank.size()), false) {}

std::string_view PlanningSeeker::name() const {
  if (config_.rhp.watch) return "cdp-watch";
  return config_.rhp.influence ? "cdp" : "distance";
}

std::string_view explore_ties_name(ExploreTies t) {
  switch (t) {
    case ExploreTies::Nearest:
      return "nearest";
    case ExploreTies::Random:
      return "random";
    case ExploreTies::Order:
      return "order";
  }
  return "nearest";
}

std::string_view search_kind_name(SearchKind k) {
  return k == SearchKind::Tree ? "tree" : "merged";
}

SearchKind parse_search_kind(std::string_view name) {
  if (name == "merged") return SearchKind::Merged;
  if (name == "tree") return SearchKind::Tree;
  throw std::invalid_argument("no search '" + std::string(name) + "' (choices: merged, tree)");
}

ExploreTies parse_explore_ties(std::string_view name) {
  if (name == "nearest") return ExploreTies::Nearest;
  if (name == "random") return ExploreTies::Random;
  if (name == "order") return ExploreTies::Order;
  throw std::invalid_argument("no exploration tie-break '" + std::string(name) +
                              "' (choices: nearest, random, order)");
}

Plan search(const RhpPlanner& planner, SearchKind kind, const Pose& seeker, const Pose& hider,
            const Eigen::VectorXd& belief) {
  return kind == SearchKind::Tree ? planner.search_tree(seeker, hider, belief)
                                  : planner.search_merged(seeker, hider, belief);
}

Action PlanningSeeker::act(const SeekerObservation& obs, Rng& rng) {
  belief_.step(bank_, obs.hider, previous_);
  previous_ = obs.hider;
  planned_ = false;
  if (obs.hider) {
    last_seen_step_ = obs.step;
    std::fill(tried_.begin(), tried_.end(), false);
    const Eigen::VectorXd bel = belief_.probabilities();
    plan_ = search(planner_, config_.search, obs.self, *obs.hider, bel);
    planned_ = true;
    queue_ = plan_.queue;
    mode_ = "plan";
    return plan_.action;
  }
  // Seen within the last D-1 steps: play the stored queue while it lasts and stays legal (it
  // always does, as the seeker's own moves are what the plan predicted).
  if (obs.step - last_seen_step_ <= config_.rhp.horizon - 1 && !queue_.empty()) {
    const Action a = queue_.front();
    queue_.erase(queue_.begin());
    if (bank_.world().grid().is_legal(obs.self.cell, a)) {
      mode_ = "queue";
      return a;
    }
  }
  queue_.clear();
  mode_ = "explore";
  return explore(obs.self.cell, rng);
}

int PlanningSeeker::next_spot(const Cell& at, Rng& rng) {
  const Eigen::VectorXd bel = belief_.probabilities();
  if (config_.explore_ties == ExploreTies::Order) {
    // The rule the seeker had before ties were broken otherwise, exactly, so that the logs of
    // games played with it replay: the first untried spot of the highest belief, every step.
    int best = -1;
    for (int i = 0; i < bank_.size(); ++i) {
      if (!tried_[static_cast<std::size_t>(i)] && (best < 0 || bel(i) > bel(best))) best = i;
    }
    return best;
  }
  double top = -1;
  for (int i = 0; i < bank_.size(); ++i) {
    if (!tried_[static_cast<std::size_t>(i)]) top = std::max(top, bel(i));
  }
  if (top < 0) return -1;
  // Equally likely: equal up to rounding (strategies with the same observations so far have
  // the same belief, computed along different sums).
  std::vector<int> tied;
  for (int i = 0; i < bank_.size(); ++i) {
    if (!tried_[static_cast<std::size_t>(i)] && bel(i) >= top * (1 - 1e-9)) tied.push_back(i);
  }
  if (std::find(tied.begin(), tied.end(), target_) == tied.end())
    target_ = choose_among(tied, at, rng);
  return target_;
}

int PlanningSeeker::choose_among(const std::vector<int>& tied, const Cell& at, Rng& rng) const {
  if (config_.explore_ties == ExploreTies::Random) {
    return tied[static_cast<std::size_t>(
        rng.uniform_int(0, static_cast<std::int64_t>(tied.size()) - 1))];
  }
  const World& w = bank_.world();
  int best = tied.front();
  for (int i : tied) {
    if (w.distance(bank_.strategy(i).spot().cell, at) <  // the spot's row, as paths use
        w.distance(bank_.strategy(best).spot().cell, at))
      best = i;
  }
  return best;
}

Action PlanningSeeker::explore(const Cell& at, Rng& rng) {
  // At most every spot once, a reset, and every spot once more.
  for (int attempt = 0; attempt < 2 * bank_.size() + 2; ++attempt) {
    const int best = next_spot(at, rng);
    if (best < 0) {  // every spot tried: start over
      std::fill(tried_.begin(), tried_.end(), false);
      continue;
    }
    const Cell spot = bank_.strategy(best).spot().cell;
    if (spot != at) return bank_.world().step_towards(at, spot);
    tried_[static_cast<std::size_t>(best)] = true;  // here, and no hider in view
  }
  return Action::Stay;
}

RandomSeeker::RandomSeeker(const PolicyBank& bank, const BeliefConfig& belief)
    : bank_(bank), motion_(bank.world_ptr()), belief_(bank.size(), belief) {}

Action RandomSeeker::act(const SeekerObservation& obs, Rng& rng) {
  belief_.step(bank_, obs.hider, previous_);
  previous_ = obs.hider;
  return motion_.act(obs, rng);
}

std::unique_ptr<SeekerController> make_seeker(const std::string& method, const PolicyBank& bank,
                                              const CdpMap& cdp, const SeekerConfig& config) {
  SeekerConfig c = config;
  apply_method(method, c);
  if (method == "random") return std::make_unique<RandomSeeker>(bank, config.belief);
  return std::make_unique<PlanningSeeker>(bank, cdp, c);
}

void apply_method(const std::string& method, SeekerConfig& config) {
  const auto& methods = seeker_methods();
  if (std::find(methods.begin(), methods.end(), method) == methods.end()) {
    std::string list;
    for (const auto& m : methods) list += (list.empty() ? "" : ", ") + m;
    throw std::invalid_argument("no seeker method '" + method + "' (the methods are: " + list +
                                ")");
  }
  config.rhp.influence = method == "cdp" || method == "cdp-watch";
  config.rhp.watch = method == "cdp-watch";
}

}  // namespace cdp
