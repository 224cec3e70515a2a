#pragma once
// A small behaviour tree (Colledanchise and Ogren, the paper's [4]) for the hider's strategies.
// The tree is reactive: every step it is ticked from the root, and the first action node that
// answers decides the step. Nodes keep no state of their own; what the hider remembers lives in
// HiderMemory, so a strategy is a pure function of (observation, memory) that the planner can
// replay.
//
// Sequence: ticks children in order, stops at the first that does not succeed.
// Selector (fallback): ticks children in order, stops at the first that does not fail.
// Condition: succeeds or fails, never acts.
// Action: sets the step's action and returns Running (still under way) or Success (done), or
// Failure when it cannot act.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cdp/game/match.hpp"
#include "cdp/world/world.hpp"

namespace cdp {

enum class Status { Success, Failure, Running };

// What the hider carries from one step to the next: its estimate of the seeker's pose, the
// paper's (x_s^, y_s^, theta_s^) in the hider's state, set when it last saw the seeker and kept
// while it is evading.
struct HiderMemory {
  std::optional<Pose> seeker_estimate;
  friend bool operator==(const HiderMemory&, const HiderMemory&) = default;
};

struct HiderContext {
  const World& world;
  const HiderObservation& observation;
  HiderMemory& memory;
  std::optional<Action> action;  // set by the action node that decides the step
};

class BehaviorNode {
 public:
  explicit BehaviorNode(std::string name) : name_(std::move(name)) {}
  virtual ~BehaviorNode() = default;
  BehaviorNode(const BehaviorNode&) = delete;
  BehaviorNode& operator=(const BehaviorNode&) = delete;

  virtual Status tick(HiderContext& ctx) const = 0;
  const std::string& name() const { return name_; }
  virtual const std::vector<std::unique_ptr<BehaviorNode>>* children() const { return nullptr; }

 private:
  std::string name_;
};

using BehaviorPtr = std::unique_ptr<BehaviorNode>;

class Sequence final : public BehaviorNode {
 public:
  Sequence(std::string name, std::vector<BehaviorPtr> children);
  Status tick(HiderContext& ctx) const override;
  const std::vector<BehaviorPtr>* children() const override { return &children_; }

 private:
  std::vector<BehaviorPtr> children_;
};

class Selector final : public BehaviorNode {
 public:
  Selector(std::string name, std::vector<BehaviorPtr> children);
  Status tick(HiderContext& ctx) const override;
  const std::vector<BehaviorPtr>* children() const override { return &children_; }

 private:
  std::vector<BehaviorPtr> children_;
};

class Condition final : public BehaviorNode {
 public:
  using Predicate = std::function<bool(const HiderContext&)>;
  Condition(std::string name, Predicate predicate);
  Status tick(HiderContext& ctx) const override;

 private:
  Predicate predicate_;
};

class ActionNode final : public BehaviorNode {
 public:
  // Returns the action to take and whether the node's goal is reached, or nullopt to fail.
  struct Result {
    Action action;
    Status status;  // Running or Success
  };
  using Behavior = std::function<std::optional<Result>(HiderContext&)>;
  ActionNode(std::string name, Behavior behavior);
  Status tick(HiderContext& ctx) const override;

 private:
  Behavior behavior_;
};

// The tree drawn as indented text, for documentation and debugging.
std::string describe(const BehaviorNode& root);

}  // namespace cdp
