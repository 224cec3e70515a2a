#pragma once
// When a room plays its next step: the pacing rule of the room's step (room.hpp, step 2), written
// once and apart from the timers and threads that feed it, so that it can be read and tested as a
// rule.

#include <algorithm>
#include <chrono>
#include <optional>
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

// When a timed room's steps are due: a fixed schedule, one step a period, counted from when it
// began (the session's start, a resume, a person's rejoin), never from when the previous step
// went out. A step that goes out late does not push the later ones back: they fall due on the
// schedule, so a server that falls behind catches up rather than stretching the game, and every
// step's lateness is measured against when it was due.
class StepSchedule {
 public:
  using Clock = std::chrono::steady_clock;

  explicit StepSchedule(std::chrono::milliseconds period) : period_(period) {}

  // The schedule begins at `now`: the next step is due a period later (the session's start, a
  // person hider's rejoin, who has had no time to answer, a step played while paused).
  void begin(Clock::time_point now) { due_ = now + period_; }
  // After a pause: a step that fell due during it is due now; one not yet due keeps its time.
  void resume(Clock::time_point now) { due_ = std::max(due_, now); }
  // The step went out at `now`: how late it was against the schedule (ms), and the next step is
  // due a period after this one was.
  double stepped(Clock::time_point now) {
    const double late = std::chrono::duration<double, std::milli>(now - due_).count();
    due_ += period_;
    return late;
  }
  Clock::time_point due() const { return due_; }

 private:
  std::chrono::milliseconds period_;
  Clock::time_point due_{};
};

}  // namespace cdp::server
