#include "step_pacing.hpp"

namespace cdp::server {

std::string_view room_status_name(RoomStatus s) {
  switch (s) {
    case RoomStatus::Waiting:
      return "waiting";
    case RoomStatus::Running:
      return "running";
    case RoomStatus::Paused:
      return "paused";
    case RoomStatus::Ended:
      return "ended";
  }
  return "ended";
}

bool ready_to_step(const StepReadiness& r) {
  if (r.status == RoomStatus::Ended || r.status == RoomStatus::Waiting || r.hider_away)
    return false;
  if (r.status == RoomStatus::Paused && !r.step_once) return false;
  if (!r.decided) return false;
  if (r.status == RoomStatus::Running && r.timed && !r.period_over) return false;
  if (!r.timed && !r.simulated && !r.hider_input && !r.step_once) return false;
  return true;
}

}  // namespace cdp::server
