// When the tree explorer shows the cdp-watch parts, and how it writes the belief's entropy.

#include "logic/watch_view.hpp"

#include <gtest/gtest.h>

#include "cdp/planning/rhp_planner.hpp"
#include "test_environment.hpp"

namespace cdp::client::test {
namespace {

TEST(WatchView, ShownForCdpWatchOrAPlanWithWatchData) {
  // The cdp planner's plan, read back: no watch data, so a cdp or distance page shows none.
  const auto env = environment("small-dense-room");
  RhpPlanner planner(*env->bank, *env->cdp);
  const Eigen::VectorXd belief =
      Eigen::VectorXd::Constant(env->bank->size(), 1.0 / env->bank->size());
  Plan plan = planner.search_merged({{12, 12}, Heading::N}, {{9, 9}, Heading::S}, belief);
  auto view = [&] { return session::plan_view(plan, *env->bank); };
  EXPECT_FALSE(shows_watch(view(), std::string("cdp")));
  EXPECT_FALSE(shows_watch(view(), std::nullopt));
  EXPECT_TRUE(shows_watch(view(), std::string(kWatchMethod)));
  plan.tree.at(1).watched = true;
  EXPECT_TRUE(shows_watch(view(), std::string("cdp")));
  plan.tree.at(1).watched = false;
  plan.strategies.at(0).parts.intercept = true;
  EXPECT_TRUE(shows_watch(view(), std::nullopt));
}

TEST(WatchView, EntropyInNatsWithTwoDecimals) {
  EXPECT_EQ(milli_nats_text(1386), "1.39");
  EXPECT_EQ(milli_nats_text(0), "0.00");
  EXPECT_EQ(nats_text(0.6931), "0.69");
}

}  // namespace
}  // namespace cdp::client::test
