#pragma once
// When a room plays its next step: the pacing rule of the room's step (room.hpp, step 2), written
// once and apart from the timers and threads that feed it, so that it can be read and tested as a
// rule.

#include <string_view>

namespace cdp::server {

enum class RoomStatus { Waiting, Running, Paused, Ended };
std::string_view room_status_name(RoomStatus status);  // "waiting", "running", ...

// What the room knows at a moment when the step might be played.
struct StepReadiness {
  RoomStatus status = RoomStatus::Waiting;
  bool hider_away = false;   // a person hider disconnected mid-game and may rejoin
  bool decided = false;      // the seeker's decision for this step is in
  bool timed = false;        // the room steps every period (else lock-step)
  bool period_over = false;  // timed: this step's period has passed
  bool simulated = false;    // the hider is simulated, so it never waits for input
  bool hider_input = false;  // the person's action for this step has arrived
  bool step_once = false;    // the inspector asked for one step while paused
};

// The step is played when the seeker's decision is in and
// - the room runs (not waiting, ended, or with its hider away), or is paused and the inspector
//   asked for one step;
// - running timed, the period is over (a paused step has no period to wait for);
// - lock-step, the person's action is in (a simulated hider never waits), unless it is the
//   inspector's one step, which plays a person's missing action as stay.
bool ready_to_step(const StepReadiness& r);

}  // namespace cdp::server
