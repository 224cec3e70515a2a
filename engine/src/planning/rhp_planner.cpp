#include "cdp/planning/rhp_planner.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace cdp {

struct RhpPlanner::Context {
  std::vector<int> critical;         // CDP nodes within the radius of the hider's current cell
  mutable std::vector<int> to_crit;  // lazily: node -> distance to the nearest of them (-1 unknown)
  const World* world = nullptr;

  int distance_to_critical(int node) const {
    int& d = to_crit[static_cast<std::size_t>(node)];
    if (d < 0) {
      int best = std::numeric_limits<int>::max();
      for (int c : critical) best = std::min(best, static_cast<int>(world->distances().between(node, c)));
      d = best;
    }
    return d;
  }
};

namespace {

bool better(const CostParts& a, const CostParts& b) {
  return a.value < b.value || (a.value == b.value && a.end_depth < b.end_depth);
}

CostParts worst() {
  CostParts p;
  p.value = std::numeric_limits<double>::infinity();
  p.end_depth = std::numeric_limits<int>::max();
  return p;
}

bool is_catch(const Pose& s0, const Pose& s1, const Pose& h0, const Pose& h1) {
  return s1.cell == h1.cell || (s1.cell == h0.cell && h1.cell == s0.cell);
}

// A hash map from 64-bit keys, open-addressed, whose clear() is O(1): a slot counts only when
// it carries the current stamp. The merged search clears its tables once per layer or strategy,
// and keeps them per thread, so it neither clears nor allocates in its inner loop.
template <typename Value>
class StampedMap {
 public:
  void clear() {
    if (keys_.empty()) resize(1024);
    if (++current_ == 0) {  // the stamp wrapped around: clear once for real
      std::fill(stamp_.begin(), stamp_.end(), 0);
      current_ = 1;
    }
    size_ = 0;
  }
  // The value of `key`, made by make() and stored when the key is new (`inserted` tells).
  template <typename Make>
  const Value& find_or_emplace(std::uint64_t key, Make&& make, bool& inserted) {
    if (2 * (size_ + 1) > keys_.size()) grow();
    const std::size_t mask = keys_.size() - 1;
    std::size_t i = mix(key) & mask;
    while (stamp_[i] == current_) {
      if (keys_[i] == key) {
        inserted = false;
        return vals_[i];
      }
      i = (i + 1) & mask;
    }
    stamp_[i] = current_;
    keys_[i] = key;
    vals_[i] = make();
    ++size_;
    inserted = true;
    return vals_[i];
  }

 private:
  static std::size_t mix(std::uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }
  void resize(std::size_t capacity) {
    keys_.assign(capacity, 0);
    vals_.assign(capacity, Value{});
    stamp_.assign(capacity, 0);
  }
  void grow() {
    const auto keys = std::move(keys_);
    const auto vals = std::move(vals_);
    const auto stamps = std::move(stamp_);
    resize(keys.size() * 2);
    const std::size_t mask = keys_.size() - 1;
    for (std::size_t j = 0; j < keys.size(); ++j) {
      if (stamps[j] != current_) continue;
      std::size_t i = mix(keys[j]) & mask;
      while (stamp_[i] == current_) i = (i + 1) & mask;
      stamp_[i] = current_;
      keys_[i] = keys[j];
      vals_[i] = vals[j];
    }
  }
  std::vector<std::uint64_t> keys_;
  std::vector<Value> vals_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t current_ = 0;
  std::size_t size_ = 0;
};

}  // namespace

RhpPlanner::RhpPlanner(const PolicyBank& bank, const CdpMap& cdp, const RhpConfig& config)
    : bank_(bank), cdp_(cdp), config_(config) {
  if (config_.horizon < 1) throw std::invalid_argument("RhpPlanner: the horizon must be at least 1");
  if (config_.cdp_radius < 0 || config_.approach_distance < 0 || config_.cone_penalty < 0 || config_.alternatives < 0) {
    throw std::invalid_argument("RhpPlanner: radius, approach distance, penalty and alternatives must be >= 0");
  }
  if (!(config_.lambda_cdp >= 0 && config_.lambda_task >= 0 && config_.cost_offset >= 0)) {
    throw std::invalid_argument("RhpPlanner: the weights and the offset must be >= 0");
  }
  if (cdp_.node_count() != bank_.world().node_count()) throw std::invalid_argument("RhpPlanner: CDP map of another world");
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

PredictedHider RhpPlanner::predict(int strategy, const PredictedHider& hider, const Pose& seeker) const {
  return respond(strategy, hider,
                 bank_.world().sees(hider.pose, seeker.cell) ? std::optional<Pose>(seeker) : std::nullopt);
}

PredictedHider RhpPlanner::respond(int strategy, const PredictedHider& hider, const std::optional<Pose>& seen) const {
  const World& w = bank_.world();
  PredictedHider next = hider;
  // The behaviour tree's memory update and branches (hider/strategy.hpp), from tables.
  if (seen) {
    next.estimate = seen;
  } else if (next.estimate && !w.sees(*next.estimate, hider.pose.cell)) {
    next.estimate.reset();
  }
  Action a;
  if (next.estimate) {
    a = evasive_action(w, hider.pose.cell, *next.estimate);
  } else {
    a = bank_.unseen_action(strategy, w.node_of(hider.pose.cell));
  }
  next.pose = Grid::apply(hider.pose, a);
  return next;
}

bool RhpPlanner::draws_penalty(const Context& ctx, const Pose& hider, const Pose& seeker) const {
  const World& w = bank_.world();
  return config_.influence && !ctx.critical.empty() &&
         ctx.distance_to_critical(w.node_of(hider.cell)) <= config_.approach_distance && w.sees(hider, seeker.cell);
}

Plan RhpPlanner::search_tree(const Pose& seeker, const Pose& hider, const Eigen::VectorXd& belief) const {
  const World& w = bank_.world();
  const Context ctx = context(hider);
  const int D = config_.horizon;
  const int n = bank_.size();
  const bool cdp_term = config_.influence && !ctx.critical.empty();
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
    const auto expand = [&](const auto& self, int d, const Pose& s, const Pose& h, const HiderMemory& memory,
                            CostParts acc) -> void {
      ++plan.expanded;
      if (d == D) {
        acc.cdp_distance = cdp_term ? ctx.distance_to_critical(w.node_of(h.cell)) : 0;
        acc.task += w.distance(s.cell, h.cell);
        acc.end_depth = D;
        acc.value = config_.lambda_cdp * acc.cdp_distance + config_.lambda_task * acc.task;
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
        if (is_catch(s, s1, h, h1)) {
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
  return finish(std::move(plan), ctx, seeker, hider, belief, first_parts, first_paths);
}

Plan RhpPlanner::search_merged(const Pose& seeker, const Pose& hider, const Eigen::VectorXd& belief) const {
  const World& w = bank_.world();
  const VisibilityTable& vis = w.visibility();
  const DistanceTable& dist = w.distances();
  const Context ctx = context(hider);
  const int D = config_.horizon;
  const int n = bank_.size();
  const bool cdp_term = config_.influence && !ctx.critical.empty();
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
  const auto hider_code = [](const Hider& h) -> std::uint64_t {
    return (static_cast<std::uint64_t>(h.node * kHeadingCount + static_cast<int>(h.heading)) << 21) |
           static_cast<std::uint64_t>(h.estimate + 1);
  };
  const auto move = [&](int node, Heading heading, Action a, int& to, Heading& facing) {
    to = w.neighbor(node, a);
    facing = is_move(a) ? action_heading(a) : heading;
  };
  // The hider's step given the seeker pose it sees now (or -1): predict() on nodes.
  const auto respond_node = [&](int i, const Hider& h, int seen) {
    Hider next = h;
    if (seen >= 0) {
      next.estimate = seen;
    } else if (h.estimate >= 0 && !vis.sees(h.estimate / kHeadingCount, static_cast<Heading>(h.estimate % kHeadingCount), h.node)) {
      next.estimate = -1;
    }
    const Action a = next.estimate >= 0 ? evasive_action(w, h.node, next.estimate / kHeadingCount,
                                                         static_cast<Heading>(next.estimate % kHeadingCount))
                                        : bank_.unseen_action(i, h.node);
    move(h.node, h.heading, a, next.node, next.heading);
    return next;
  };
  // What a hider that does not see the seeker does next, by hider key, for one strategy: the
  // chains of stays revisit the same hider states many times, and an evading hider's step costs
  // a scan of its moves.
  thread_local StampedMap<Hider> unseen_memo;
  const auto hider_next = [&](int i, const Hider& h, const Seeker& s) -> Hider {
    if (s.node >= 0 && vis.sees(h.node, h.heading, s.node)) {
      return respond_node(i, h, s.node * kHeadingCount + static_cast<int>(s.heading));
    }
    bool inserted = false;
    return unseen_memo.find_or_emplace(hider_code(h), [&] { return respond_node(i, h, -1); }, inserted);
  };
  const auto penalised = [&](const Hider& h, const Seeker& s) {
    return config_.influence && !ctx.critical.empty() && ctx.distance_to_critical(h.node) <= config_.approach_distance &&
           vis.sees(h.node, h.heading, s.node);
  };

  // The best branch below a state, packed: the integer parts and the value they give. Kept
  // small because the backward pass reads one per edge.
  struct Best {
    double value = std::numeric_limits<double>::infinity();
    std::int32_t task = 0;
    std::int16_t cdp = 0;
    std::uint8_t cone = 0;
    std::uint8_t end = std::numeric_limits<std::uint8_t>::max();  // depth of the end; 0x80 set: a catch
  };
  const auto better_best = [](double value, int end, const Best& b) {
    return value < b.value || (value == b.value && end < (b.end & 0x7f));
  };
  struct Node {
    Seeker s;
    Hider h;
    int penalty = 0;                       // 1 when arriving here draws the cone penalty
    std::array<int, kActionCount> child;   // -1 illegal, -2 a catch, else index in the next layer
    Best best;
    Action best_action = Action::Stay;
  };
  constexpr int kIllegal = -1, kCaught = -2;
  // A seeker pose in a key. Its heading matters to the future only through the hider: a hider
  // that sees the seeker remembers its pose, heading included, and evades out of that cone. A
  // move sets a new heading, so an old heading can only reach a sighting through a chain of
  // stays. When the hider, predicted along that chain to the horizon, never sees the seeker's
  // cell, every heading of the seeker there has the same future, and the key drops it (code 8).
  const auto seeker_code = [](const Seeker& p, bool heading_matters) -> std::size_t {
    return static_cast<std::size_t>(p.node) * (kHeadingCount + 1) +
           (heading_matters ? static_cast<std::size_t>(p.heading) : kHeadingCount);
  };
  // Until it sees the seeker, the hider moves the same whatever the seeker does; so the hider
  // poses along a chain of seeker stays, up to the first sighting, are one list per state,
  // shared by all its children.
  // The union of what the hider sees along that chain, as bits over nodes.
  const std::size_t words = (static_cast<std::size_t>(w.node_count()) + 63) / 64;
  std::vector<std::uint64_t> chain_sees(words);
  const auto chain_from = [&](int i, Hider h, int decisions) {
    std::fill(chain_sees.begin(), chain_sees.end(), 0);
    for (int k = 0; k < decisions; ++k) {
      vis.visible(h.node, h.heading).add_to(chain_sees);
      if (k + 1 < decisions) h = hider_next(i, h, Seeker{-1, Heading::E});
    }
  };
  const auto heading_matters = [&](int seeker_node) {
    return (chain_sees[static_cast<std::size_t>(seeker_node) >> 6] >> (seeker_node & 63)) & 1u;
  };

  std::vector<std::vector<CostParts>> first_parts(static_cast<std::size_t>(n),
                                                  std::vector<CostParts>(kActionCount, worst()));
  std::vector<std::vector<std::vector<Action>>> first_paths(
      static_cast<std::size_t>(n), std::vector<std::vector<Action>>(kActionCount));
  // Reused across calls on this thread: the layers keep their capacity.
  thread_local std::vector<std::vector<Node>> layers;
  if (layers.size() < static_cast<std::size_t>(D)) layers.resize(static_cast<std::size_t>(D));
  const Seeker root_seeker{w.node_of(seeker.cell), seeker.heading};
  const Hider root_hider{w.node_of(hider.cell), hider.heading, -1};

  for (int i = 0; i < n; ++i) {
    for (auto& l : layers) l.clear();
    unseen_memo.clear();
    layers[0].push_back(Node{root_seeker, root_hider, 0, {}, {}, Action::Stay});
    // Forward: the DAG of distinct states at depths 0 .. D-1 (the leaves are scored inline
    // below). The hider's move depends on the state only, not on the seeker's action in the
    // same step, since moves are simultaneous.
    for (int d = 0; d + 1 < D; ++d) {
      auto& here = layers[static_cast<std::size_t>(d)];
      auto& next = layers[static_cast<std::size_t>(d) + 1];
      // The states of the next layer by (seeker code, hider key).
      thread_local StampedMap<int> index;
      index.clear();
      for (std::size_t k = 0; k < here.size(); ++k) {
        ++plan.expanded;
        const Seeker s = here[k].s;
        const Hider h = here[k].h;
        const Hider h1 = hider_next(i, h, s);
        const std::uint64_t hkey = hider_code(h1);
        chain_from(i, h1, D - d - 1);
        for (Action a : kAllActions) {
          int& slot = here[k].child[static_cast<std::size_t>(a)];
          Seeker s1;
          move(s.node, s.heading, a, s1.node, s1.heading);
          if (s1.node < 0) {
            slot = kIllegal;
            continue;
          }
          if (s1.node == h1.node || (s1.node == h.node && h1.node == s.node)) {
            slot = kCaught;
            continue;
          }
          bool inserted = false;
          const std::uint64_t key = (static_cast<std::uint64_t>(seeker_code(s1, heading_matters(s1.node))) << 40) ^ hkey;
          const int fresh = static_cast<int>(next.size());
          slot = index.find_or_emplace(key, [fresh] { return fresh; }, inserted);
          if (inserted) next.push_back(Node{s1, h1, penalised(h1, s1) ? 1 : 0, {}, {}, Action::Stay});
        }
      }
    }
    // Backward: the best branch below every state; the children of depth D-1 are the leaves.
    for (int d = D - 1; d >= 0; --d) {
      const bool last = d == D - 1;
      for (Node& node : layers[static_cast<std::size_t>(d)]) {
        if (last) ++plan.expanded;
        const Hider h1 = last ? hider_next(i, node.h, node.s) : Hider{};
        // At the last depth every child shares the hider's next pose: its CDP distance, and
        // whether it is near a CDP (for the cone penalty), are the same for all nine.
        const int leaf_cdp = last && cdp_term ? ctx.distance_to_critical(h1.node) : 0;
        const bool leaf_near = last && config_.influence && !ctx.critical.empty() &&
                               ctx.distance_to_critical(h1.node) <= config_.approach_distance;
        node.best = Best{};
        for (Action a : kAllActions) {
          // The candidate branch's parts, in registers.
          bool caught = false;
          int end = D, task = 0, cdp = 0, cone = 0;
          if (last) {
            Seeker s1;
            move(node.s.node, node.s.heading, a, s1.node, s1.heading);
            if (s1.node < 0) continue;
            if (s1.node == h1.node || (s1.node == node.h.node && h1.node == node.s.node)) {
              caught = true;
            } else {
              cdp = leaf_cdp;
              task = dist.between(s1.node, h1.node);
              if (leaf_near && vis.sees(h1.node, h1.heading, s1.node)) {  // penalised(h1, s1)
                task += config_.cone_penalty;
                ++cone;
              }
            }
          } else {
            const int c = node.child[static_cast<std::size_t>(a)];
            if (c == kIllegal) continue;
            if (c == kCaught) {
              caught = true;
              end = d + 1;
            } else {
              const Node& ch = layers[static_cast<std::size_t>(d) + 1][static_cast<std::size_t>(c)];
              caught = (ch.best.end & 0x80) != 0;
              end = ch.best.end & 0x7f;
              cdp = ch.best.cdp;
              task = ch.best.task + ch.penalty * config_.cone_penalty;
              cone = ch.best.cone + ch.penalty;
            }
          }
          const double value = caught ? 0.0 : config_.lambda_cdp * cdp + config_.lambda_task * task;
          if (d == 0) {
            // The best branch under each first action, for the returned tree.
            CostParts& p = first_parts[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)];
            p.cdp_distance = cdp;
            p.task = task;
            p.cone_steps = cone;
            p.end_depth = end;
            p.caught = caught;
            p.value = value;
          }
          if (better_best(value, end, node.best)) {
            node.best = Best{value, task, static_cast<std::int16_t>(cdp), static_cast<std::uint8_t>(cone),
                             static_cast<std::uint8_t>(end | (caught ? 0x80 : 0))};
            node.best_action = a;
          }
        }
      }
    }
    // The branch under each first action, followed down the best children; a catch ends it,
    // and the states of depth D-1 keep no children (their leaves were scored inline).
    for (Action a : kAllActions) {
      if (w.neighbor(root_seeker.node, a) < 0) continue;
      auto& path = first_paths[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)];
      path.push_back(a);
      int c = D > 1 ? layers[0][0].child[static_cast<std::size_t>(a)] : kCaught;
      for (int d = 1; c >= 0; ++d) {
        const Node& node = layers[static_cast<std::size_t>(d)][static_cast<std::size_t>(c)];
        path.push_back(node.best_action);
        c = d + 1 < D ? node.child[static_cast<std::size_t>(node.best_action)] : kCaught;
      }
    }
  }
  return finish(std::move(plan), ctx, seeker, hider, belief, first_parts, first_paths);
}

Plan RhpPlanner::finish(Plan plan, const Context& ctx, const Pose& seeker, const Pose& hider,
                        const Eigen::VectorXd& belief, const std::vector<std::vector<CostParts>>& first_parts,
                        const std::vector<std::vector<std::vector<Action>>>& first_paths) const {
  const int n = bank_.size();
  if (belief.size() != n) throw std::invalid_argument("RhpPlanner: the belief has the wrong number of strategies");
  plan.critical_in_radius = ctx.critical;

  // Walks a seeker action sequence, predicting the hider along it under the strategies in
  // [first, last).
  const auto walk = [&](const std::vector<Action>& actions, int first, int last, std::vector<Pose>& seekers,
                        std::vector<std::vector<Pose>>& hiders) {
    seekers.assign(1, seeker);
    hiders.assign(static_cast<std::size_t>(n), std::vector<Pose>{hider});
    std::vector<PredictedHider> h(static_cast<std::size_t>(n), PredictedHider{hider, std::nullopt});
    for (Action a : actions) {
      for (int i = first; i < last; ++i) {
        h[static_cast<std::size_t>(i)] = predict(i, h[static_cast<std::size_t>(i)], seekers.back());
        hiders[static_cast<std::size_t>(i)].push_back(h[static_cast<std::size_t>(i)].pose);
      }
      seekers.push_back(Grid::apply(seekers.back(), a));
    }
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
    sp.cost = bel > 0 ? (sp.parts.value + config_.cost_offset) / bel : std::numeric_limits<double>::infinity();
    std::vector<std::vector<Pose>> hiders;
    walk(sp.actions, i, i + 1, sp.seeker, hiders);
    sp.hider = hiders[static_cast<std::size_t>(i)];
    if (sp.cost < best_cost) {  // Alg. 1, line 25: the strategy of least cost, first on ties
      best_cost = sp.cost;
      plan.strategy = i;
    }
  }
  const StrategyPlan& chosen = plan.strategies[static_cast<std::size_t>(plan.strategy)];
  plan.cost = chosen.cost;
  plan.action = chosen.actions.empty() ? Action::Stay : chosen.actions.front();
  plan.queue.assign(chosen.actions.size() > 1 ? chosen.actions.begin() + 1 : chosen.actions.end(), chosen.actions.end());

  // The tree for the inspector: the chosen first action and the best alternatives, each with
  // its best branch under the chosen strategy.
  std::vector<Action> firsts;
  for (Action a : kAllActions) {
    if (std::isfinite(first_parts[static_cast<std::size_t>(plan.strategy)][static_cast<std::size_t>(a)].value)) {
      firsts.push_back(a);
    }
  }
  const auto& cp = first_parts[static_cast<std::size_t>(plan.strategy)];
  std::stable_sort(firsts.begin(), firsts.end(), [&](Action x, Action y) {
    return better(cp[static_cast<std::size_t>(x)], cp[static_cast<std::size_t>(y)]);
  });
  if (static_cast<int>(firsts.size()) > config_.alternatives + 1) firsts.resize(static_cast<std::size_t>(config_.alternatives) + 1);
  const double bel = belief(plan.strategy);
  PlanNode root;
  root.seeker = seeker;
  root.hider.assign(static_cast<std::size_t>(n), hider);
  root.parts = chosen.parts;
  root.cost = chosen.cost;
  root.chosen = true;
  plan.tree.push_back(root);
  for (Action a : firsts) {
    const auto& actions = first_paths[static_cast<std::size_t>(plan.strategy)][static_cast<std::size_t>(a)];
    const CostParts& parts = cp[static_cast<std::size_t>(a)];
    const bool on_chosen = a == plan.action;
    std::vector<Pose> seekers;
    std::vector<std::vector<Pose>> hiders;
    walk(actions, 0, n, seekers, hiders);
    int parent = 0;
    for (std::size_t d = 0; d < actions.size(); ++d) {
      PlanNode node;
      node.parent = parent;
      node.depth = static_cast<int>(d) + 1;
      node.action = actions[d];
      node.seeker = seekers[d + 1];
      for (int i = 0; i < n; ++i) node.hider.push_back(hiders[static_cast<std::size_t>(i)][d + 1]);
      node.parts = parts;
      node.cost = bel > 0 ? (parts.value + config_.cost_offset) / bel : std::numeric_limits<double>::infinity();
      node.chosen = on_chosen;
      plan.tree.push_back(std::move(node));
      parent = static_cast<int>(plan.tree.size()) - 1;
    }
  }
  return plan;
}

}  // namespace cdp
