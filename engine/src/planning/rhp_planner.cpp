#include "cdp/planning/rhp_planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "planner_context.hpp"
#include "rhp_merged.hpp"
#include "watch_terms.hpp"

namespace cdp {

using detail::better;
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
  check_exact_limits();
}

void RhpPlanner::check_exact_limits() const {
  // The exact-state search packs a state in 64 bits (exact_search.cpp): the seeker's cell in the
  // square of side 2D - 1 and its heading in 18 bits, each hider pose code in 23.
  const long long side = 2LL * config_.horizon - 1;
  const long long poses = static_cast<long long>(bank_.world().node_count()) * kHeadingCount;
  if (poses + 1 >= (1LL << 23) || side * side * kHeadingCount >= (1LL << 18)) {
    throw std::invalid_argument(
        "RhpPlanner: the exact-state search (cdp-watch's, and the debugger's) holds maps of up to "
        "1 million cells and horizons up to 91");
  }
}

RhpPlanner::Context RhpPlanner::context(const Pose& hider) const {
  Context ctx;
  ctx.world = &bank_.world();
  ctx.hider_cell = hider.cell;
  ctx.reach = config_.horizon;
  const int h = ctx.world->node_of(hider.cell);
  if (config_.influence) {
    ctx.world->distances().search(std::span<const int>(&h, 1), config_.cdp_radius, [&](int v, int) {
      if (cdp_.critical(v)) ctx.critical.push_back(v);
      return true;
    });
    std::sort(ctx.critical.begin(),
              ctx.critical.end());  // in node order, as the CDP map lists them
  }
  return ctx;
}

int RhpPlanner::Context::distance_to_critical(int node) const {
  if (critical.empty()) return std::numeric_limits<int>::max();
  const DistanceTable& dist = world->distances();
  const int side = 2 * reach + 1;
  const Cell c = world->cell_of(node);
  const int dr = c.row - hider_cell.row + reach, dc = c.col - hider_cell.col + reach;
  if (dr < 0 || dr >= side || dc < 0 || dc >= side) {  // not asked by the searches: on its own
    int found = std::numeric_limits<int>::max();
    dist.search(std::span<const int>(&node, 1), DistanceTable::kUnreachable - 1, [&](int v, int d) {
      if (!std::binary_search(critical.begin(), critical.end(), v)) return true;
      found = d;
      return false;
    });
    return found;
  }
  if (near_critical.empty()) {
    // Every node of the square, reached from the nearest critical node first.
    near_critical.assign(static_cast<std::size_t>(side) * static_cast<std::size_t>(side), -1);
    std::size_t left = 0;
    const auto place = [&](int v) -> int* {
      const Cell at = world->cell_of(v);
      const int r = at.row - hider_cell.row + reach, k = at.col - hider_cell.col + reach;
      if (r < 0 || r >= side || k < 0 || k >= side) return nullptr;
      return &near_critical[static_cast<std::size_t>(r * side + k)];
    };
    for (int r = 0; r < side; ++r) {
      for (int k = 0; k < side; ++k)
        left += world->playable({hider_cell.row + r - reach, hider_cell.col + k - reach}) ? 1 : 0;
    }
    dist.search(critical, DistanceTable::kUnreachable - 1, [&](int v, int d) {
      if (int* slot = place(v); slot && *slot < 0) {
        *slot = d;
        --left;
      }
      return left > 0;
    });
  }
  return near_critical[static_cast<std::size_t>(dr * side + dc)];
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
                              : w.distance(h.cell, s.cell);  // the hider's row, reused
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
  const Context ctx = context(hider);
  // Alg. 1, lines 10-22, on the merged states (rhp_merged.hpp, with why merging is exact).
  detail::MergedSearch search(bank_, config_, ctx, seeker, hider);
  Plan plan;
  plan.expanded = search.run();
  // The hider along a branch's seeker poses, as the merged search predicts it.
  const auto walk_hider = [&](int i, const std::vector<Pose>& seekers, std::vector<Pose>& out) {
    search.walk_hider(i, seekers, out);
  };
  return finish(std::move(plan), ctx, detail::WatchTerms(bank_, config_, belief), seeker, hider,
                belief, search.first_action_parts(), search.first_action_paths(), walk_hider);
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
