// The hider's controls: the gamepad's stick and pad as map moves, and keys relative to the
// hider's heading.

#include "logic/hider_input.hpp"

#include <gtest/gtest.h>

namespace cdp::client::test {
namespace {

TEST(HiderInput, StickPadAndRelativeMoves) {
  EXPECT_FALSE(action_from_stick(0.1, 0.2));
  EXPECT_EQ(action_from_stick(0, -1), Action::N);  // GLFW's y grows downwards
  EXPECT_EQ(action_from_stick(1, 0), Action::E);
  EXPECT_EQ(action_from_stick(0.7, -0.7), Action::NE);
  EXPECT_EQ(action_from_stick(-0.7, 0.7), Action::SW);
  EXPECT_EQ(action_from_stick(-1, 0.1), Action::W);
  EXPECT_EQ(action_from_pad(true, false, false, true), Action::NE);
  EXPECT_EQ(action_from_pad(false, true, false, false), Action::S);
  EXPECT_FALSE(action_from_pad(true, true, false, false));
  EXPECT_EQ(relative_move(Heading::N, 0), Action::N);
  EXPECT_EQ(relative_move(Heading::N, 2), Action::W);  // left of north
  EXPECT_EQ(relative_move(Heading::N, -2), Action::E);
  EXPECT_EQ(relative_move(Heading::E, 4), Action::W);   // back
  EXPECT_EQ(relative_move(Heading::SE, 1), Action::E);  // forward-left of south-east
  EXPECT_EQ(relative_move(Heading::E, -1), Action::SE);
}

}  // namespace
}  // namespace cdp::client::test
