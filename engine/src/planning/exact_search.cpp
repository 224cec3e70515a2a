#include "exact_search.hpp"

namespace cdp::detail {

CostParts joined(const CostParts& step, const CostParts& below) {
  CostParts p = below;
  p.task += step.task;
  p.cone_steps += step.cone_steps;
  p.watch_steps += step.watch_steps;
  p.entropy += step.entropy;
  return p;
}

namespace {

std::vector<StampedMap<int>>& thread_index() {
  thread_local std::vector<StampedMap<int>> index;  // kept per thread: no allocation per decision
  return index;
}

}  // namespace

ExactSearch::ExactSearch(const RhpPlanner& planner, const RhpPlanner::Context& ctx,
                         const WatchTerms& watch, const Pose& seeker, const Pose& hider)
    : planner_(planner),
      ctx_(ctx),
      watch_(watch),
      world_(planner.bank_.world()),
      seeker_(seeker),
      hider_(hider),
      horizon_(planner.config_.horizon),
      cdp_term_(planner.config_.influence && !ctx.critical.empty()),
      layers_(static_cast<std::size_t>(horizon_)),
      index_(thread_index()),
      noted_(static_cast<std::size_t>(world_.node_count()), 0) {
  if (index_.size() < static_cast<std::size_t>(horizon_))
    index_.resize(static_cast<std::size_t>(horizon_));
}

// A state's key: the seeker's pose (its cell within D - 1 steps of the root, in the square
// around it), the hider's pose, and the remembered seeker pose or none. (The planner's
// check_exact_limits holds this packing to 64 bits.)
std::uint64_t ExactSearch::key(const Pose& s, const PredictedHider& h) const {
  const long long D = horizon_;
  const long long side = 2 * D - 1;
  const auto pose_code = [&](const Pose& p) {
    return static_cast<long long>(world_.node_of(p.cell)) * kHeadingCount +
           static_cast<int>(p.heading);
  };
  const long long local =
      (s.cell.row - seeker_.cell.row + D - 1) * side + (s.cell.col - seeker_.cell.col + D - 1);
  const long long seen = h.estimate ? pose_code(*h.estimate) + 1 : 0;
  return static_cast<std::uint64_t>(((local * kHeadingCount + static_cast<int>(s.heading)) << 46) |
                                    (pose_code(h.pose) << 23) | seen);
}

void ExactSearch::note(int node) {
  if (!noted_[static_cast<std::size_t>(node)]) {
    noted_[static_cast<std::size_t>(node)] = 1;
    asked_.push_back(node);
  }
}

CostParts ExactSearch::step_parts(const Pose& s1, const Pose& h1) const {
  CostParts step;
  if (planner_.draws_penalty(ctx_, h1, s1)) {
    step.task = planner_.config_.cone_penalty;
    step.cone_steps = 1;
  }
  watch_.add_step(step, s1, h1);
  return step;
}

CostParts ExactSearch::end_parts(const Pose& s, const Pose& h) {
  CostParts p;
  p.intercept = watch_.intercepts(strategy_);
  p.cdp_distance =
      cdp_term_ && !p.intercept ? ctx_.distance_to_critical(world_.node_of(h.cell)) : 0;
  if (p.intercept) {
    for (int q : watch_.way(strategy_, world_.node_of(h.cell))) note(q);
  }
  p.task = p.intercept
               ? watch_.intercept_time(strategy_, world_.node_of(s.cell), world_.node_of(h.cell))
               : world_.distance(h.cell, s.cell);  // the hider first: its row serves many seekers
  p.end_depth = horizon_;
  return p;
}

long ExactSearch::solve(int strategy) {
  strategy_ = strategy;
  solved_ = 0;
  for (int q : asked_) noted_[static_cast<std::size_t>(q)] = 0;
  asked_.clear();
  for (auto& l : layers_) l.clear();
  for (int d = 0; d < horizon_; ++d) index_[static_cast<std::size_t>(d)].clear();  // O(1)
  first_parts_.fill(worst());
  root_child_.fill(kEnd);
  layers_[0].push_back(
      State{seeker_, PredictedHider{hider_, std::nullopt}, Action::Stay, kEnd, {}});
  solve_state(0, 0);
  return solved_;
}

void ExactSearch::solve_state(int d, int k) {
  ++solved_;
  const State st = layers_[static_cast<std::size_t>(d)][static_cast<std::size_t>(k)];
  note(world_.node_of(st.hider.pose.cell));
  // The hider's move is the same under every seeker action.
  const PredictedHider h1 = planner_.predict(strategy_, st.hider, st.seeker);
  const CatchRule catch_rule = planner_.bank_.rules().catch_rule;
  CostParts best = worst();
  Action best_action = Action::Stay;
  int best_child = kEnd;
  for (Action a : kAllActions) {
    if (!world_.grid().is_legal(st.seeker.cell, a)) continue;
    const Pose s1 = Grid::apply(st.seeker, a);
    CostParts candidate;
    int child = kEnd;
    if (is_catch(catch_rule, st.seeker.cell, s1.cell, st.hider.pose.cell, h1.pose.cell)) {
      candidate.caught = true;
      candidate.end_depth = d + 1;
    } else if (d + 1 == horizon_) {
      candidate = joined(step_parts(s1, h1.pose), end_parts(s1, h1.pose));
    } else {
      auto& next = layers_[static_cast<std::size_t>(d) + 1];
      bool fresh = false;
      child = index_[static_cast<std::size_t>(d) + 1].find_or_emplace(
          key(s1, h1), [&] { return static_cast<int>(next.size()); }, fresh);
      if (fresh) {
        next.push_back(State{s1, h1, Action::Stay, kEnd, CostParts{}});
        solve_state(d + 1, child);
      }
      candidate =
          joined(step_parts(s1, h1.pose),
                 layers_[static_cast<std::size_t>(d) + 1][static_cast<std::size_t>(child)].best);
    }
    candidate.value = watch_.value(candidate);
    if (d == 0) {
      first_parts_[static_cast<std::size_t>(a)] = candidate;
      root_child_[static_cast<std::size_t>(a)] = child;
    }
    if (better(candidate, best)) {
      best = candidate;
      best_action = a;
      best_child = child;
    }
  }
  State& out = layers_[static_cast<std::size_t>(d)][static_cast<std::size_t>(k)];
  out.best = best;
  out.best_action = best_action;
  out.best_child = best_child;
}

std::vector<Action> ExactSearch::first_path(Action first) const {
  std::vector<Action> path;
  if (!world_.grid().is_legal(seeker_.cell, first)) return path;
  path.push_back(first);
  for (int d = 1, c = root_child_[static_cast<std::size_t>(first)]; c >= 0; ++d) {
    const State& st = layers_[static_cast<std::size_t>(d)][static_cast<std::size_t>(c)];
    path.push_back(st.best_action);
    c = st.best_child;
  }
  return path;
}

const ExactSearch::State* ExactSearch::find(int depth, const Pose& seeker,
                                            const PredictedHider& hider) const {
  if (depth == 0) return layers_[0].empty() ? nullptr : &layers_[0][0];
  if (depth < 0 || depth >= horizon_) return nullptr;
  const int* k = index_[static_cast<std::size_t>(depth)].find(key(seeker, hider));
  return k ? &layers_[static_cast<std::size_t>(depth)][static_cast<std::size_t>(*k)] : nullptr;
}

}  // namespace cdp::detail
