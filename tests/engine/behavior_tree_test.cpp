#include "cdp/hider/behavior_tree.hpp"

#include <gtest/gtest.h>

#include "tiny_map.hpp"

namespace cdp {
namespace {

using testing::tiny_world;

// A tree of fixed answers, recording which nodes were ticked.
struct Harness {
  std::vector<std::string> ticked;
  BehaviorPtr condition(const std::string& name, bool value) {
    return std::make_unique<Condition>(name, [this, name, value](const HiderContext&) {
      ticked.push_back(name);
      return value;
    });
  }
  BehaviorPtr action(const std::string& name, std::optional<ActionNode::Result> result) {
    return std::make_unique<ActionNode>(name, [this, name, result](HiderContext&) {
      ticked.push_back(name);
      return result;
    });
  }
};

template <typename... Nodes>
std::vector<BehaviorPtr> list(Nodes... nodes) {
  std::vector<BehaviorPtr> v;
  (v.push_back(std::move(nodes)), ...);
  return v;
}

struct Fixture : ::testing::Test {
  std::shared_ptr<const World> world = tiny_world({"...", "..."});
  HiderObservation obs{{{0, 0}, Heading::E}, std::nullopt, 0};
  HiderMemory memory;
  HiderContext ctx{*world, obs, memory, std::nullopt};
  Harness h;
};

using BehaviorTree = Fixture;

TEST_F(BehaviorTree, SequenceStopsAtTheFirstChildThatDoesNotSucceed) {
  Sequence seq("seq",
               list(h.condition("a", true), h.condition("b", false), h.condition("c", true)));
  EXPECT_EQ(seq.tick(ctx), Status::Failure);
  EXPECT_EQ(h.ticked, (std::vector<std::string>{"a", "b"}));
}

TEST_F(BehaviorTree, SequenceSucceedsWhenAllDo) {
  Sequence seq("seq", list(h.condition("a", true),
                           h.action("go", ActionNode::Result{Action::N, Status::Success})));
  EXPECT_EQ(seq.tick(ctx), Status::Success);
  EXPECT_EQ(ctx.action, Action::N);
}

TEST_F(BehaviorTree, SelectorStopsAtTheFirstChildThatDoesNotFail) {
  Selector sel("sel", list(h.condition("a", false),
                           h.action("run", ActionNode::Result{Action::W, Status::Running}),
                           h.condition("never", true)));
  EXPECT_EQ(sel.tick(ctx), Status::Running);
  EXPECT_EQ(ctx.action, Action::W);
  EXPECT_EQ(h.ticked, (std::vector<std::string>{"a", "run"}));
}

TEST_F(BehaviorTree, SelectorFailsWhenAllFail) {
  Selector sel("sel", list(h.condition("a", false), h.action("cannot", std::nullopt)));
  EXPECT_EQ(sel.tick(ctx), Status::Failure);
  EXPECT_FALSE(ctx.action.has_value());
}

TEST_F(BehaviorTree, ConstructionRejectsEmptyComposites) {
  EXPECT_THROW(Sequence("empty", {}), std::invalid_argument);
  EXPECT_THROW(Selector("empty", {}), std::invalid_argument);
  EXPECT_THROW(Condition("none", nullptr), std::invalid_argument);
}

TEST_F(BehaviorTree, DescribeDrawsTheTree) {
  Selector sel("root", list(std::make_unique<Sequence>("s", list(h.condition("c", true))),
                            h.action("a", std::nullopt)));
  EXPECT_EQ(describe(sel), "selector: root\n  sequence: s\n    condition: c\n  action: a\n");
}

}  // namespace
}  // namespace cdp
