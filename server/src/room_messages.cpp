// What a room sends each role and logs of itself: the welcome, the hider's state (by the one rule
// of session/role_views.hpp), the inspector's view, the session's record, the room's summary.
// Everything here runs on the room's strand.

#include <spdlog/spdlog.h>

#include "cdp/session/role_views.hpp"
#include "room.hpp"
#include "websocket_session.hpp"

namespace cdp::server {

namespace {

std::shared_ptr<const std::string> shared_text(const nlohmann::json& j) {
  return std::make_shared<const std::string>(j.dump());
}

}  // namespace

SessionInfo Room::session_info() const {
  SessionInfo info;
  info.room = setup_.code;
  info.map = setup_.request.map;
  info.method = setup_.request.method;
  info.hider_kind = std::string(hider_kind_name(setup_.request.hider));
  info.strategy_asked = setup_.strategy >= 0 ? env_->bank->strategy(setup_.strategy).name() : "";
  info.participant = setup_.request.participant;
  info.seed = setup_.seed;
  info.step_limit = setup_.request.step_limit;
  info.step_period_ms = period_ms_;
  info.config_json = seeker_config_json(setup_.seeker);
  info.started_at = iso_time(std::chrono::system_clock::now());
  info.study = setup_.study;
  info.trial = setup_.trial;
  return info;
}

WelcomeMessage Room::welcome_for(Role role) const {
  WelcomeMessage w;
  w.role = role;
  w.room = setup_.code;
  const bool layout = role == Role::Inspector || setup_.request.show_map;
  w.map = map_layout(env_->world->map(), layout);
  w.show_map = layout;
  const std::optional<std::string> asked =
      setup_.strategy >= 0
          ? std::optional<std::string>(env_->bank->strategy(setup_.strategy).name())
          : std::nullopt;
  if (role == Role::Hider) {
    w.your_strategy = asked;
    w.resume_token = resume_token_;
  }
  if (role == Role::Inspector) {
    w.hider_strategy = asked;
    w.method = setup_.request.method;
    for (const auto& s : env_->bank->strategies()) w.strategies.push_back(s.name());
    w.history = history_;
  }
  w.step_limit = setup_.request.step_limit;
  w.step_period_ms = period_ms_;
  w.status = std::string(room_status_name(status_));
  return w;
}

StateMessage Room::state_message() const {
  const MatchState& s = game_.match().state();
  return session::hider_state(*env_->world, s.hider, s.seeker, s.step, game_.match().step_limit(),
                              setup_.request.show_map, std::string(room_status_name(status_)));
}

InspectMessage Room::inspect_message() const {
  const Match& match = game_.match();
  InspectMessage m;
  m.step = match.state().step;
  m.step_limit = match.step_limit();
  m.hider = match.state().hider;
  m.seeker = match.state().seeker;
  m.hider_sees_seeker = match.hider_sees_seeker();
  m.seeker_sees_hider = match.seeker_sees_hider();
  m.hider_action = last_.hider_action;
  m.seeker_action = last_.seeker_action;
  m.hider_input = last_.hider_input;
  const std::vector<double>& belief = last_.seeker.belief;
  for (std::size_t i = 0; i < belief.size(); ++i)
    m.belief.emplace_back(env_->bank->strategy(static_cast<int>(i)).name(), belief[i]);
  m.mode = last_.seeker.mode;
  m.planning_ms = last_.seeker.planning_ms;
  m.overrun = last_.overrun;
  m.plan = last_.seeker.plan;
  m.status = std::string(room_status_name(status_));
  return m;
}

// Each message is made once per step, and only when someone connected is to get it; a late
// joiner has it made then (latest_state, latest_inspect), from the same step: nothing moves the
// game between a step's broadcast and the next one's (room.hpp).
void Room::broadcast_step() {
  last_state_.reset();
  last_inspect_.reset();
  if (members_.hider_connected() || members_.spectators() > 0) latest_state();
  if (members_.inspectors() > 0) latest_inspect();
  members_.send_step(last_state_, last_inspect_);
  // When the hider was sent this state: with the client's shown_ms of its next input, the time
  // the person had it (docs/study.md).
  if (members_.hider_connected())
    log_event("sent", {{"status", std::string(room_status_name(status_))}});
}

const std::shared_ptr<const std::string>& Room::latest_state() {
  if (!last_state_) last_state_ = shared_text(to_json(state_message()));
  return last_state_;
}

const std::shared_ptr<const std::string>& Room::latest_inspect() {
  if (!last_inspect_) last_inspect_ = shared_text(to_json(inspect_message()));
  return last_inspect_;
}

void Room::broadcast_all(const std::shared_ptr<const std::string>& message) {
  members_.send_all(message);
}

void Room::update_summary() {
  const int spectators = members_.spectators();
  const int inspectors = members_.inspectors();
  std::lock_guard lock(summary_mutex_);
  const bool playing = status_ == RoomStatus::Running || status_ == RoomStatus::Paused;
  summary_.status = hider_away_ && playing ? "hider_away" : std::string(room_status_name(status_));
  summary_.step = game_.match().state().step;
  summary_.hider_connected = simulated_.has_value() || members_.hider_connected();
  summary_.spectators = spectators;
  summary_.inspectors = inspectors;
  summary_.outcome = outcome_;
  summary_.overruns = overruns_;
  summary_.max_planning_ms = max_planning_ms_;
  if (session_ >= 0) summary_.session = session_;
  if (status_ == RoomStatus::Ended && !summary_.ended_at)
    summary_.ended_at = std::chrono::steady_clock::now();
}

}  // namespace cdp::server
