#include "logic/tree_layout.hpp"

#include <algorithm>

namespace cdp::client {

TreeLayout::TreeLayout(const session::PlanView& plan) {
  const auto& tree = plan.tree;
  children_.resize(tree.size());
  chosen_.resize(tree.size());
  for (std::size_t i = 0; i < tree.size(); ++i) {
    chosen_[i] = tree[i].chosen;
    // parse_plan guarantees every parent is an earlier node.
    if (tree[i].parent >= 0)
      children_[static_cast<std::size_t>(tree[i].parent)].push_back(static_cast<int>(i));
  }
  for (auto& c : children_) {
    std::stable_sort(c.begin(), c.end(), [&](int a, int b) {
      const auto& na = tree[static_cast<std::size_t>(a)];
      const auto& nb = tree[static_cast<std::size_t>(b)];
      if (na.chosen != nb.chosen) return na.chosen;
      return na.cost < nb.cost;
    });
  }
  if (!tree.empty()) {
    int node = 0;
    chosen_path_.push_back(0);
    for (;;) {
      int next = -1;
      for (int c : children_[static_cast<std::size_t>(node)])
        if (chosen_[static_cast<std::size_t>(c)]) {
          next = c;
          break;
        }
      if (next < 0) break;
      chosen_path_.push_back(next);
      node = next;
    }
  }
}

std::vector<TreeRow> TreeLayout::rows(const std::set<int>& expanded) const {
  std::vector<TreeRow> out;
  if (children_.empty()) return out;
  // An explicit stack: the tree is small (at most (alternatives + 1) * D + 1 nodes), but a
  // message could still carry a deep chain, and recursion would follow it onto the stack.
  std::vector<std::pair<int, int>> stack{{0, 0}};
  while (!stack.empty()) {
    const auto [node, depth] = stack.back();
    stack.pop_back();
    const auto& kids = children_[static_cast<std::size_t>(node)];
    TreeRow row;
    row.node = node;
    row.depth = depth;
    row.has_children = !kids.empty();
    row.expanded = row.has_children && expanded.contains(node);
    row.chosen = chosen_[static_cast<std::size_t>(node)];
    out.push_back(row);
    if (row.expanded)
      for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.emplace_back(*it, depth + 1);
  }
  return out;
}

std::set<int> TreeLayout::default_expanded() const {
  return {chosen_path_.begin(), chosen_path_.end()};
}

}  // namespace cdp::client
