// The search of the cdp-watch extension (ours; docs/method.md, "cdp-watch").
//
// The same tree as search_tree (Alg. 1, lines 10-22, with the terms of watch_terms.hpp), solved
// per strategy by the exact-state dynamic programme of exact_search.hpp (why it is exact is
// there), with a search shared between strategies that would make the same one.

#include <algorithm>

#include "cdp/planning/rhp_planner.hpp"
#include "exact_search.hpp"
#include "planner_context.hpp"
#include "watch_terms.hpp"

namespace cdp {

Plan RhpPlanner::search_watch(const Pose& seeker, const Pose& hider,
                              const Eigen::VectorXd& belief) const {
  const Context ctx = context(hider);
  const detail::WatchTerms watch(bank_, config_, belief);
  const int n = bank_.size();
  Plan plan;
  std::vector<std::vector<CostParts>> first_parts(
      static_cast<std::size_t>(n), std::vector<CostParts>(kActionCount, detail::worst()));
  std::vector<std::vector<std::vector<Action>>> first_paths(
      static_cast<std::size_t>(n), std::vector<std::vector<Action>>(kActionCount));
  // Sharing a search between strategies, as the merged search does: the search for strategy i
  // reads the strategy only through its unseen actions on the nodes it notes in `asked` (the
  // hider's nodes it predicts from, and the ways it intercepts along) and through whether it is
  // intercepted. A strategy that agrees with a searched one on all of that would make the same
  // search, and takes its branches.
  struct Searched {
    int strategy;
    std::vector<int> asked;
  };
  std::vector<Searched> searched;
  detail::ExactSearch search(*this, ctx, watch, seeker, hider);
  for (int i = 0; i < n; ++i) {
    const auto same_as = [&](const Searched& r) {
      if (watch.intercepts(i) != watch.intercepts(r.strategy)) return false;
      for (int q : r.asked) {
        if (bank_.unseen_action(i, q) != bank_.unseen_action(r.strategy, q)) return false;
      }
      return true;
    };
    if (const auto r = std::find_if(searched.begin(), searched.end(), same_as);
        r != searched.end()) {
      first_parts[static_cast<std::size_t>(i)] = first_parts[static_cast<std::size_t>(r->strategy)];
      first_paths[static_cast<std::size_t>(i)] = first_paths[static_cast<std::size_t>(r->strategy)];
      continue;
    }
    plan.expanded += search.solve(i);
    for (Action a : kAllActions) {
      first_parts[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)] =
          search.first_parts()[static_cast<std::size_t>(a)];
      first_paths[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)] = search.first_path(a);
    }
    searched.push_back(Searched{i, search.asked()});
  }
  const auto walk_hider = [&](int i, const std::vector<Pose>& seekers, std::vector<Pose>& out) {
    walk_predicted(i, hider, seekers, out);
  };
  return finish(std::move(plan), ctx, watch, seeker, hider, belief, first_parts, first_paths,
                walk_hider);
}

}  // namespace cdp
