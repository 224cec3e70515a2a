// The room's pacing rule: when the next step is played, in every case the room meets.

#include "step_pacing.hpp"

#include <gtest/gtest.h>

namespace cdp::server {
namespace {

StepReadiness running_lock_step() {
  StepReadiness r;
  r.status = RoomStatus::Running;
  r.decided = true;
  r.hider_input = true;
  return r;
}

TEST(StepPacing, LockStepWaitsForTheSeekerAndThePersonBoth) {
  StepReadiness r = running_lock_step();
  EXPECT_TRUE(ready_to_step(r));
  r.decided = false;
  EXPECT_FALSE(ready_to_step(r));  // the planner is still deciding
  r = running_lock_step();
  r.hider_input = false;
  EXPECT_FALSE(ready_to_step(r));  // the person has not moved yet
  r.simulated = true;
  EXPECT_TRUE(ready_to_step(r));  // a simulated hider never waits
}

TEST(StepPacing, TimedStepsWaitForThePeriodNotForThePerson) {
  StepReadiness r = running_lock_step();
  r.timed = true;
  r.hider_input = false;
  EXPECT_FALSE(ready_to_step(r));
  r.period_over = true;
  EXPECT_TRUE(ready_to_step(r));  // no input: the person stays
  r.decided = false;
  EXPECT_FALSE(ready_to_step(r));  // a late decision makes the step wait, never skips it
}

TEST(StepPacing, NothingIsPlayedWaitingEndedOrWithTheHiderAway) {
  for (RoomStatus s : {RoomStatus::Waiting, RoomStatus::Ended}) {
    StepReadiness r = running_lock_step();
    r.status = s;
    r.step_once = true;
    EXPECT_FALSE(ready_to_step(r)) << room_status_name(s);
  }
  StepReadiness r = running_lock_step();
  r.hider_away = true;
  EXPECT_FALSE(ready_to_step(r));
  r.status = RoomStatus::Paused;
  r.step_once = true;
  EXPECT_FALSE(ready_to_step(r));  // not even the inspector's step
}

TEST(StepPacing, PausedPlaysOnlyTheInspectorsOneStep) {
  StepReadiness r = running_lock_step();
  r.status = RoomStatus::Paused;
  EXPECT_FALSE(ready_to_step(r));
  r.step_once = true;
  EXPECT_TRUE(ready_to_step(r));
  r.hider_input = false;
  EXPECT_TRUE(ready_to_step(r));  // the person's missing action plays as stay
  r.timed = true;
  r.period_over = false;
  EXPECT_TRUE(ready_to_step(r));  // a paused step has no period to wait for
  r.decided = false;
  EXPECT_FALSE(ready_to_step(r));  // but it waits for the seeker
}

TEST(StepPacing, StatusNames) {
  EXPECT_EQ(room_status_name(RoomStatus::Waiting), "waiting");
  EXPECT_EQ(room_status_name(RoomStatus::Running), "running");
  EXPECT_EQ(room_status_name(RoomStatus::Paused), "paused");
  EXPECT_EQ(room_status_name(RoomStatus::Ended), "ended");
}

using Clock = StepSchedule::Clock;
using std::chrono::milliseconds;

// A late step does not move the schedule: the next one is due a period after the late one was
// due, and is measured against that.
TEST(StepSchedule, ALateStepDoesNotPushTheLaterOnesBack) {
  const Clock::time_point t0{};
  StepSchedule s(milliseconds(200));
  s.begin(t0);
  EXPECT_EQ(s.due(), t0 + milliseconds(200));
  EXPECT_DOUBLE_EQ(s.stepped(t0 + milliseconds(201)), 1.0);
  EXPECT_EQ(s.due(), t0 + milliseconds(400));
  EXPECT_DOUBLE_EQ(s.stepped(t0 + milliseconds(530)), 130.0);  // a slow commit
  EXPECT_EQ(s.due(), t0 + milliseconds(600));                  // not 730: the game is not stretched
  // The server caught up: the next step is on time again.
  EXPECT_DOUBLE_EQ(s.stepped(t0 + milliseconds(602)), 2.0);
  // Ten steps at 200 ms take two seconds from the start, however the lateness came.
  for (int k = 4; k <= 10; ++k) s.stepped(s.due() + milliseconds(k % 3));
  EXPECT_EQ(s.due(), t0 + milliseconds(2200));
}

// A server that falls behind shows it in every later step, not only the first.
TEST(StepSchedule, FallingBehindShowsInEveryLaterStep) {
  const Clock::time_point t0{};
  StepSchedule s(milliseconds(100));
  s.begin(t0);
  // Every step goes out 150 ms after the previous one: each is later than the one before.
  Clock::time_point sent = t0;
  for (int k = 1; k <= 4; ++k) {
    sent += milliseconds(150);
    EXPECT_DOUBLE_EQ(s.stepped(sent), 50.0 * k) << "step " << k;
  }
}

// A pause: a step that fell due during it is due at the resume; one not yet due keeps its time.
// A new beginning (a rejoin) is a period from then.
TEST(StepSchedule, PausesAndRejoinsStartTheScheduleAgain) {
  const Clock::time_point t0{};
  StepSchedule s(milliseconds(200));
  s.begin(t0);
  s.resume(t0 + milliseconds(150));
  EXPECT_EQ(s.due(), t0 + milliseconds(200));
  s.resume(t0 + milliseconds(5000));
  EXPECT_EQ(s.due(), t0 + milliseconds(5000));
  EXPECT_DOUBLE_EQ(s.stepped(t0 + milliseconds(5003)), 3.0);
  EXPECT_EQ(s.due(), t0 + milliseconds(5200));
  s.begin(t0 + milliseconds(9000));
  EXPECT_EQ(s.due(), t0 + milliseconds(9200));
}

}  // namespace
}  // namespace cdp::server
