// How cdp-sim prints poses, plans and subtrees: play --tree and plan --case share these.

#include <cstdio>
#include <string>

#include "commands.hpp"

namespace cdp::sim {

std::string pose_text(const Pose& p) {
  return "[" + std::to_string(p.cell.row) + ", " + std::to_string(p.cell.col) + "] " +
         std::string(heading_name(p.heading));
}

// The plan behind a planning decision, as the inspector's tree shows it: the chosen strategy,
// then each first action kept (the chosen one first) along its best branch, with the cost parts
// and, for cdp-watch, each step's predicted observation. Below it, the action Baseline 2's
// planner takes on the same state, so that a decision where the two differ can be read.
void print_plan(const Environment& env, const Plan& plan, const Eigen::VectorXd& belief,
                const SeekerConfig& config) {
  const PlanNode& root = plan.tree.front();
  std::printf("  plan from seeker %s, hider %s (the step before): strategy %d (%s), cost %.3f\n",
              pose_text(root.seeker).c_str(), pose_text(root.hider.front()).c_str(), plan.strategy,
              env.bank->strategy(plan.strategy).name().c_str(), plan.cost);
  for (std::size_t k = 1; k < plan.tree.size(); ++k) {
    const PlanNode& n = plan.tree[k];
    if (n.depth == 1) {
      const CostParts& c = n.parts;
      std::printf("   %s %-5s value %.3f: cdp %d task %d cone %d%s", n.chosen ? "*" : " ",
                  std::string(action_name(n.action)).c_str(), c.value, c.cdp_distance, c.task,
                  c.cone_steps, c.caught ? " caught" : "");
      if (config.rhp.watch)
        std::printf(" watched %d entropy %.3f%s", c.watch_steps, c.entropy / 1000.0,
                    c.intercept ? " intercept" : "");
      std::printf("\n");
    }
    std::printf("       d%d %-5s seeker %-13s hider %-13s", n.depth,
                std::string(action_name(n.action)).c_str(), pose_text(n.seeker).c_str(),
                pose_text(n.hider[static_cast<std::size_t>(plan.strategy)]).c_str());
    if (config.rhp.watch)
      std::printf(" %s H %.3f", n.watched ? "watched" : "       ", n.entropy_after);
    std::printf("\n");
  }
  SeekerConfig b2 = config;
  apply_method("distance", b2);
  const Plan other = RhpPlanner(*env.bank, *env.cdp, b2.rhp)
                         .search_merged(root.seeker, root.hider.front(), belief);
  std::printf("  Baseline 2 on this state: %s%s\n", std::string(action_name(other.action)).c_str(),
              other.action == plan.action ? " (the same)" : " (differs)");
}

// One node of a subtree per line, indented by its depth below the opened node, and under it one
// line per strategy: its predicted hider, the best branch through the node and its next action.
void print_subtree(const Environment& env, const Subtree& tree) {
  const int top = tree.nodes.empty() ? 0 : tree.nodes.front().depth;
  for (const SubtreeNode& node : tree.nodes) {
    const std::string indent(static_cast<std::size_t>(2 * (node.depth - top)), ' ');
    std::string path;
    for (Action a : node.path) path += (path.empty() ? "" : " ") + std::string(action_name(a));
    std::printf("%s%s [%s] seeker %s, %d below\n", indent.c_str(), node.chosen ? "*" : "-",
                path.empty() ? "root" : path.c_str(), pose_text(node.seeker).c_str(),
                node.children);
    for (std::size_t i = 0; i < node.strategies.size(); ++i) {
      const SubtreeBranch& b = node.strategies[i];
      const std::string name = env.bank->strategy(static_cast<int>(i)).name();
      if (b.ended) {
        std::printf("%s    %-18s ended above (caught)\n", indent.c_str(), name.c_str());
        continue;
      }
      std::printf("%s    %-18s hider %-13s cost %8.3f value %7.3f cdp %d task %d cone %d%s%s%s\n",
                  indent.c_str(), name.c_str(), pose_text(b.hider).c_str(), b.cost, b.best.value,
                  b.best.cdp_distance, b.best.task, b.best.cone_steps,
                  b.caught        ? " caught here"
                  : b.best.caught ? " caught below"
                                  : "",
                  b.next ? " next " : "", b.next ? std::string(action_name(*b.next)).c_str() : "");
    }
  }
  std::printf("%zu nodes%s, %ld states solved\n", tree.nodes.size(),
              tree.truncated ? " (truncated)" : "", tree.expanded);
}

}  // namespace cdp::sim
