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

// A key held for `held_ms`, the frames 16 ms apart as at 60 a second: the moves it sends.
int moves_for_hold(double held_ms) {
  HeldMove held;
  int sent = 1;  // the press itself
  held.press(87, Action::N, 0);
  for (double t = 16; t < held_ms; t += 16) {
    if (held.due(t)) {
      ++sent;
      held.repeated(t);
    }
  }
  held.release(87);
  return sent;
}

// As a person holds a key: a tap of 20 or 150 ms is one step, 400 ms two, a second four; the
// numbers as the web page's HeldMove (client/web/src/controls.ts).
TEST(HiderInput, AHeldKeyRepeatsAfterTheDelayThenEachInterval) {
  EXPECT_EQ(moves_for_hold(20), 1);
  EXPECT_EQ(moves_for_hold(150), 1);
  EXPECT_EQ(moves_for_hold(400), 2);
  EXPECT_EQ(moves_for_hold(1000), 5);
}

TEST(HiderInput, AReleaseOfAnotherKeyDoesNotStopTheHeldOne) {
  HeldMove held;
  EXPECT_EQ(held.press(65, Action::W, 0), Action::W);
  held.release(68);  // D was not the key held
  EXPECT_EQ(held.due(300), Action::W);
  held.release(65);
  EXPECT_FALSE(held.due(1000));
  EXPECT_FALSE(held.holding());
  // A new press replaces the held move and restarts the delay.
  held.press(65, Action::W, 0);
  held.press(68, Action::E, 100);
  EXPECT_FALSE(held.due(350));
  EXPECT_EQ(held.due(400), Action::E);
}

}  // namespace
}  // namespace cdp::client::test
