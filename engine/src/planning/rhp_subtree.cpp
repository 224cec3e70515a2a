// The planner debugger's subtree (RhpPlanner::subtree): any node of the literal tree of Alg. 1
// and the levels below it, with each strategy's best branch through every node.
//
// The nodes are walked forward from the root with the planner's model of the hider (predict(),
// equal to the behaviour trees), adding each step's parts as the tree does; the best rest below
// a node is read from each strategy's exact-state search (exact_search.hpp), solved one strategy
// at a time. A node is the same under every strategy on the seeker's side (its pose) and differs
// on the hider's, so one node list serves all of them.

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "cdp/planning/rhp_planner.hpp"
#include "exact_search.hpp"
#include "planner_context.hpp"
#include "watch_terms.hpp"

namespace cdp {

namespace {

// A node's branch under one strategy while walking forward.
struct Walk {
  PredictedHider hider;
  CostParts prefix;  // the parts the steps so far added
  bool caught = false;
  bool ended = false;
};

struct Node {
  SubtreeNode view;
  std::vector<Walk> walks;
  bool live() const {
    return std::any_of(walks.begin(), walks.end(),
                       [](const Walk& w) { return !w.caught && !w.ended; });
  }
};

std::string pose_text(const Pose& p) {
  return "[" + std::to_string(p.cell.row) + ", " + std::to_string(p.cell.col) + "]";
}

}  // namespace

Subtree RhpPlanner::subtree(const Pose& seeker, const Pose& hider, const Eigen::VectorXd& belief,
                            const SubtreeQuery& query) const {
  const int D = config_.horizon;
  const int n = bank_.size();
  const World& w = bank_.world();
  if (belief.size() != n)
    throw std::invalid_argument("RhpPlanner: the belief has the wrong number of strategies");
  if (static_cast<int>(query.path.size()) > D) {
    throw std::invalid_argument("the path has " + std::to_string(query.path.size()) +
                                " actions, more than the horizon " + std::to_string(D));
  }
  const int at = static_cast<int>(query.path.size());
  if (query.depth < 0 || query.depth > D - at) {
    throw std::invalid_argument("depth must be between 0 and " + std::to_string(D - at) +
                                " below a node at depth " + std::to_string(at) + ", not " +
                                std::to_string(query.depth));
  }
  if (query.max_nodes < 1) throw std::invalid_argument("max_nodes must be at least 1");
  check_exact_limits();

  // The plan first: cdp-watch's search uses the thread's state tables, which `search` takes over
  // after it.
  const Plan plan = search_merged(seeker, hider, belief);
  std::vector<Action> chosen{plan.action};
  chosen.insert(chosen.end(), plan.queue.begin(), plan.queue.end());
  const Context ctx = context(hider);
  const detail::WatchTerms watch(bank_, config_, belief);
  detail::ExactSearch search(*this, ctx, watch, seeker, hider);

  // One step down: the seeker plays `a` and each strategy's hider answers.
  const CatchRule catch_rule = bank_.rules().catch_rule;
  const auto child = [&](const Node& parent, Action a) {
    Node c;
    c.view.path = parent.view.path;
    c.view.path.push_back(a);
    c.view.depth = parent.view.depth + 1;
    c.view.action = a;
    c.view.seeker = Grid::apply(parent.view.seeker, a);
    c.walks.reserve(parent.walks.size());
    for (int i = 0; i < n; ++i) {
      const Walk& p = parent.walks[static_cast<std::size_t>(i)];
      Walk next = p;
      if (p.caught || p.ended) {
        next.ended = true;
        next.caught = false;
      } else {
        next.hider = predict(i, p.hider, parent.view.seeker);
        next.caught = is_catch(catch_rule, parent.view.seeker.cell, c.view.seeker.cell,
                               p.hider.pose.cell, next.hider.pose.cell);
        if (!next.caught)
          next.prefix = detail::joined(search.step_parts(c.view.seeker, next.hider.pose), p.prefix);
      }
      c.walks.push_back(next);
    }
    return c;
  };

  Node node;
  node.view.seeker = seeker;
  node.walks.assign(static_cast<std::size_t>(n), Walk{PredictedHider{hider, std::nullopt}, {}});
  for (std::size_t k = 0; k < query.path.size(); ++k) {
    const Action a = query.path[k];
    if (!w.grid().is_legal(node.view.seeker.cell, a)) {
      throw std::invalid_argument("the path's action " + std::to_string(k + 1) + " (" +
                                  std::string(action_name(a)) + ") is not legal from " +
                                  pose_text(node.view.seeker));
    }
    if (!node.live()) {
      throw std::invalid_argument("the path goes on after a catch under every strategy, at depth " +
                                  std::to_string(k));
    }
    node = child(node, a);
  }

  // Breadth first below the opened node, in action order, up to the depth and the node count.
  Subtree out;
  out.horizon = D;
  std::vector<Node> nodes{std::move(node)};
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const bool expand = nodes[k].view.depth < D && nodes[k].live();
    for (Action a : kAllActions) {
      if (!expand || !w.grid().is_legal(nodes[k].view.seeker.cell, a)) continue;
      ++nodes[k].view.children;
      if (nodes[k].view.depth - at >= query.depth) continue;
      if (static_cast<int>(nodes.size()) >= query.max_nodes) {
        out.truncated = true;
        continue;
      }
      Node c = child(nodes[k], a);
      c.view.parent = static_cast<int>(k);
      nodes.push_back(std::move(c));
    }
  }

  // Each strategy's best branch through every node, from its exact-state search.
  for (Node& nd : nodes) nd.view.strategies.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    out.expanded += search.solve(i);
    const double bel = belief(i);
    for (Node& nd : nodes) {
      const Walk& walk = nd.walks[static_cast<std::size_t>(i)];
      SubtreeBranch& b = nd.view.strategies[static_cast<std::size_t>(i)];
      b.ended = walk.ended;
      if (walk.ended) continue;
      b.hider = walk.hider.pose;
      b.caught = walk.caught;
      const int d = nd.view.depth;
      if (walk.caught) {
        b.best = walk.prefix;  // as the tree counts a catch: the parts so far, value 0
        b.best.caught = true;
        b.best.end_depth = d;
      } else if (d == D) {
        b.best = detail::joined(walk.prefix, search.end_parts(nd.view.seeker, walk.hider.pose));
      } else {
        const detail::ExactSearch::State* st = search.find(d, nd.view.seeker, walk.hider);
        if (!st) throw std::logic_error("RhpPlanner::subtree: a node the search did not reach");
        b.best = detail::joined(walk.prefix, st->best);
        b.next = st->best_action;
      }
      b.best.value = watch.value(b.best);
      b.cost = bel > 0 ? (b.best.value + config_.cost_offset) / bel
                       : std::numeric_limits<double>::infinity();
    }
  }
  out.nodes.reserve(nodes.size());
  for (Node& nd : nodes) {
    nd.view.chosen = nd.view.path.size() <= chosen.size() &&
                     std::equal(nd.view.path.begin(), nd.view.path.end(), chosen.begin());
    out.nodes.push_back(std::move(nd.view));
  }
  return out;
}

}  // namespace cdp
