// The search of the cdp-watch extension (ours; docs/method.md, "cdp-watch").
//
// The same tree as search_tree (Alg. 1, lines 10-22, with the terms of watch_terms.hpp), solved
// as a dynamic programme. A branch's value is a sum of parts that each step adds given the poses
// it arrives at (the cone penalty, the watched step's entropy), and of an end part given the
// poses at the end (the CDP distance, the distance or interception time). So the best
// continuation below a state depends only on the state: the depth, the seeker's pose and the
// predicted hider (its pose and the seeker pose it remembers), whose next move is the same
// whatever the seeker does next. The search merges equal states of a depth, solves each once,
// depth first, and keeps the first best in action order, as the tree does: both give the same
// plan (tests/engine/rhp_planner_test.cpp).
//
// Unlike the merged search of Eq. 2 it keeps the seeker's heading in every state: the seeker's
// own view decides which steps are watched.

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

#include "cdp/planning/rhp_planner.hpp"
#include "planner_context.hpp"
#include "watch_terms.hpp"

namespace cdp {

namespace {

constexpr int kEnd = -2;  // no state below: a catch or a leaf

struct WatchState {
  Pose seeker;
  PredictedHider hider;
  Action best_action = Action::Stay;
  int best_child = kEnd;
  CostParts best;  // the best branch below, counted from here
};

// The parts of a branch that arrives with `step` and continues with `below`.
CostParts joined(const CostParts& step, const CostParts& below) {
  CostParts p = below;
  p.task += step.task;
  p.cone_steps += step.cone_steps;
  p.watch_steps += step.watch_steps;
  p.entropy += step.entropy;
  return p;
}

}  // namespace

Plan RhpPlanner::search_watch(const Pose& seeker, const Pose& hider,
                              const Eigen::VectorXd& belief) const {
  const World& w = bank_.world();
  const Context ctx = context(hider);
  const detail::WatchTerms watch(bank_, config_, belief);
  const int D = config_.horizon;
  const int n = bank_.size();
  const bool cdp_term = config_.influence && !ctx.critical.empty();
  const CatchRule catch_rule = bank_.rules().catch_rule;
  // A state's key: the seeker's pose (its cell within D - 1 steps of the root, in the square
  // around it), the hider's pose, and the remembered seeker pose or none.
  const long long side = 2LL * D - 1;
  // (The constructor checked that this packing holds: check_watch_config.)
  const auto pose_code = [&](const Pose& p) {
    return static_cast<long long>(w.node_of(p.cell)) * kHeadingCount + static_cast<int>(p.heading);
  };
  const auto key = [&](const Pose& s, const PredictedHider& h) {
    const long long local =
        (s.cell.row - seeker.cell.row + D - 1) * side + (s.cell.col - seeker.cell.col + D - 1);
    const long long seen = h.estimate ? pose_code(*h.estimate) + 1 : 0;
    return static_cast<std::uint64_t>(
        ((local * kHeadingCount + static_cast<int>(s.heading)) << 46) | (pose_code(h.pose) << 23) |
        seen);
  };

  Plan plan;
  std::vector<std::vector<CostParts>> first_parts(
      static_cast<std::size_t>(n), std::vector<CostParts>(kActionCount, detail::worst()));
  std::vector<std::vector<std::vector<Action>>> first_paths(
      static_cast<std::size_t>(n), std::vector<std::vector<Action>>(kActionCount));
  std::vector<std::vector<WatchState>> layers(static_cast<std::size_t>(D));
  thread_local std::vector<detail::StampedMap<int>>
      index;  // per depth: state key -> state; kept per thread
  if (index.size() < static_cast<std::size_t>(D)) index.resize(static_cast<std::size_t>(D));
  // Sharing a search between strategies, as the merged search does: the search for strategy i
  // reads the strategy only through its unseen actions on the nodes it notes in `asked` (the
  // hider's nodes it predicts from, and the ways it intercepts along) and through whether it is
  // intercepted. A strategy that agrees with a searched one on all of that would make the same
  // search, and takes its branches.
  std::vector<char> noted(static_cast<std::size_t>(w.node_count()), 0);
  std::vector<int> asked;
  const auto note = [&](int node) {
    if (!noted[static_cast<std::size_t>(node)]) {
      noted[static_cast<std::size_t>(node)] = 1;
      asked.push_back(node);
    }
  };
  struct Searched {
    int strategy;
    std::vector<int> asked;
  };
  std::vector<Searched> searched;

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
    for (int q : asked) noted[static_cast<std::size_t>(q)] = 0;
    asked.clear();
    for (auto& l : layers) l.clear();
    for (auto& m : index) m.clear();  // O(1)
    std::array<int, kActionCount> root_child;
    root_child.fill(kEnd);
    // The end part of a branch ending on (s, h) at depth D.
    const auto end_parts = [&](const Pose& s, const Pose& h) {
      CostParts p;
      p.intercept = watch.intercepts(i);
      p.cdp_distance = cdp_term && !p.intercept ? ctx.distance_to_critical(w.node_of(h.cell)) : 0;
      if (p.intercept) {
        for (int q : watch.way(i, w.node_of(h.cell))) note(q);
      }
      p.task = p.intercept ? watch.intercept_time(i, w.node_of(s.cell), w.node_of(h.cell))
                           : w.distance(s.cell, h.cell);
      p.end_depth = D;
      return p;
    };
    const auto solve = [&](const auto& self, int d, int k) -> void {
      ++plan.expanded;
      const WatchState st = layers[static_cast<std::size_t>(d)][static_cast<std::size_t>(k)];
      note(w.node_of(st.hider.pose.cell));
      const PredictedHider h1 =
          predict(i, st.hider, st.seeker);  // the same under every seeker action
      CostParts best = detail::worst();
      Action best_action = Action::Stay;
      int best_child = kEnd;
      for (Action a : kAllActions) {
        if (!w.grid().is_legal(st.seeker.cell, a)) continue;
        const Pose s1 = Grid::apply(st.seeker, a);
        CostParts candidate;
        int child = kEnd;
        if (is_catch(catch_rule, st.seeker.cell, s1.cell, st.hider.pose.cell, h1.pose.cell)) {
          candidate.caught = true;
          candidate.end_depth = d + 1;
        } else {
          CostParts step;  // what arriving at (s1, h1) adds, as in the tree
          if (draws_penalty(ctx, h1.pose, s1)) {
            step.task = config_.cone_penalty;
            step.cone_steps = 1;
          }
          watch.add_step(step, s1, h1.pose);
          if (d + 1 == D) {
            candidate = joined(step, end_parts(s1, h1.pose));
          } else {
            auto& next = layers[static_cast<std::size_t>(d) + 1];
            bool fresh = false;
            child = index[static_cast<std::size_t>(d) + 1].find_or_emplace(
                key(s1, h1), [&] { return static_cast<int>(next.size()); }, fresh);
            if (fresh) {
              next.push_back(WatchState{s1, h1, Action::Stay, kEnd, CostParts{}});
              self(self, d + 1, child);
            }
            candidate = joined(
                step,
                layers[static_cast<std::size_t>(d) + 1][static_cast<std::size_t>(child)].best);
          }
        }
        candidate.value = watch.value(candidate);
        if (d == 0) {
          first_parts[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)] = candidate;
          root_child[static_cast<std::size_t>(a)] = child;
        }
        if (detail::better(candidate, best)) {
          best = candidate;
          best_action = a;
          best_child = child;
        }
      }
      WatchState& out = layers[static_cast<std::size_t>(d)][static_cast<std::size_t>(k)];
      out.best = best;
      out.best_action = best_action;
      out.best_child = best_child;
    };
    layers[0].push_back(
        WatchState{seeker, PredictedHider{hider, std::nullopt}, Action::Stay, kEnd, CostParts{}});
    solve(solve, 0, 0);
    // The branch under each first action, followed down the best children.
    for (Action a : kAllActions) {
      if (!w.grid().is_legal(seeker.cell, a)) continue;
      auto& path = first_paths[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)];
      path.push_back(a);
      for (int d = 1, c = root_child[static_cast<std::size_t>(a)]; c >= 0; ++d) {
        const WatchState& st = layers[static_cast<std::size_t>(d)][static_cast<std::size_t>(c)];
        path.push_back(st.best_action);
        c = st.best_child;
      }
    }
    searched.push_back(Searched{i, asked});
  }
  const auto walk_hider = [&](int i, const std::vector<Pose>& seekers, std::vector<Pose>& out) {
    walk_predicted(i, hider, seekers, out);
  };
  return finish(std::move(plan), ctx, watch, seeker, hider, belief, first_parts, first_paths,
                walk_hider);
}

}  // namespace cdp
