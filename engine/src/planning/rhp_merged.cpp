// The merged search of Alg. 1 and Eq. 2. Why each of its merges is exact is argued above the
// class, in rhp_merged.hpp; the numbers in parentheses below refer to those arguments.
//
// The helpers of solve() are marked always_inline: together they are the search's inner loop,
// and left to its heuristics the compiler keeps some of them out of line, which costs a decision
// more instructions than the one body they replace.

#include "rhp_merged.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace cdp::detail {

namespace {

constexpr std::size_t kCodes = 2 * kHeadingCount + 2;  // seeker codes per node (2)

std::uint64_t pose_code(int node, Heading heading) {
  return static_cast<std::uint64_t>(node) * kHeadingCount + static_cast<std::uint64_t>(heading);
}
// A hider state in 46 bits: its pose and the remembered seeker pose (+ 1), 23 bits each, which
// hold every pose of a map of kMaxPlayableCells.
std::uint64_t hider_code(const MergedSearch::Hider& h) {
  static_assert(std::uint64_t{kMaxPlayableCells} * kHeadingCount + 1 < (std::uint64_t{1} << 23));
  return (pose_code(h.node, h.heading) << 23) | static_cast<std::uint64_t>(h.estimate + 1);
}

// A branch's integer parts in one word (MergedSearch::Best), and back.
std::uint64_t pack(int task, int cdp, int cone, int end, bool caught) {
  return static_cast<std::uint64_t>(static_cast<std::uint32_t>(task)) |
         (static_cast<std::uint64_t>(static_cast<std::uint16_t>(cdp)) << 32) |
         (static_cast<std::uint64_t>(static_cast<std::uint8_t>(cone)) << 48) |
         (static_cast<std::uint64_t>(end) << 56) | (caught ? std::uint64_t{1} << 63 : 0);
}
int task_of(std::uint64_t info) { return static_cast<int>(static_cast<std::uint32_t>(info)); }
int cdp_of(std::uint64_t info) { return static_cast<int>((info >> 32) & 0xffff); }
int cone_of(std::uint64_t info) { return static_cast<int>((info >> 48) & 0xff); }
int end_of(std::uint64_t info) { return static_cast<int>((info >> 56) & 0x7f); }
bool caught_of(std::uint64_t info) { return (info >> 63) != 0; }

// The buffers of the searches on this thread.
MergedSearch::Buffers& thread_buffers() {
  thread_local MergedSearch::Buffers buffers;
  return buffers;
}

}  // namespace

MergedSearch::MergedSearch(const PolicyBank& bank, const RhpConfig& config,
                           const RhpPlanner::Context& ctx, const Pose& seeker, const Pose& hider)
    : bank_(bank),
      config_(config),
      ctx_(ctx),
      w_(bank.world()),
      vis_(w_.visibility()),
      dist_(w_.distances()),
      D_(config.horizon),
      n_(bank.size()),
      cdp_term_(config.influence && !ctx.critical.empty()),
      catch_rule_(bank.rules().catch_rule),
      evasion_(bank.rules().evasion),
      root_hider_pose_(hider),
      root_hider_{w_.node_of(hider.cell), hider.heading, -1},
      root_heading_(seeker.heading),
      root_node_(w_.node_of(seeker.cell)),
      root_cell_(seeker.cell),
      side_(2 * D_ - 1),
      root_local_((D_ - 1) * side_ + (D_ - 1)),
      words_((static_cast<std::size_t>(side_) * static_cast<std::size_t>(side_) + 63) / 64),
      per_chain_(static_cast<std::size_t>(side_) * static_cast<std::size_t>(side_) * kCodes),
      lambda_cdp_(config.lambda_cdp),
      lambda_task_(config.lambda_task),
      cone_penalty_(config.cone_penalty),
      fast_leaves_(lambda_task_ > 0 && std::isfinite(lambda_task_) && std::isfinite(lambda_cdp_)),
      buf_(thread_buffers()) {
  for (Action a : kAllActions) {
    if (!is_move(a)) continue;
    const Offset o = heading_offset(action_heading(a));
    local_step_[static_cast<std::size_t>(a)] = o.drow * side_ + o.dcol;
  }
  reset_buffers();
  // The seeker's reach (4): the square of side 2D - 1 around its cell, row by row.
  for (int r = 0; r < side_; ++r) {
    for (int c = 0; c < side_; ++c) {
      buf_.box_node[static_cast<std::size_t>(r * side_ + c)] =
          w_.node_of(Cell{seeker.cell.row + r - (D_ - 1), seeker.cell.col + c - (D_ - 1)});
    }
  }
  // Its cells at depth D, one step farther: where the leaves read distances (7).
  buf_.leaf_targets.clear();
  for (int r = -D_; r <= D_; ++r) {
    for (int c = -D_; c <= D_; ++c) {
      const int v = w_.node_of(Cell{seeker.cell.row + r, seeker.cell.col + c});
      if (v >= 0) buf_.leaf_targets.push_back(v);
    }
  }
  buf_.leaf_row_of.clear();
  buf_.leaf_rows_used = 0;
}

// The distances from a hider's node at D to the seeker's cells at depths D - 1 and D (7): the
// table's row on a map that keeps all pairs; else a search from the node that stops once it has
// reached them all, into a row of this thread's pool, once per node and decision.
const std::uint16_t* MergedSearch::leaf_row(int node) {
  if (dist_.all_pairs()) return dist_.from(node).data();
  if (const int* k = buf_.leaf_row_of.find(static_cast<std::uint64_t>(node)))
    return buf_.leaf_rows[static_cast<std::size_t>(*k)].data();
  const std::size_t k = buf_.leaf_rows_used++;
  if (buf_.leaf_rows.size() <= k) buf_.leaf_rows.emplace_back();
  auto& row = buf_.leaf_rows[k];
  row.resize(static_cast<std::size_t>(w_.node_count()));
  std::uint32_t& stamp = buf_.leaf_target_stamp;
  if (buf_.leaf_target_mark.size() != row.size()) {
    buf_.leaf_target_mark.assign(row.size(), 0);
    stamp = 0;
  }
  if (++stamp == 0) {
    std::fill(buf_.leaf_target_mark.begin(), buf_.leaf_target_mark.end(), 0);
    stamp = 1;
  }
  for (int v : buf_.leaf_targets) buf_.leaf_target_mark[static_cast<std::size_t>(v)] = stamp;
  std::size_t left = buf_.leaf_targets.size();
  dist_.search(std::span<const int>(&node, 1), DistanceTable::kUnreachable - 1, [&](int v, int d) {
    row[static_cast<std::size_t>(v)] = static_cast<std::uint16_t>(d);
    return buf_.leaf_target_mark[static_cast<std::size_t>(v)] != stamp || --left > 0;
  });
  buf_.leaf_row_of.insert(static_cast<std::uint64_t>(node), static_cast<int>(k));
  return row.data();
}

// Sizes the thread's buffers for this decision, keeping their capacity.
void MergedSearch::reset_buffers() {
  const auto nodes = static_cast<std::size_t>(w_.node_count());
  if (buf_.asked_mark.size() != nodes) {
    buf_.asked_mark.assign(nodes, 0);
    buf_.asked_run = 0;
  }
  buf_.asked_log.clear();
  buf_.searched.clear();
  const auto depths = static_cast<std::size_t>(D_) + 1;
  if (buf_.chains.size() < depths) {
    buf_.chains.resize(depths);
    buf_.chain_of.resize(depths);
    buf_.chain_named.resize(depths);
  }
  buf_.view.resize(words_);
  buf_.box_node.resize(static_cast<std::size_t>(side_) * static_cast<std::size_t>(side_));
  buf_.first_parts.resize(static_cast<std::size_t>(n_));
  buf_.first_paths.resize(static_cast<std::size_t>(n_));
  for (std::size_t i = 0; i < static_cast<std::size_t>(n_); ++i) {
    buf_.first_parts[i].assign(kActionCount, worst());
    buf_.first_paths[i].resize(kActionCount);
    for (auto& path : buf_.first_paths[i]) path.clear();
  }
  if (buf_.layers.size() < static_cast<std::size_t>(D_))
    buf_.layers.resize(static_cast<std::size_t>(D_));
}

long MergedSearch::run() {
  for (int i = 0; i < n_; ++i) {
    if (!share_earlier_search(i)) search_strategy(i);
  }
  return expanded_;
}

const std::vector<std::vector<CostParts>>& MergedSearch::first_action_parts() const {
  return buf_.first_parts;
}

const std::vector<std::vector<std::vector<Action>>>& MergedSearch::first_action_paths() const {
  return buf_.first_paths;
}

// Copies the result of an earlier strategy's search whose asked nodes all agree with this
// strategy's unseen actions (5), when there is one.
bool MergedSearch::share_earlier_search(int strategy) {
  for (const Searched& r : buf_.searched) {
    bool same = true;
    for (std::size_t q = r.begin; q < r.end && same; ++q) {
      same = bank_.unseen_action(strategy, buf_.asked_log[q]) ==
             bank_.unseen_action(r.strategy, buf_.asked_log[q]);
    }
    if (same) {
      const auto i = static_cast<std::size_t>(strategy);
      buf_.first_parts[i] = buf_.first_parts[static_cast<std::size_t>(r.strategy)];
      buf_.first_paths[i] = buf_.first_paths[static_cast<std::size_t>(r.strategy)];
      return true;
    }
  }
  return false;
}

// Alg. 1, lines 10-22, for strategy pi_i: the DAG below the root solved depth first (1), and
// the best branch under each first action.
void MergedSearch::search_strategy(int strategy) {
  begin_strategy(strategy);
  buf_.layers[0].push_back(State{root_local_, root_heading_, Action::Stay, false,
                                 chain_at(0, root_hider_), kEnd, Best{}});
  if (D_ == 1) {
    solve<true, true>(0, 0);
  } else {
    solve<false, true>(0, 0);
  }
  follow_best_branches(strategy);
}

// Clears what one strategy's search fills: the asked nodes, the states, the chains and the
// dense index (by a new stamp).
void MergedSearch::begin_strategy(int strategy) {
  strategy_ = strategy;
  if (++buf_.asked_run == 0) {  // wrapped around: clear for real
    std::fill(buf_.asked_mark.begin(), buf_.asked_mark.end(), 0);
    buf_.asked_run = 1;
  }
  buf_.asked.clear();
  for (auto& l : buf_.layers) l.clear();
  for (std::size_t t = 0; t <= static_cast<std::size_t>(D_); ++t) {
    buf_.chains[t].clear();
    buf_.chain_of[t].clear();
    buf_.chain_named[t].clear();
  }
  buf_.chain_bits.clear();
  if (++buf_.stamp == 0) {  // wrapped around: clear for real
    std::fill(buf_.slots.begin(), buf_.slots.end(), Slot{});
    buf_.stamp = 1;
  }
  slots_used_ = 0;
  root_child_.fill(kEnd);
  first_ = buf_.first_parts[static_cast<std::size_t>(strategy)].data();
}

// The branch under each first action, followed down the best children; a catch or a leaf ends
// it. Then notes the search as one a later strategy may share (5).
void MergedSearch::follow_best_branches(int strategy) {
  for (Action a : kAllActions) {
    if (w_.neighbor(root_node_, a) < 0) continue;
    auto& path = buf_.first_paths[static_cast<std::size_t>(strategy)][static_cast<std::size_t>(a)];
    path.push_back(a);
    for (int d = 1, c = root_child_[static_cast<std::size_t>(a)]; c >= 0; ++d) {
      const State& state = buf_.layers[static_cast<std::size_t>(d)][static_cast<std::size_t>(c)];
      path.push_back(state.best_action);
      c = state.best_child;
    }
  }
  buf_.searched.push_back(
      Searched{strategy, buf_.asked_log.size(), buf_.asked_log.size() + buf_.asked.size()});
  buf_.asked_log.insert(buf_.asked_log.end(), buf_.asked.begin(), buf_.asked.end());
}

void MergedSearch::walk_hider(int strategy, const std::vector<Pose>& seekers,
                              std::vector<Pose>& out) {
  out.clear();
  out.reserve(seekers.size());
  out.push_back(root_hider_pose_);
  Hider h = root_hider_;
  for (std::size_t d = 0; d + 1 < seekers.size(); ++d) {
    const int s = w_.node_of(seekers[d].cell);
    h = respond(
        strategy, h,
        vis_.sees(h.node, h.heading, s) ? static_cast<int>(pose_code(s, seekers[d].heading)) : -1);
    out.push_back(Pose{w_.cell_of(h.node), h.heading});
  }
}

// The strategy's unseen action at a node, the only place the search reads the strategy: the
// node is noted as asked (5).
[[gnu::always_inline]] inline Action MergedSearch::unseen_action(int strategy, int node) {
  if (buf_.asked_mark[static_cast<std::size_t>(node)] != buf_.asked_run) {
    buf_.asked_mark[static_cast<std::size_t>(node)] = buf_.asked_run;
    buf_.asked.push_back(node);
  }
  return bank_.unseen_action(strategy, node);
}

// The evasive step of a hider on `node` from a seeker believed at pose code `seen`: the same for
// every strategy, from the bank's table.
Action MergedSearch::evasive(int node, int seen) const {
  return bank_.evasive_step(node, seen / kHeadingCount, static_cast<Heading>(seen % kHeadingCount));
}

// The hider's step given the seeker pose it sees now (or -1): predict() on nodes.
MergedSearch::Hider MergedSearch::respond(int strategy, const Hider& h, int seen) {
  Hider next = h;
  if (seen >= 0) {
    next.estimate = seen;
  } else if (h.estimate >= 0 &&
             !vis_.sees(h.estimate / kHeadingCount,
                        static_cast<Heading>(h.estimate % kHeadingCount), h.node)) {
    next.estimate = -1;
  }
  // Under the paper's evasion rule a hider at its spot stays whatever it sees, which reads the
  // strategy only through its unseen action here, noted as asked (5).
  Action a;
  if (next.estimate >= 0 && evasion_ == EvasionRule::OnTheWay) {
    const Action unseen = unseen_action(strategy, h.node);
    a = evades(evasion_, unseen == Action::Stay) ? evasive(h.node, next.estimate) : unseen;
  } else {
    a = next.estimate >= 0 ? evasive(h.node, next.estimate) : unseen_action(strategy, h.node);
  }
  next.node = w_.neighbor(h.node, a);
  if (is_move(a)) next.heading = action_heading(a);
  return next;
}

// The chain of hider state h at depth t under the current strategy, numbering it (and its rest)
// when new (3).
int MergedSearch::chain_at(int depth, const Hider& h) {
  const auto u = static_cast<std::size_t>(depth);
  const std::uint64_t code = hider_code(h);
  if (const int* known = buf_.chain_of[u].find(code)) return *known;
  const int next = depth < D_ ? chain_at(depth + 1, respond(strategy_, h, -1)) : -1;
  const std::uint64_t name =
      (pose_code(h.node, h.heading) << 32) | static_cast<std::uint64_t>(next + 1);
  int id;
  if (const int* named = buf_.chain_named[u].find(name)) {
    id = *named;
  } else {
    id = new_chain(depth, h, next);
    buf_.chain_named[u].insert(name, id);
  }
  buf_.chain_of[u].insert(code, id);
  return id;
}

// What the hider in `state` sees of the seeker's reach (4), as bits by local number: a row of
// the square at a time where its side allows, else cell by cell.
void MergedSearch::see_reach(const Hider& state, std::vector<std::uint64_t>& bits) const {
  const auto side = static_cast<std::size_t>(side_);
  if (side_ > 57) {
    for (std::size_t k = 0; k < buf_.box_node.size(); ++k) {
      const int v = buf_.box_node[k];
      if (v >= 0 && vis_.sees(state.node, state.heading, v))
        bits[k >> 6] |= std::uint64_t{1} << (k & 63);
    }
    return;
  }
  for (std::size_t r = 0; r < side; ++r) {
    const std::uint64_t run =
        vis_.sees_run(state.node, state.heading, root_cell_.row + static_cast<int>(r) - (D_ - 1),
                      root_cell_.col - (D_ - 1), side_);
    if (run == 0) continue;
    const std::size_t at = r * side, w = at >> 6, off = at & 63;
    bits[w] |= run << off;
    if (off + side > 64) bits[w + 1] |= run >> (64 - off);
  }
}

// Numbers a new chain of depth t: its pose is that of `state`, its rest chain `next`.
int MergedSearch::new_chain(int depth, const Hider& state, int next) {
  const auto u = static_cast<std::size_t>(depth);
  const int id = static_cast<int>(buf_.chains[u].size());
  const std::size_t at = buf_.chain_bits.size();
  if (depth < D_) {  // the union of what the hider sees from depth t to D - 1, over the reach
    std::fill(buf_.view.begin(), buf_.view.end(), 0);
    see_reach(state, buf_.view);
    buf_.chain_bits.insert(buf_.chain_bits.end(), buf_.view.begin(), buf_.view.end());
    if (depth + 1 < D_) {
      const std::size_t rest = buf_.chains[u + 1][static_cast<std::size_t>(next)].sees;
      for (std::size_t k = 0; k < words_; ++k) buf_.chain_bits[at + k] |= buf_.chain_bits[rest + k];
    }
  }
  Chain made{state, next, at};
  made.cdp = cdp_term_ ? ctx_.distance_to_critical(state.node) : 0;
  made.near = cdp_term_ && ctx_.distance_to_critical(state.node) <= config_.approach_distance;
  buf_.chains[u].push_back(made);
  return id;
}

// The best branch below state k of depth d (1), stored in the state with its best action and
// child.
template <bool Leaf, bool Root>
void MergedSearch::solve(int depth, int k) {
  ++expanded_;
  const auto ud = static_cast<std::size_t>(depth);
  const State state = buf_.layers[ud][static_cast<std::size_t>(k)];
  const int s_node = buf_.box_node[static_cast<std::size_t>(state.local)];
  const Chain& chain = buf_.chains[ud][static_cast<std::size_t>(state.chain)];
  const Hider h = chain.hider;
  // The legal moves, one bit per action: the states loop over the set bits rather than test
  // every action (a test whose outcome changes from node to node, which the processor
  // mispredicts).
  const Here here{depth,
                  state.local,
                  s_node,
                  state.heading,
                  h,
                  &chain,
                  vis_.sees(h.node, h.heading, s_node),
                  w_.neighbors(s_node),
                  w_.legal_moves(s_node)};
  Choice choice;
  if constexpr (Leaf) {
    score_leaves<Root>(here, choice);
  } else {
    expand_children<Root>(here, choice);
  }
  offer_up(buf_.layers[ud][static_cast<std::size_t>(k)], state.penalty, choice);
}

// Takes the candidate branch under action a when strictly better than the best so far (1). At
// the root it also keeps the branch as the best under that first action.
template <bool Root>
[[gnu::always_inline]] inline void MergedSearch::consider(Choice& choice, Action a, double value,
                                                          std::uint64_t info, int child) {
  if constexpr (Root) {
    CostParts& p = first_[static_cast<std::size_t>(a)];
    p.cdp_distance = cdp_of(info);
    p.task = task_of(info);
    p.cone_steps = cone_of(info);
    p.end_depth = end_of(info);
    p.caught = caught_of(info);
    p.value = value;
    root_child_[static_cast<std::size_t>(a)] = child;
  }
  // As selects rather than a branch: which candidate wins is hard to predict, and a mispredicted
  // branch costs more than the selects.
  const bool take = (value < choice.best.value) |
                    ((value == choice.best.value) & (end_of(info) < end_of(choice.best.info)));
  choice.best.value = take ? value : choice.best.value;
  choice.best.info = take ? info : choice.best.info;
  choice.move = take ? static_cast<std::uint32_t>(child) | (static_cast<std::uint64_t>(a) << 32)
                     : choice.move;
}

// What a state offers the one above: its best with the penalty of arriving there (1).
[[gnu::always_inline]] inline void MergedSearch::offer_up(State& out, bool penalty,
                                                          Choice choice) const {
  out.best_action = static_cast<Action>(choice.move >> 32);
  out.best_child = static_cast<int>(static_cast<std::uint32_t>(choice.move));
  if (penalty) {  // a caught branch keeps its penalties in its parts, as in the tree
    const std::uint64_t info = choice.best.info;
    choice.best.info = pack(task_of(info) + cone_penalty_, cdp_of(info), cone_of(info) + 1,
                            end_of(info), caught_of(info));
    choice.best.value = eq2_value(caught_of(info), cdp_of(info), task_of(info) + cone_penalty_);
  }
  out.in = choice.best;
}

// Eq. 2 at the horizon: the nine leaves below a state of depth D - 1, as one integer minimum
// where that is exact (6), else one by one.
template <bool Root>
[[gnu::always_inline]] inline void MergedSearch::score_leaves(const Here& here, Choice& choice) {
  const LeafHider leaf = leaf_hider(here);
  const int least = least_leaf_key(here, leaf);
  const int task = least >> 4;
  // The check of (6): the least key is the best leaf unless rounding merged two tasks' values.
  if (!fast_leaves_ || Root ||
      !(least < 16 || eq2_value(false, leaf.cdp, task + 1) > eq2_value(false, leaf.cdp, task))) {
    score_leaves_by_value<Root>(here, leaf, choice);
    return;
  }
  const auto a = static_cast<Action>(least & 15);
  if (least < 16) {
    choice.best = Best{0.0, pack(0, 0, 0, D_, true)};
  } else {
    const Hider& h1 = leaf.hider;
    const int s1 = here.neighbors[static_cast<std::size_t>(a)];
    const bool cone = leaf.near && vis_.sees(h1.node, h1.heading, s1);
    choice.best = Best{eq2_value(false, leaf.cdp, task), pack(task, leaf.cdp, cone, D_, false)};
  }
  choice.move = static_cast<std::uint32_t>(kEnd) | (static_cast<std::uint64_t>(a) << 32);
}

// The hider's pose at D below a state of depth D - 1, shared by all nine leaves (6): its
// response when it sees the seeker, else the end of its chain, whose CDP terms are known.
[[gnu::always_inline]] inline MergedSearch::LeafHider MergedSearch::leaf_hider(const Here& here) {
  if (here.sighted) {
    const Hider h1 =
        respond(strategy_, here.hider, static_cast<int>(pose_code(here.seeker, here.heading)));
    return LeafHider{h1, cdp_term_ ? ctx_.distance_to_critical(h1.node) : 0,
                     cdp_term_ && ctx_.distance_to_critical(h1.node) <= config_.approach_distance,
                     leaf_row(h1.node)};
  }
  const Chain& end =
      buf_.chains[static_cast<std::size_t>(D_)][static_cast<std::size_t>(here.chain->next)];
  return LeafHider{end.hider, end.cdp, end.near, leaf_row(end.hider.node)};
}

// The least leaf key (6) when the seeker is at least two steps from the hider's pose at D: the
// first move in action order that gains a step without drawing a cone penalty. Else (no such
// move, or closer) the largest int.
[[gnu::always_inline]] inline int MergedSearch::first_gaining_move(const Here& here,
                                                                   const LeafHider& leaf) const {
  const Hider& h1 = leaf.hider;
  if (const int gap = leaf.to[here.seeker]; gap >= 2) {
    const bool avoid_cone = leaf.near && cone_penalty_ > 0;  // a penalty of 0 costs nothing
    for (std::uint32_t moves = here.legal; moves != 0; moves &= moves - 1) {
      const int a = std::countr_zero(moves);
      const int s1 = here.neighbors[a];
      if (leaf.to[s1] == gap - 1 && !(avoid_cone && vis_.sees(h1.node, h1.heading, s1))) {
        return (gap - 1) * 16 + a;
      }
    }
  }
  return std::numeric_limits<int>::max();
}

// The least of the nine leaves' integer keys, task * 16 + action or the action alone for a catch
// (6).
[[gnu::always_inline]] inline int MergedSearch::least_leaf_key(const Here& here,
                                                               const LeafHider& leaf) const {
  int least = first_gaining_move(here, leaf);
  if (least != std::numeric_limits<int>::max()) return least;
  const Hider& h1 = leaf.hider;
  for (Action a : kAllActions) {
    const bool legal_move = here.neighbors[static_cast<std::size_t>(a)] >= 0;
    const int s1 = legal_move ? here.neighbors[static_cast<std::size_t>(a)]
                              : here.seeker;  // an illegal move reads a real node, and is dropped
    const bool caught = is_catch(catch_rule_, here.seeker, s1, here.hider.node, h1.node);
    const bool cone = leaf.near & vis_.sees(h1.node, h1.heading, s1);  // the cone penalty
    const int task = leaf.to[s1] + (cone ? cone_penalty_ : 0);
    const int key = (caught ? 0 : task * 16) + static_cast<int>(a);
    least = legal_move ? std::min(least, key) : least;
  }
  return least;
}

// The nine leaves compared by value one by one, as the tree does.
template <bool Root>
[[gnu::always_inline]] inline void MergedSearch::score_leaves_by_value(const Here& here,
                                                                       const LeafHider& leaf,
                                                                       Choice& choice) {
  const Hider& h1 = leaf.hider;
  for (Action a : kAllActions) {
    const int s1 = here.neighbors[static_cast<std::size_t>(a)];
    if (s1 < 0) continue;
    if (is_catch(catch_rule_, here.seeker, s1, here.hider.node, h1.node)) {
      consider<Root>(choice, a, 0.0, pack(0, 0, 0, D_, true), kEnd);
      continue;
    }
    const bool cone = leaf.near && vis_.sees(h1.node, h1.heading, s1);  // the cone penalty
    const int t = leaf.to[s1] + (cone ? cone_penalty_ : 0);
    consider<Root>(choice, a, eq2_value(false, leaf.cdp, t), pack(t, leaf.cdp, cone, D_, false),
                   kEnd);
  }
}

// Alg. 1's expansion of a state above depth D - 1: each legal seeker action, against the
// hider's one response (its chain's next pose, or its response to the seeker it sees), into a
// state of the next depth that is merged with its equals (2, 3) and solved once.
template <bool Root>
[[gnu::always_inline]] inline void MergedSearch::expand_children(const Here& here, Choice& choice) {
  const int d = here.depth;
  const NextChain next = next_chain(here);
  for (std::uint32_t moves = here.legal; moves != 0; moves &= moves - 1) {
    const auto a = static_cast<Action>(std::countr_zero(moves));
    const int s1 = here.neighbors[static_cast<std::size_t>(a)];
    if (is_catch(catch_rule_, here.seeker, s1, here.hider.node, next.hider.node)) {
      consider<Root>(choice, a, 0.0, pack(0, 0, 0, d + 1, true), kEnd);
      continue;
    }
    const Heading heading1 = is_move(a) ? action_heading(a) : here.heading;
    const int local1 = here.local + local_step_[static_cast<std::size_t>(a)];
    const int c =
        child_state(d, next, local1, s1, heading1, seeker_code(d, next, local1, s1, heading1));
    const Best& b = buf_.layers[static_cast<std::size_t>(d) + 1][static_cast<std::size_t>(c)].in;
    consider<Root>(choice, a, b.value, b.info, c);
  }
}

// The hider's chain at depth d + 1 below a state, the same for every seeker action: the next of
// its chain, or the chain of its response when it sees the seeker (3). Gives the chain a block
// of slots for the states of depth d + 1 that have it, when it has none yet.
[[gnu::always_inline]] inline MergedSearch::NextChain MergedSearch::next_chain(const Here& here) {
  const int c1 = here.sighted
                     ? chain_at(here.depth + 1,
                                respond(strategy_, here.hider,
                                        static_cast<int>(pose_code(here.seeker, here.heading))))
                     : here.chain->next;
  Chain& chain1 =
      buf_.chains[static_cast<std::size_t>(here.depth) + 1][static_cast<std::size_t>(c1)];
  if (chain1.slots == kNoSlots) {
    chain1.slots = slots_used_;
    slots_used_ += per_chain_;
    if (buf_.slots.size() < slots_used_) buf_.slots.resize(slots_used_);  // new slots carry stamp 0
  }
  // Offsets, not pointers: deeper states may grow chain_bits and the pool of slots.
  return NextChain{c1, chain1.hider, chain1.near, chain1.sees, chain1.slots};
}

// The seeker's heading code in the key of a state of depth d + 1 on node s1 (2): 8 when no pose
// of the hider's chain before D sees the cell; else, with m the first depth at which one does,
// the evasive step from the seeker's pose there (9 .. 17) when m is D - 1, and the heading
// (0 .. 7) otherwise.
[[gnu::always_inline]] inline std::size_t MergedSearch::seeker_code(int depth,
                                                                    const NextChain& next,
                                                                    int local1, int s1,
                                                                    Heading heading1) const {
  if (!((buf_.chain_bits[next.sees + (static_cast<std::size_t>(local1) >> 6)] >> (local1 & 63)) &
        1u))
    return kHeadingCount;
  int m = depth + 1, cm = next.id;
  for (;;) {
    const Chain& at = buf_.chains[static_cast<std::size_t>(m)][static_cast<std::size_t>(cm)];
    if (vis_.sees(at.hider.node, at.hider.heading, s1)) break;
    cm = at.next;
    ++m;  // a pose at depth <= D - 1 sees the cell, so this stops by then
  }
  if (m + 1 != D_) return static_cast<std::size_t>(heading1);
  const Hider& hm = buf_.chains[static_cast<std::size_t>(m)][static_cast<std::size_t>(cm)].hider;
  return kHeadingCount + 1 +
         static_cast<std::size_t>(evasive(hm.node, static_cast<int>(pose_code(s1, heading1))));
}

// The state of depth d + 1 with the seeker on local node `local1` (node s1) and heading code
// `code`, and the hider on chain `next`: the one already made (merged, and solved), else a new
// one, solved now (1).
[[gnu::always_inline]] inline int MergedSearch::child_state(int depth, const NextChain& next,
                                                            int local1, int s1, Heading heading1,
                                                            std::size_t code) {
  auto& layer = buf_.layers[static_cast<std::size_t>(depth) + 1];
  Slot& slot = buf_.slots[next.slots + static_cast<std::size_t>(local1) * kCodes + code];
  if (slot.stamp == buf_.stamp) return slot.state;
  const int c = static_cast<int>(layer.size());
  slot.stamp = buf_.stamp;
  slot.state = c;  // before solving it: that may grow the pool, and move `slot`
  const bool penalty = next.near && vis_.sees(next.hider.node, next.hider.heading, s1);
  layer.push_back(State{local1, heading1, Action::Stay, penalty, next.id, kEnd, Best{}});
  if (depth + 2 == D_) {
    solve<true, false>(depth + 1, c);
  } else {
    solve<false, false>(depth + 1, c);
  }
  return c;
}

}  // namespace cdp::detail
