#pragma once
// The literal tree of Alg. 1 under one strategy, solved as a dynamic programme over its exact
// states: what cdp-watch's search (rhp_watch.cpp) and the debugger's subtree (rhp_subtree.cpp)
// share. Not part of the library's interface.
//
// A branch's value is a sum of parts that each step adds given the poses it arrives at (the cone
// penalty, the watched step's entropy), and of an end part given the poses at the end (the CDP
// distance, the distance or interception time). So the best continuation below a state depends
// only on the state: the depth, the seeker's pose and the predicted hider (its pose and the
// seeker pose it remembers), whose next move is the same whatever the seeker does next. The
// search merges equal states of a depth, solves each once, depth first, and keeps the first best
// in action order, as the tree does: both give the same plan (tests/engine/rhp_planner_test.cpp).
//
// Unlike the merged search of Eq. 2 it keeps the seeker's heading in every state, so it is exact
// for every method: the seeker's own view decides which steps cdp-watch counts as watched.

#include <array>
#include <vector>

#include "cdp/planning/rhp_planner.hpp"
#include "planner_context.hpp"
#include "watch_terms.hpp"

namespace cdp::detail {

// The parts of a branch that arrives with `step` and continues with `below`.
CostParts joined(const CostParts& step, const CostParts& below);

class ExactSearch {
 public:
  static constexpr int kEnd = -2;  // no state below: a catch or a leaf

  struct State {
    Pose seeker;
    PredictedHider hider;
    Action best_action = Action::Stay;
    int best_child = kEnd;
    CostParts best;  // the best branch below, counted from here
  };

  // Everything passed in must outlive the search. The state tables are the thread's own: one
  // ExactSearch at a time per thread.
  ExactSearch(const RhpPlanner& planner, const RhpPlanner::Context& ctx, const WatchTerms& watch,
              const Pose& seeker, const Pose& hider);

  // Solves strategy i's tree from the root, forgetting the last strategy's; returns the states
  // solved.
  long solve(int strategy);

  // After solve(): the best branch under each first action (worst() for an illegal one), and
  // its actions followed down the best children.
  const std::array<CostParts, kActionCount>& first_parts() const { return first_parts_; }
  std::vector<Action> first_path(Action first) const;

  // The solved state at depth d (0 .. D - 1) with these poses; null when the search did not
  // reach it.
  const State* find(int depth, const Pose& seeker, const PredictedHider& hider) const;

  // What arriving at (s1, h1) adds to a branch: the cone penalty, cdp-watch's step term.
  CostParts step_parts(const Pose& s1, const Pose& h1) const;
  // The end part of a branch of the solved strategy ending on (s, h) at depth D.
  CostParts end_parts(const Pose& s, const Pose& h);

  // The hider nodes the last solve() read the strategy on: where it predicted the hider's move
  // from, and the ways it intercepted along. A strategy with the same unseen action on all of
  // them (and intercepted alike) would make the same search.
  const std::vector<int>& asked() const { return asked_; }

 private:
  std::uint64_t key(const Pose& s, const PredictedHider& h) const;
  void note(int node);
  void solve_state(int depth, int k);

  const RhpPlanner& planner_;
  const RhpPlanner::Context& ctx_;
  const WatchTerms& watch_;
  const World& world_;
  Pose seeker_;
  Pose hider_;
  int horizon_;
  bool cdp_term_;
  int strategy_ = 0;
  long solved_ = 0;
  std::vector<std::vector<State>> layers_;
  std::vector<StampedMap<int>>& index_;  // per depth: state key -> state; the thread's
  std::array<CostParts, kActionCount> first_parts_;
  std::array<int, kActionCount> root_child_;
  std::vector<char> noted_;
  std::vector<int> asked_;
};

}  // namespace cdp::detail
