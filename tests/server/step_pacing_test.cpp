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

}  // namespace
}  // namespace cdp::server
