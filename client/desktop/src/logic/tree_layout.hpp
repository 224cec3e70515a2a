#pragma once
// The RHP tree explorer's logic, apart from drawing: the planner's bounded tree (Plan::tree, read
// back as PlanView) as rows of an outline that the user expands and collapses. The chosen path
// starts expanded, so that the first look shows the plan the seeker acts on.

#include <set>
#include <vector>

#include "cdp/session/protocol.hpp"

namespace cdp::client {

struct TreeRow {
  int node = 0;
  int depth = 0;
  bool has_children = false;
  bool expanded = false;
  bool chosen = false;  // on the chosen path
};

class TreeLayout {
 public:
  explicit TreeLayout(const session::PlanView& plan);

  const std::vector<int>& children(int node) const {
    return children_[static_cast<std::size_t>(node)];
  }
  // The chosen path, root first (the nodes marked chosen, following the first chosen child).
  const std::vector<int>& chosen_path() const { return chosen_path_; }
  int size() const { return static_cast<int>(children_.size()); }

  // The rows shown: a depth-first walk, children in cost order (cheapest first, the chosen
  // child before its equals), entering a node's children only when it is in `expanded`.
  std::vector<TreeRow> rows(const std::set<int>& expanded) const;
  // The nodes expanded at first: the chosen path.
  std::set<int> default_expanded() const;

 private:
  std::vector<std::vector<int>> children_;
  std::vector<int> chosen_path_;
  std::vector<bool> chosen_;
};

}  // namespace cdp::client
