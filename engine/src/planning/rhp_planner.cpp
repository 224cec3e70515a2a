#include "cdp/planning/rhp_planner.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "planner_context.hpp"
#include "watch_terms.hpp"

namespace cdp {

using detail::better;
using detail::StampedMap;
using detail::worst;

RhpPlanner::RhpPlanner(const PolicyBank& bank, const CdpMap& cdp, const RhpConfig& config)
    : bank_(bank), cdp_(cdp), config_(config) {
  if (config_.horizon < 1)
    throw std::invalid_argument("RhpPlanner: the horizon must be at least 1");
  if (config_.cdp_radius < 0 || config_.approach_distance < 0 || config_.cone_penalty < 0 ||
      config_.alternatives < 0) {
    throw std::invalid_argument(
        "RhpPlanner: radius, approach distance, penalty and alternatives must be >= 0");
  }
  if (!(config_.lambda_cdp >= 0 && config_.lambda_task >= 0 && config_.cost_offset >= 0)) {
    throw std::invalid_argument("RhpPlanner: the weights and the offset must be >= 0");
  }
  if (cdp_.node_count() != bank_.world().node_count())
    throw std::invalid_argument("RhpPlanner: CDP map of another world");
  if (config_.watch) check_watch_config();
}

void RhpPlanner::check_watch_config() const {
  // A negative lambda3 would make every uncaught branch cheaper than a catch (value 0).
  if (!(config_.lambda_watch >= 0 && std::isfinite(config_.lambda_watch))) {
    throw std::invalid_argument("RhpPlanner: lambda_watch must be a number >= 0");
  }
  if (!(config_.intercept_belief > 0 && config_.intercept_belief <= 1)) {
    throw std::invalid_argument("RhpPlanner: intercept_belief must be in (0, 1]");
  }
  // The exact-state search packs a state in 64 bits (rhp_watch.cpp): the seeker's cell in the
  // square of side 2D - 1 and its heading in 18 bits, each hider pose code in 23.
  const long long side = 2LL * config_.horizon - 1;
  const long long poses = static_cast<long long>(bank_.world().node_count()) * kHeadingCount;
  if (poses + 1 >= (1LL << 23) || side * side * kHeadingCount >= (1LL << 18)) {
    throw std::invalid_argument(
        "RhpPlanner: cdp-watch's search holds maps of up to 1 million cells and horizons up to 91");
  }
}

RhpPlanner::Context RhpPlanner::context(const Pose& hider) const {
  Context ctx;
  ctx.world = &bank_.world();
  const int h = ctx.world->node_of(hider.cell);
  if (config_.influence) {
    for (int c : cdp_.critical_nodes()) {
      if (ctx.world->distances().between(h, c) <= config_.cdp_radius) ctx.critical.push_back(c);
    }
  }
  ctx.to_crit.assign(static_cast<std::size_t>(ctx.world->node_count()), -1);
  return ctx;
}

void RhpPlanner::walk_predicted(int strategy, const Pose& hider, const std::vector<Pose>& seekers,
                                std::vector<Pose>& out) const {
  out.assign(1, hider);
  PredictedHider h{hider, std::nullopt};
  for (std::size_t d = 0; d + 1 < seekers.size(); ++d) {
    h = predict(strategy, h, seekers[d]);
    out.push_back(h.pose);
  }
}

PredictedHider RhpPlanner::predict(int strategy, const PredictedHider& hider,
                                   const Pose& seeker) const {
  return respond(
      strategy, hider,
      bank_.world().sees(hider.pose, seeker.cell) ? std::optional<Pose>(seeker) : std::nullopt);
}

PredictedHider RhpPlanner::respond(int strategy, const PredictedHider& hider,
                                   const std::optional<Pose>& seen) const {
  const World& w = bank_.world();
  PredictedHider next = hider;
  // The behaviour tree's memory update and branches (hider/strategy.hpp), from tables.
  if (seen) {
    next.estimate = seen;
  } else if (next.estimate && !w.sees(*next.estimate, hider.pose.cell)) {
    next.estimate.reset();
  }
  // The strategy's unseen action is Stay at its spot alone (a shortest path's first move
  // elsewhere), so "at its spot" reads as that.
  const Action unseen = bank_.unseen_action(strategy, w.node_of(hider.pose.cell));
  const bool evade = next.estimate && evades(bank_.rules().evasion, unseen == Action::Stay);
  // The bank's table of evasive steps, equal to evasive_action (tests/engine/policy_bank_test.cpp).
  const Action a = evade
                       ? bank_.evasive_step(w.node_of(hider.pose.cell),
                                            w.node_of(next.estimate->cell), next.estimate->heading)
                       : unseen;
  next.pose = Grid::apply(hider.pose, a);
  return next;
}

bool RhpPlanner::draws_penalty(const Context& ctx, const Pose& hider, const Pose& seeker) const {
  const World& w = bank_.world();
  return config_.influence && !ctx.critical.empty() &&
         ctx.distance_to_critical(w.node_of(hider.cell)) <= config_.approach_distance &&
         w.sees(hider, seeker.cell);
}

Plan RhpPlanner::search_tree(const Pose& seeker, const Pose& hider,
                             const Eigen::VectorXd& belief) const {
  const World& w = bank_.world();
  const Context ctx = context(hider);
  const int D = config_.horizon;
  const int n = bank_.size();
  const bool cdp_term = config_.influence && !ctx.critical.empty();
  const CatchRule catch_rule = bank_.rules().catch_rule;
  const detail::WatchTerms watch(bank_, config_, belief);
  Plan plan;

  std::vector<std::vector<CostParts>> first_parts(static_cast<std::size_t>(n),
                                                  std::vector<CostParts>(kActionCount, worst()));
  std::vector<std::vector<std::vector<Action>>> first_paths(
      static_cast<std::size_t>(n), std::vector<std::vector<Action>>(kActionCount));

  for (int i = 0; i < n; ++i) {
    const HiderStrategy& strategy = bank_.strategy(i);
    std::vector<Action> path;
    CostParts best = worst();
    std::vector<Action> best_path;
    // Alg. 1, lines 10-22, as a depth-first walk of the literal tree: at every node the hider's
    // action comes from its behaviour tree, and every seeker action is expanded.
    const auto expand = [&](const auto& self, int d, const Pose& s, const Pose& h,
                            const HiderMemory& memory, CostParts acc) -> void {
      ++plan.expanded;
      if (d == D) {
        // cdp-watch: a learned strategy is intercepted, and has no CDP left to steer to.
        const bool intercept = watch.intercepts(i);
        acc.cdp_distance = cdp_term && !intercept ? ctx.distance_to_critical(w.node_of(h.cell)) : 0;
        acc.task += intercept ? watch.intercept_time(i, w.node_of(s.cell), w.node_of(h.cell))
                              : w.distance(s.cell, h.cell);
        acc.intercept = intercept;
        acc.end_depth = D;
        acc.value = watch.value(acc);
        if (better(acc, best)) {
          best = acc;
          best_path = path;
        }
        return;
      }
      HiderMemory mem = memory;
      const HiderObservation obs{h, w.sees(h, s.cell) ? std::optional<Pose>(s) : std::nullopt, d};
      const Pose h1 = Grid::apply(h, strategy.act(obs, mem));
      for (Action a : kAllActions) {
        if (!w.grid().is_legal(s.cell, a)) continue;
        if (d == 0) {  // the root's children one by one: the best branch under each first action
          best = worst();
          best_path.clear();
        }
        const Pose s1 = Grid::apply(s, a);
        path.push_back(a);
        if (is_catch(catch_rule, s.cell, s1.cell, h.cell, h1.cell)) {
          ++plan.expanded;
          CostParts c = acc;
          c.caught = true;
          c.end_depth = d + 1;
          c.cdp_distance = 0;
          c.value = 0;
          if (better(c, best)) {
            best = c;
            best_path = path;
          }
        } else {
          CostParts next = acc;
          if (draws_penalty(ctx, h1, s1)) {
            next.task += config_.cone_penalty;
            ++next.cone_steps;
          }
          watch.add_step(next, s1, h1);
          self(self, d + 1, s1, h1, mem, next);
        }
        if (d == 0) {
          first_parts[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)] = best;
          first_paths[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)] = best_path;
        }
        path.pop_back();
      }
    };
    expand(expand, 0, seeker, hider, HiderMemory{}, CostParts{});
  }
  // The hider along a branch's seeker poses, as the tree predicts it: predict() step by step.
  const auto walk_hider = [&](int i, const std::vector<Pose>& seekers, std::vector<Pose>& out) {
    walk_predicted(i, hider, seekers, out);
  };
  return finish(std::move(plan), ctx, watch, seeker, hider, belief, first_parts, first_paths,
                walk_hider);
}

Plan RhpPlanner::search_merged(const Pose& seeker, const Pose& hider,
                               const Eigen::VectorXd& belief) const {
  // cdp-watch scores the seeker's own view, so its heading always counts, and its branches
  // add a term per step: it has its own exact search (rhp_watch.cpp).
  if (config_.watch) return search_watch(seeker, hider, belief);
  const World& w = bank_.world();
  const VisibilityTable& vis = w.visibility();
  const DistanceTable& dist = w.distances();
  const Context ctx = context(hider);
  const int D = config_.horizon;
  const int n = bank_.size();
  const bool cdp_term = config_.influence && !ctx.critical.empty();
  const bool near_term = config_.influence && !ctx.critical.empty();
  const CatchRule catch_rule = bank_.rules().catch_rule;
  const EvasionRule evasion = bank_.rules().evasion;
  Plan plan;

  // Everything on node numbers: the same rules as predict() and the literal tree, without
  // converting cells in the inner loop.
  struct Seeker {
    int node;
    Heading heading;
  };
  struct Hider {
    int node = -1;
    Heading heading = Heading::E;
    int estimate = -1;  // the remembered seeker pose as node * 8 + heading, or -1
  };
  const auto pose_code = [](int node, Heading heading) -> std::uint64_t {
    return static_cast<std::uint64_t>(node) * kHeadingCount + static_cast<std::uint64_t>(heading);
  };
  const auto hider_code = [&](const Hider& h) -> std::uint64_t {
    return (pose_code(h.node, h.heading) << 21) | static_cast<std::uint64_t>(h.estimate + 1);
  };
  // The strategy enters the search only through its unseen actions, bank_.unseen_action(i,
  // node), and the search asks for them here alone: every node it asks about is noted (once)
  // in `asked`. See the sharing of a search between strategies below.
  thread_local std::vector<std::uint32_t> asked_mark;  // node -> the run that noted it
  thread_local std::uint32_t asked_run = 0;
  thread_local std::vector<int> asked;
  if (asked_mark.size() != static_cast<std::size_t>(w.node_count())) {
    asked_mark.assign(static_cast<std::size_t>(w.node_count()), 0);
    asked_run = 0;
  }
  const auto unseen_action = [&](int i, int node) {
    if (asked_mark[static_cast<std::size_t>(node)] != asked_run) {
      asked_mark[static_cast<std::size_t>(node)] = asked_run;
      asked.push_back(node);
    }
    return bank_.unseen_action(i, node);
  };
  // The evasive step of a hider on `node` from a seeker believed at pose code `seen`: the same
  // for every strategy, from the bank's table.
  const auto evasive = [&](int node, int seen) -> Action {
    return bank_.evasive_step(node, seen / kHeadingCount,
                              static_cast<Heading>(seen % kHeadingCount));
  };
  // The hider's step given the seeker pose it sees now (or -1): predict() on nodes.
  const auto respond_node = [&](int i, const Hider& h, int seen) {
    Hider next = h;
    if (seen >= 0) {
      next.estimate = seen;
    } else if (h.estimate >= 0 &&
               !vis.sees(h.estimate / kHeadingCount,
                         static_cast<Heading>(h.estimate % kHeadingCount), h.node)) {
      next.estimate = -1;
    }
    // Under the paper's evasion rule a hider at its spot (the one node where its unseen action
    // is Stay) stays whatever it sees. The rule reads the strategy only through its unseen
    // action at this node, noted as asked, so sharing a search between strategies stays exact.
    Action a;
    if (next.estimate >= 0 && evasion == EvasionRule::OnTheWay) {
      const Action unseen = unseen_action(i, h.node);
      a = evades(evasion, unseen == Action::Stay) ? evasive(h.node, next.estimate) : unseen;
    } else {
      a = next.estimate >= 0 ? evasive(h.node, next.estimate) : unseen_action(i, h.node);
    }
    next.node = w.neighbor(h.node, a);
    if (is_move(a)) next.heading = action_heading(a);
    return next;
  };

  // The hider's chains. Until it sees the seeker, the hider moves the same whatever the seeker
  // does: from a hider state (pose, remembered seeker pose) at depth t, its poses at depths
  // t .. D when it sees nothing are one sequence, its chain. Two hider states with the same
  // chain have the same future under every seeker action sequence, by induction over the
  // depth: at each depth both stand on the same pose, so both see the seeker or neither does;
  // if both see it, both remember that same seeker pose and are the same state from then on;
  // if neither does, both take the next pose of their common chain, and their chains from
  // there are the rest of it. What a branch costs (catches, cone penalties, distances at the
  // end) depends only on the poses, so both give every branch the same parts and value, and
  // the same best branch with the same tie-breaking. The merged search therefore keys a state
  // by its chain, not by the hider's memory: a remembered seeker pose counts only as far as it
  // changes the hider's moves before the horizon. Chains are numbered per depth, exactly: a
  // chain at depth t is its pose at t and the number of its rest at depth t + 1, and at depth
  // D its pose alone, so two hider states get the same number exactly when their chains are
  // the same sequence. Each chain keeps one hider state that has it (any does, by the above),
  // the number of its rest, and the union of what the hider sees from its poses at depths
  // t .. D - 1 (where the hider still decides), as bits over nodes.
  static constexpr std::size_t kNoSlots = std::numeric_limits<std::size_t>::max();
  struct Chain {
    Hider hider;
    int next;                      // the chain of depth t + 1 it continues in, -1 at depth D
    std::size_t sees;              // offset of the union's words in chain_bits
    std::size_t slots = kNoSlots;  // offset of the index of the states with this chain, when any
    int cdp = 0;                   // the CDP term of its pose at t (0 without one)
    bool near = false;             // whether that pose is near a CDP (for the cone penalty)
  };
  const std::size_t words = (static_cast<std::size_t>(w.node_count()) + 63) / 64;
  thread_local std::vector<std::vector<Chain>> chains;
  thread_local std::vector<StampedMap<int>> chain_of;     // per depth: hider code -> chain
  thread_local std::vector<StampedMap<int>> chain_named;  // per depth: (pose, next chain) -> chain
  thread_local std::vector<std::uint64_t> chain_bits;
  std::vector<std::uint64_t> view(words);
  if (chains.size() < static_cast<std::size_t>(D) + 1) {
    chains.resize(static_cast<std::size_t>(D) + 1);
    chain_of.resize(static_cast<std::size_t>(D) + 1);
    chain_named.resize(static_cast<std::size_t>(D) + 1);
  }
  // The chain of hider state h at depth t, numbering it (and its rest) when new.
  const auto chain_at = [&](int i, int t, const Hider& h) -> int {
    const auto number = [&](const auto& self, int depth, const Hider& state) -> int {
      const auto u = static_cast<std::size_t>(depth);
      const std::uint64_t code = hider_code(state);
      if (const int* known = chain_of[u].find(code)) return *known;
      const int next = depth < D ? self(self, depth + 1, respond_node(i, state, -1)) : -1;
      const std::uint64_t name =
          (pose_code(state.node, state.heading) << 32) | static_cast<std::uint64_t>(next + 1);
      int id;
      if (const int* named = chain_named[u].find(name)) {
        id = *named;
      } else {
        id = static_cast<int>(chains[u].size());
        const std::size_t at = chain_bits.size();
        if (depth < D) {
          std::fill(view.begin(), view.end(), 0);
          vis.visible(state.node, state.heading).add_to(view);
          chain_bits.insert(chain_bits.end(), view.begin(), view.end());
          if (depth + 1 < D) {
            const std::size_t rest = chains[u + 1][static_cast<std::size_t>(next)].sees;
            for (std::size_t k = 0; k < words; ++k) chain_bits[at + k] |= chain_bits[rest + k];
          }
        }
        Chain made{state, next, at};
        made.cdp = cdp_term ? ctx.distance_to_critical(state.node) : 0;
        made.near = near_term && ctx.distance_to_critical(state.node) <= config_.approach_distance;
        chains[u].push_back(made);
        chain_named[u].insert(name, id);
      }
      chain_of[u].insert(code, id);
      return id;
    };
    return number(number, t, h);
  };

  // The seeker's reach, numbered locally: the states of a depth are indexed densely by (local
  // seeker node, heading code, chain). A move changes the row and the column by at most one,
  // so the seeker's cells at depths 0 .. D - 1 (the states' depths) lie in the square of side
  // 2D - 1 around its cell; a cell's local number is its place in that square, and a move adds
  // a fixed offset to it. No search of the reach is needed, and a state's neighbours are the
  // world's own table.
  const int side = 2 * D - 1;
  const std::size_t L = static_cast<std::size_t>(side) * static_cast<std::size_t>(side);
  thread_local std::vector<int> box_node;  // local number -> node, -1 where no playable cell
  box_node.resize(L);
  for (int r = 0; r < side; ++r) {
    for (int c = 0; c < side; ++c) {
      box_node[static_cast<std::size_t>(r * side + c)] =
          w.node_of(Cell{seeker.cell.row + r - (D - 1), seeker.cell.col + c - (D - 1)});
    }
  }
  std::array<int, kActionCount> local_step{};  // the change of local number a move makes
  for (Action a : kAllActions) {
    if (!is_move(a)) continue;
    const Offset o = heading_offset(action_heading(a));
    local_step[static_cast<std::size_t>(a)] = o.drow * side + o.dcol;
  }
  const int root_node = w.node_of(seeker.cell);
  const int root_local = (D - 1) * side + (D - 1);

  // The best branch below a state, packed: its value, and its integer parts in one word (task
  // in bits 0-31, CDP distance 32-47, cone steps 48-55, end depth 56-62, bit 63 a catch), so
  // that choosing the best of nine is a few conditional moves rather than branches.
  struct Best {
    double value = std::numeric_limits<double>::infinity();
    std::uint64_t info = std::uint64_t{0x7f} << 56;  // no branch yet: an end beyond every depth
  };
  const auto pack = [](int task, int cdp, int cone, int end, bool caught) -> std::uint64_t {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(task)) |
           (static_cast<std::uint64_t>(static_cast<std::uint16_t>(cdp)) << 32) |
           (static_cast<std::uint64_t>(static_cast<std::uint8_t>(cone)) << 48) |
           (static_cast<std::uint64_t>(end) << 56) | (caught ? std::uint64_t{1} << 63 : 0);
  };
  const auto task_of = [](std::uint64_t info) {
    return static_cast<int>(static_cast<std::uint32_t>(info));
  };
  const auto cdp_of = [](std::uint64_t info) { return static_cast<int>((info >> 32) & 0xffff); };
  const auto cone_of = [](std::uint64_t info) { return static_cast<int>((info >> 48) & 0xff); };
  const auto end_of = [](std::uint64_t info) { return static_cast<int>((info >> 56) & 0x7f); };
  const auto caught_of = [](std::uint64_t info) { return (info >> 63) != 0; };
  struct Node {
    int local;        // the seeker's node, locally numbered
    Heading heading;  // the seeker's heading
    Action best_action = Action::Stay;
    bool penalty = false;  // arriving here draws the cone penalty
    int chain = 0;         // the hider's chain at this depth
    int best_child = -2;   // the state below the best action, -2 for a catch or a leaf
    Best in;               // the best branch below, with the penalty of arriving here
  };
  constexpr int kEnd = -2;
  // Dense index of the states: each chain that states of the next depth have gets a block of
  // slots, one per seeker code (local node, heading code 0..17), each holding the state with
  // that seeker and that chain, valid when stamped with the current run. Blocks are handed
  // out from one pool per run, so nothing is cleared between runs.
  struct Slot {
    std::uint32_t stamp = 0;
    int state = -1;
  };
  thread_local std::vector<Slot> slots;
  thread_local std::uint32_t stamp = 0;
  constexpr std::size_t kCodes = 2 * kHeadingCount + 2;  // seeker codes per node, see below
  const std::size_t per_chain = L * kCodes;
  std::size_t slots_used = 0;

  // Reused across calls on this thread, as the layers below: they keep their capacity, so that
  // a decision allocates only the plan it returns.
  thread_local std::vector<std::vector<CostParts>> first_parts;
  thread_local std::vector<std::vector<std::vector<Action>>> first_paths;
  first_parts.resize(static_cast<std::size_t>(n));
  first_paths.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    first_parts[static_cast<std::size_t>(i)].assign(kActionCount, worst());
    first_paths[static_cast<std::size_t>(i)].resize(kActionCount);
    for (auto& path : first_paths[static_cast<std::size_t>(i)]) path.clear();
  }
  thread_local std::vector<std::vector<Node>> layers;
  if (layers.size() < static_cast<std::size_t>(D)) layers.resize(static_cast<std::size_t>(D));
  const Hider root_hider{w.node_of(hider.cell), hider.heading, -1};
  const double lc = config_.lambda_cdp, lt = config_.lambda_task;
  const int cone_penalty = config_.cone_penalty;
  const auto value_of = [&](bool caught, int cdp, int task) {
    return caught ? 0.0 : lc * cdp + lt * task;
  };
  const bool fast_leaves = lt > 0 && std::isfinite(lt) && std::isfinite(lc);

  // Sharing a search between strategies. The search for strategy i is a deterministic
  // function of the situation and of the strategy's unseen actions, which it reads only at the
  // nodes it notes in `asked`, each one's answer deciding what it asks next. So when strategy j
  // takes the same unseen action as an already searched strategy r at every node r's search
  // asked about, j's search would ask the same questions in the same order, get the same
  // answers and end with the same best branches, parts and paths: they are copied from r's.
  // Near the hider, strategies bound for different spots often move alike (they part at the
  // Critical Decision Points), so this saves whole searches. `searched` holds the strategies
  // searched in full, with the ranges of `asked_log` their searches asked about.
  thread_local std::vector<int> asked_log;
  struct Searched {
    int strategy;
    std::size_t begin, end;
  };
  std::vector<Searched> searched;
  asked_log.clear();

  for (int i = 0; i < n; ++i) {
    bool shared = false;
    for (const Searched& r : searched) {
      bool same = true;
      for (std::size_t q = r.begin; q < r.end && same; ++q) {
        same =
            bank_.unseen_action(i, asked_log[q]) == bank_.unseen_action(r.strategy, asked_log[q]);
      }
      if (same) {
        first_parts[static_cast<std::size_t>(i)] =
            first_parts[static_cast<std::size_t>(r.strategy)];
        first_paths[static_cast<std::size_t>(i)] =
            first_paths[static_cast<std::size_t>(r.strategy)];
        shared = true;
        break;
      }
    }
    if (shared) continue;
    if (++asked_run == 0) {  // wrapped around: clear for real
      std::fill(asked_mark.begin(), asked_mark.end(), 0);
      asked_run = 1;
    }
    asked.clear();
    for (auto& l : layers) l.clear();
    for (int t = 0; t <= D; ++t) {
      chains[static_cast<std::size_t>(t)].clear();
      chain_of[static_cast<std::size_t>(t)].clear();
      chain_named[static_cast<std::size_t>(t)].clear();
    }
    chain_bits.clear();
    if (++stamp == 0) {  // wrapped around: clear for real
      std::fill(slots.begin(), slots.end(), Slot{});
      stamp = 1;
    }
    slots_used = 0;
    std::array<int, kActionCount> root_child;
    root_child.fill(kEnd);
    CostParts* const first = first_parts[static_cast<std::size_t>(i)].data();

    // The best branch below state k of depth d, depth first: a state's children are solved
    // before it, and a child met again (merged) is already solved, since a state's
    // descendants lie deeper than it. The best is the first in action order among the equal,
    // as in the tree. `leaf` (std::true_type or std::false_type) tells whether d is D - 1, so
    // that the leaf states, half of all, are solved by a separate, non-recursive body that
    // the compiler can inline; `root` whether d is 0, the one state that also keeps the best
    // branch under each first action.
    const auto solve = [&](const auto& self, auto leaf, auto root, int d, int k) -> void {
      ++plan.expanded;
      const auto ud = static_cast<std::size_t>(d);
      const Node node = layers[ud][static_cast<std::size_t>(k)];
      const int s_node = box_node[static_cast<std::size_t>(node.local)];
      const Chain& chain = chains[ud][static_cast<std::size_t>(node.chain)];
      const Hider h = chain.hider;
      const bool sighted = vis.sees(h.node, h.heading, s_node);
      const int* nbn = w.neighbors(s_node);
      // The legal moves, one bit per action: the states loop over the set bits rather than
      // test every action (a test whose outcome changes from node to node, which the
      // processor mispredicts).
      const std::uint32_t legal_mask = w.legal_moves(s_node);
      Best best;
      std::uint64_t best_move =
          static_cast<std::uint32_t>(kEnd);  // the child in bits 0-31, the action above
      // Takes the candidate branch under action a when strictly better than the best so far:
      // a smaller value, or an equal value ending sooner, as better() in the tree, so that the
      // first in action order wins among equals.
      const auto consider = [&](bool legal, Action a, double value, std::uint64_t info, int child) {
        if constexpr (decltype(root)::value) {
          if (!legal) return;
          CostParts& p = first[static_cast<std::size_t>(a)];
          p.cdp_distance = cdp_of(info);
          p.task = task_of(info);
          p.cone_steps = cone_of(info);
          p.end_depth = end_of(info);
          p.caught = caught_of(info);
          p.value = value;
          root_child[static_cast<std::size_t>(a)] = child;
        }
        // As selects rather than a branch: which candidate wins is hard to predict, and a
        // mispredicted branch costs more than the selects.
        const bool take = legal & ((value < best.value) |
                                   ((value == best.value) & (end_of(info) < end_of(best.info))));
        best.value = take ? value : best.value;
        best.info = take ? info : best.info;
        best_move = take ? static_cast<std::uint32_t>(child) | (static_cast<std::uint64_t>(a) << 32)
                         : best_move;
      };
      if constexpr (decltype(leaf)::value) {
        // The leaves, scored inline. Every one shares the hider's next pose: its CDP distance,
        // and whether it is near a CDP (for the cone penalty), are the same for all nine.
        Hider h1;
        int leaf_cdp;
        bool leaf_near;
        if (sighted) {
          h1 = respond_node(i, h, static_cast<int>(pose_code(s_node, node.heading)));
          leaf_cdp = cdp_term ? ctx.distance_to_critical(h1.node) : 0;
          leaf_near = near_term && ctx.distance_to_critical(h1.node) <= config_.approach_distance;
        } else {
          const Chain& end =
              chains[static_cast<std::size_t>(D)][static_cast<std::size_t>(chain.next)];
          h1 = end.hider;
          leaf_cdp = end.cdp;
          leaf_near = end.near;
        }

        // The nine leaves as integer keys, task * 16 + action, or the action alone for a catch,
        // the least key being the best leaf: with lambda2 > 0 a leaf's value, lambda1 * cdp +
        // lambda2 * task, never decreases with its task (cdp is the same for all nine), and a
        // catch (value 0) beats every other leaf (value >= lambda2 > 0, the task being at least
        // 1 away from the hider); among equals the first in action order wins, as in the tree.
        // Two tasks could only give the same value if rounding merged them, which the check
        // below rules out (else, and at the root, the leaves are compared by value one by one).
        //   Where the seeker is gap >= 2 steps from the hider's pose at D, no leaf catches, and
        // each move's distance to it is gap - 1, gap or gap + 1 (the distance table counts the
        // same moves, which go both ways, so some move gains a step and none gains two): the
        // least key is then that of the first move in action order that gains a step without
        // drawing a cone penalty, when there is one, and the search for it stops there (most
        // leaf states end after a few moves instead of nine).
        int least = std::numeric_limits<int>::max();
        if (const int gap = dist.between(s_node, h1.node); gap >= 2) {
          const bool avoid_cone = leaf_near && cone_penalty > 0;  // a penalty of 0 costs nothing
          for (std::uint32_t moves = legal_mask; moves != 0; moves &= moves - 1) {
            const int a = std::countr_zero(moves);
            const int s1 = nbn[a];
            if (dist.between(s1, h1.node) == gap - 1 &&
                !(avoid_cone && vis.sees(h1.node, h1.heading, s1))) {
              least = (gap - 1) * 16 + a;
              break;
            }
          }
        }
        if (least == std::numeric_limits<int>::max()) {  // else found above
          for (Action a : kAllActions) {
            const bool legal_move = nbn[static_cast<std::size_t>(a)] >= 0;
            const int s1 = legal_move
                               ? nbn[static_cast<std::size_t>(a)]
                               : s_node;  // an illegal move reads a real node, and is dropped
            const bool caught = is_catch(catch_rule, s_node, s1, h.node, h1.node);
            const bool cone = leaf_near & vis.sees(h1.node, h1.heading, s1);  // the cone penalty
            const int task = dist.between(s1, h1.node) + (cone ? cone_penalty : 0);
            const int key = (caught ? 0 : task * 16) + static_cast<int>(a);
            least = legal_move ? std::min(least, key) : least;
          }
        }
        const int task = least >> 4;
        if (fast_leaves && d > 0 &&
            (least < 16 || value_of(false, leaf_cdp, task + 1) > value_of(false, leaf_cdp, task))) {
          const auto a = static_cast<Action>(least & 15);
          if (least < 16) {
            best = Best{0.0, pack(0, 0, 0, D, true)};
          } else {
            const int s1 = nbn[static_cast<std::size_t>(a)];
            const bool cone = leaf_near && vis.sees(h1.node, h1.heading, s1);
            best = Best{value_of(false, leaf_cdp, task), pack(task, leaf_cdp, cone, D, false)};
          }
          best_move = static_cast<std::uint32_t>(kEnd) | (static_cast<std::uint64_t>(a) << 32);
        } else {
          for (Action a : kAllActions) {
            const int s1 = nbn[static_cast<std::size_t>(a)];
            if (s1 < 0) continue;
            if (is_catch(catch_rule, s_node, s1, h.node, h1.node)) {
              consider(true, a, 0.0, pack(0, 0, 0, D, true), kEnd);
              continue;
            }
            const bool cone = leaf_near && vis.sees(h1.node, h1.heading, s1);  // the cone penalty
            const int t = dist.between(s1, h1.node) + (cone ? cone_penalty : 0);
            consider(true, a, value_of(false, leaf_cdp, t), pack(t, leaf_cdp, cone, D, false),
                     kEnd);
          }
        }
      } else {
        const int c1 =
            sighted
                ? chain_at(i, d + 1,
                           respond_node(i, h, static_cast<int>(pose_code(s_node, node.heading))))
                : chain.next;
        Chain& chain1 = chains[ud + 1][static_cast<std::size_t>(c1)];
        const Hider h1 = chain1.hider;
        const std::size_t sees1 = chain1.sees;  // an offset: deeper states may grow chain_bits
        const bool near1 = chain1.near;
        auto& next = layers[ud + 1];
        if (chain1.slots == kNoSlots) {
          chain1.slots = slots_used;
          slots_used += per_chain;
          if (slots.size() < slots_used) slots.resize(slots_used);  // new slots carry stamp 0
        }
        // An offset too: deeper states may grow the pool.
        const std::size_t chain_slots = chain1.slots;
        for (std::uint32_t moves = legal_mask; moves != 0; moves &= moves - 1) {
          const auto a = static_cast<Action>(std::countr_zero(moves));
          const int local1 = node.local + local_step[static_cast<std::size_t>(a)];
          const int s1 = nbn[static_cast<std::size_t>(a)];
          if (is_catch(catch_rule, s_node, s1, h.node, h1.node)) {
            consider(true, a, 0.0, pack(0, 0, 0, d + 1, true), kEnd);
            continue;
          }
          const Heading heading1 = is_move(a) ? action_heading(a) : node.heading;
          // A seeker pose in a key. Its heading matters to the future only through the hider:
          // a hider that sees the seeker remembers its pose, heading included, and evades out
          // of that cone. A move sets a new heading, so an old heading can only reach a
          // sighting through a chain of stays, along which the hider follows its chain (it
          // sees nothing before it sees the seeker). When no pose of the chain at depths
          // d+1 .. D-1 sees the seeker's cell, every heading of the seeker there has the same
          // future, and the key drops it (code 8): whatever the seeker does, the hider follows
          // the same chain until the seeker's first move, after which both seekers have the
          // same pose.
          //   When some pose of the chain sees the seeker's cell, let m be the first depth at
          // which one does. A seeker staying there until m is seen at m, and the hider
          // remembers its heading from then on; one that moves before m is never seen with its
          // old heading. If m is D - 1, the hider's last decision, the heading counts only
          // through that decision, the evasive step from the seeker's pose: two headings with
          // the same evasive step there give the hider the same pose at D, and nothing after D
          // is decided, so they have the same future. The key then holds that step (codes
          // 9 .. 17) instead of the heading. Otherwise (m < D - 1) it holds the heading
          // (codes 0 .. 7). Which of the three kinds of code a state gets depends on its cell
          // and chain only, so states of one kind are never merged with states of another.
          std::size_t code = kHeadingCount;
          if ((chain_bits[sees1 + (static_cast<std::size_t>(s1) >> 6)] >> (s1 & 63)) & 1u) {
            int m = d + 1, cm = c1;
            for (;;) {
              const Hider& hm =
                  chains[static_cast<std::size_t>(m)][static_cast<std::size_t>(cm)].hider;
              if (vis.sees(hm.node, hm.heading, s1)) break;
              cm = chains[static_cast<std::size_t>(m)][static_cast<std::size_t>(cm)].next;
              ++m;  // a pose at depth <= D - 1 sees the cell, so this stops by then
            }
            code = m + 1 == D
                       ? kHeadingCount + 1 +
                             static_cast<std::size_t>(evasive(
                                 chains[static_cast<std::size_t>(m)][static_cast<std::size_t>(cm)]
                                     .hider.node,
                                 static_cast<int>(pose_code(s1, heading1))))
                       : static_cast<std::size_t>(heading1);
          }
          Slot& slot = slots[chain_slots + static_cast<std::size_t>(local1) * kCodes + code];
          int c = slot.state;
          if (slot.stamp != stamp) {
            c = static_cast<int>(next.size());
            slot.stamp = stamp;
            slot.state = c;  // before solving it: that may grow the pool, and move `slot`
            next.push_back(Node{local1, heading1, Action::Stay,
                                near1 && vis.sees(h1.node, h1.heading, s1), c1, kEnd, Best{}});
            if (d + 2 == D) {
              self(self, std::true_type{}, std::false_type{}, d + 1, c);
            } else {
              self(self, std::false_type{}, std::false_type{}, d + 1, c);
            }
          }
          const Best& b = next[static_cast<std::size_t>(c)].in;
          consider(true, a, b.value, b.info, c);
        }
      }
      // What the state offers the one above: its best with the penalty of arriving here.
      Node& out = layers[ud][static_cast<std::size_t>(k)];
      out.best_action = static_cast<Action>(best_move >> 32);
      out.best_child = static_cast<int>(static_cast<std::uint32_t>(best_move));
      if (node.penalty) {  // a caught branch keeps its penalties in its parts, as in the tree
        const std::uint64_t info = best.info;
        best.info = pack(task_of(info) + cone_penalty, cdp_of(info), cone_of(info) + 1,
                         end_of(info), caught_of(info));
        best.value = value_of(caught_of(info), cdp_of(info), task_of(info) + cone_penalty);
      }
      out.in = best;
    };
    layers[0].push_back(Node{root_local, seeker.heading, Action::Stay, false,
                             chain_at(i, 0, root_hider), kEnd, Best{}});
    if (D == 1) {
      solve(solve, std::true_type{}, std::true_type{}, 0, 0);
    } else {
      solve(solve, std::false_type{}, std::true_type{}, 0, 0);
    }

    // The branch under each first action, followed down the best children; a catch or a leaf
    // ends it.
    for (Action a : kAllActions) {
      if (w.neighbor(root_node, a) < 0) continue;
      auto& path = first_paths[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)];
      path.push_back(a);
      for (int d = 1, c = root_child[static_cast<std::size_t>(a)]; c >= 0; ++d) {
        const Node& node = layers[static_cast<std::size_t>(d)][static_cast<std::size_t>(c)];
        path.push_back(node.best_action);
        c = node.best_child;
      }
    }
    searched.push_back(Searched{i, asked_log.size(), asked_log.size() + asked.size()});
    asked_log.insert(asked_log.end(), asked.begin(), asked.end());
  }
  // The hider under strategy i along the seeker poses `seekers` (one fewer step than poses):
  // predict() step by step, on node numbers (respond_node, with the decision's evasive steps).
  const auto walk_hider = [&](int i, const std::vector<Pose>& seekers, std::vector<Pose>& out) {
    out.clear();
    out.reserve(seekers.size());
    out.push_back(hider);
    Hider h = root_hider;
    for (std::size_t d = 0; d + 1 < seekers.size(); ++d) {
      const int s = w.node_of(seekers[d].cell);
      h = respond_node(
          i, h,
          vis.sees(h.node, h.heading, s) ? static_cast<int>(pose_code(s, seekers[d].heading)) : -1);
      out.push_back(Pose{w.cell_of(h.node), h.heading});
    }
  };
  return finish(std::move(plan), ctx, detail::WatchTerms(bank_, config_, belief), seeker, hider,
                belief, first_parts, first_paths, walk_hider);
}

Plan RhpPlanner::finish(Plan plan, const Context& ctx, const detail::WatchTerms& watch,
                        const Pose& seeker, const Pose& hider, const Eigen::VectorXd& belief,
                        const std::vector<std::vector<CostParts>>& first_parts,
                        const std::vector<std::vector<std::vector<Action>>>& first_paths,
                        const HiderWalk& walk_hider) const {
  const int n = bank_.size();
  const int D = config_.horizon;
  if (belief.size() != n)
    throw std::invalid_argument("RhpPlanner: the belief has the wrong number of strategies");
  plan.critical_in_radius = ctx.critical;
  const auto walk_seeker = [&](const std::vector<Action>& actions, std::vector<Pose>& seekers) {
    seekers.clear();
    seekers.reserve(actions.size() + 1);
    seekers.push_back(seeker);
    for (Action a : actions) seekers.push_back(Grid::apply(seekers.back(), a));
  };
  plan.strategies.resize(static_cast<std::size_t>(n));
  double best_cost = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    StrategyPlan& sp = plan.strategies[static_cast<std::size_t>(i)];
    sp.parts = worst();
    Action first = Action::Stay;
    for (Action a : kAllActions) {
      const CostParts& p = first_parts[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)];
      if (better(p, sp.parts)) {
        sp.parts = p;
        first = a;
      }
    }
    sp.actions = first_paths[static_cast<std::size_t>(i)][static_cast<std::size_t>(first)];
    const double bel = belief(i);
    sp.cost = bel > 0 ? (sp.parts.value + config_.cost_offset) / bel
                      : std::numeric_limits<double>::infinity();
    walk_seeker(sp.actions, sp.seeker);
    walk_hider(i, sp.seeker, sp.hider);
    if (sp.cost < best_cost) {  // Alg. 1, line 25: the strategy of least cost, first on ties
      best_cost = sp.cost;
      plan.strategy = i;
    }
  }
  const StrategyPlan& chosen = plan.strategies[static_cast<std::size_t>(plan.strategy)];
  plan.cost = chosen.cost;
  plan.action = chosen.actions.empty() ? Action::Stay : chosen.actions.front();
  plan.queue.assign(chosen.actions.size() > 1 ? chosen.actions.begin() + 1 : chosen.actions.end(),
                    chosen.actions.end());

  // The tree for the inspector: the chosen first action and the best alternatives, each with
  // its best branch under the chosen strategy.
  std::array<Action, kActionCount> firsts_buf;
  std::size_t firsts_count = 0;
  const auto& cp = first_parts[static_cast<std::size_t>(plan.strategy)];
  for (Action a : kAllActions) {
    if (std::isfinite(cp[static_cast<std::size_t>(a)].value)) firsts_buf[firsts_count++] = a;
  }
  std::stable_sort(
      firsts_buf.begin(), firsts_buf.begin() + static_cast<std::ptrdiff_t>(firsts_count),
      [&](Action x, Action y) {
        return better(cp[static_cast<std::size_t>(x)], cp[static_cast<std::size_t>(y)]);
      });
  firsts_count = std::min(firsts_count, static_cast<std::size_t>(config_.alternatives) + 1);
  const double bel = belief(plan.strategy);
  plan.tree.reserve(firsts_count * static_cast<std::size_t>(D) + 1);
  PlanNode root;
  root.seeker = seeker;
  root.hider.assign(static_cast<std::size_t>(n), hider);
  root.parts = chosen.parts;
  root.cost = chosen.cost;
  root.chosen = true;
  plan.tree.push_back(std::move(root));
  thread_local std::vector<Pose> seekers;  // reused across calls on this thread
  thread_local std::vector<std::vector<Pose>> hiders;
  hiders.resize(static_cast<std::size_t>(n));
  for (std::size_t f = 0; f < firsts_count; ++f) {
    const Action a = firsts_buf[f];
    const auto& actions =
        first_paths[static_cast<std::size_t>(plan.strategy)][static_cast<std::size_t>(a)];
    const CostParts& parts = cp[static_cast<std::size_t>(a)];
    const bool on_chosen = a == plan.action;
    walk_seeker(actions, seekers);
    for (int i = 0; i < n; ++i) walk_hider(i, seekers, hiders[static_cast<std::size_t>(i)]);
    int parent = 0;
    for (std::size_t d = 0; d < actions.size(); ++d) {
      PlanNode node;
      node.parent = parent;
      node.depth = static_cast<int>(d) + 1;
      node.action = actions[d];
      node.seeker = seekers[d + 1];
      node.hider.reserve(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) node.hider.push_back(hiders[static_cast<std::size_t>(i)][d + 1]);
      node.parts = parts;
      node.cost = bel > 0 ? (parts.value + config_.cost_offset) / bel
                          : std::numeric_limits<double>::infinity();
      node.chosen = on_chosen;
      if (watch.on()) {  // the step's predicted observation under the chosen strategy
        const Pose& h = node.hider[static_cast<std::size_t>(plan.strategy)];
        node.watched = watch.watched(node.seeker, h);
        node.entropy_after = (node.watched ? watch.entropy_after(h) : watch.entropy_now()) / 1000.0;
      }
      plan.tree.push_back(std::move(node));
      parent = static_cast<int>(plan.tree.size()) - 1;
    }
  }
  return plan;
}

}  // namespace cdp
