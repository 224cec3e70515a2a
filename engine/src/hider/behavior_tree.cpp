#include "cdp/hider/behavior_tree.hpp"

#include <stdexcept>

namespace cdp {

namespace {
void check_children(const std::string& name, const std::vector<BehaviorPtr>& children) {
  if (children.empty())
    throw std::invalid_argument("behaviour node '" + name + "' has no children");
  for (const auto& c : children) {
    if (!c) throw std::invalid_argument("behaviour node '" + name + "' has a null child");
  }
}
}  // namespace

Sequence::Sequence(std::string name, std::vector<BehaviorPtr> children)
    : BehaviorNode(std::move(name)), children_(std::move(children)) {
  check_children(this->name(), children_);
}

Status Sequence::tick(HiderContext& ctx) const {
  for (const auto& child : children_) {
    const Status s = child->tick(ctx);
    if (s != Status::Success) return s;
  }
  return Status::Success;
}

Selector::Selector(std::string name, std::vector<BehaviorPtr> children)
    : BehaviorNode(std::move(name)), children_(std::move(children)) {
  check_children(this->name(), children_);
}

Status Selector::tick(HiderContext& ctx) const {
  for (const auto& child : children_) {
    const Status s = child->tick(ctx);
    if (s != Status::Failure) return s;
  }
  return Status::Failure;
}

Condition::Condition(std::string name, Predicate predicate)
    : BehaviorNode(std::move(name)), predicate_(std::move(predicate)) {
  if (!predicate_) throw std::invalid_argument("condition '" + this->name() + "' has no predicate");
}

Status Condition::tick(HiderContext& ctx) const {
  return predicate_(ctx) ? Status::Success : Status::Failure;
}

ActionNode::ActionNode(std::string name, Behavior behavior)
    : BehaviorNode(std::move(name)), behavior_(std::move(behavior)) {
  if (!behavior_) throw std::invalid_argument("action '" + this->name() + "' has no behaviour");
}

Status ActionNode::tick(HiderContext& ctx) const {
  const auto r = behavior_(ctx);
  if (!r) return Status::Failure;
  ctx.action = r->action;
  return r->status;
}

namespace {
void describe_into(const BehaviorNode& node, int depth, std::string& out) {
  out.append(static_cast<std::size_t>(2 * depth), ' ');
  const auto* kids = node.children();
  if (dynamic_cast<const Sequence*>(&node))
    out += "sequence: ";
  else if (dynamic_cast<const Selector*>(&node))
    out += "selector: ";
  else if (dynamic_cast<const Condition*>(&node))
    out += "condition: ";
  else
    out += "action: ";
  out += node.name();
  out += '\n';
  if (kids) {
    for (const auto& c : *kids) describe_into(*c, depth + 1, out);
  }
}
}  // namespace

std::string describe(const BehaviorNode& root) {
  std::string out;
  describe_into(root, 0, out);
  return out;
}

}  // namespace cdp
