#include "room.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <boost/asio/bind_executor.hpp>
#include <boost/asio/post.hpp>
#include <cmath>
#include <ctime>

#include "cdp/session/role_views.hpp"
#include "server_state.hpp"
#include "websocket_session.hpp"

namespace cdp::server {

namespace net = boost::asio;
using nlohmann::json;

std::string iso_time(std::chrono::system_clock::time_point t) {
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count();
  const std::time_t secs = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>(ms % 1000));
  return buf;
}

namespace {

std::shared_ptr<const std::string> shared_text(const json& j) {
  return std::make_shared<const std::string>(j.dump());
}

bool same(const std::weak_ptr<WebsocketSession>& a, const std::shared_ptr<WebsocketSession>& b) {
  return !a.owner_before(b) && !b.owner_before(a);
}

std::vector<double> belief_of(const SeekerController& seeker) {
  std::vector<double> out;
  if (const Belief* b = seeker.belief()) {
    const Eigen::VectorXd p = b->probabilities();
    out.assign(p.data(), p.data() + p.size());
  }
  return out;
}

}  // namespace

std::string_view Room::status_name(Status s) {
  switch (s) {
    case Status::Waiting:
      return "waiting";
    case Status::Running:
      return "running";
    case Status::Paused:
      return "paused";
    case Status::Ended:
      return "ended";
  }
  return "ended";
}

Room::Room(net::io_context& ioc, net::thread_pool& planners, std::shared_ptr<const Environment> env,
           std::shared_ptr<SessionLog> log, std::shared_ptr<StepStats> stats, RoomSetup setup)
    : strand_(net::make_strand(ioc)),
      planners_(planners),
      env_(std::move(env)),
      log_(std::move(log)),
      stats_(std::move(stats)),
      setup_(std::move(setup)),
      period_ms_(setup_.request.period_ms()),
      timer_(strand_),
      resume_timer_(strand_),
      game_(*env_, setup_.request.method, setup_.seeker, setup_.seed, setup_.request.step_limit) {
  if (setup_.request.hider == HiderKind::Simulated)
    simulated_.emplace(env_->bank->strategy(setup_.strategy));
  last_belief_ = belief_of(game_.seeker());
  cdp_map_ = shared_text(cdp_map_message(*env_->cdp, *env_->world, setup_.seeker.rhp.cdp_radius));
  summary_.code = setup_.code;
  summary_.map = setup_.request.map;
  summary_.method = setup_.request.method;
  summary_.hider = std::string(hider_kind_name(setup_.request.hider));
  summary_.step_limit = setup_.request.step_limit;
  summary_.step_period_ms = period_ms_;
  summary_.status = "waiting";
}

void Room::start() {
  net::post(strand_, [self = shared_from_this()] {
    if (self->simulated_) self->begin_session();
  });
}

RoomSummary Room::summary() const {
  std::lock_guard lock(summary_mutex_);
  return summary_;
}

void Room::update_summary() {
  auto count = [](std::vector<std::weak_ptr<WebsocketSession>>& v) {
    std::erase_if(v, [](const auto& w) { return w.expired(); });
    return static_cast<int>(v.size());
  };
  const int spectators = count(spectators_);
  const int inspectors = count(inspectors_);
  std::lock_guard lock(summary_mutex_);
  const bool away = hider_away_ && (status_ == Status::Running || status_ == Status::Paused);
  summary_.status = away ? "hider_away" : std::string(status_name(status_));
  summary_.step = game_.match().state().step;
  summary_.hider_connected = simulated_.has_value() || !hider_.expired();
  summary_.spectators = spectators;
  summary_.inspectors = inspectors;
  summary_.outcome = outcome_;
  if (session_ >= 0) summary_.session = session_;
  if (status_ == Status::Ended && !summary_.ended_at)
    summary_.ended_at = std::chrono::steady_clock::now();
}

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
  return info;
}

WelcomeMessage Room::welcome_for(Role role) const {
  WelcomeMessage w;
  w.role = role;
  w.room = setup_.code;
  const Map& map = env_->world->map();
  const bool layout = role == Role::Inspector || setup_.request.show_map;
  w.map = map_layout(map, layout);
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
  }
  w.step_limit = setup_.request.step_limit;
  w.step_period_ms = period_ms_;
  w.status = std::string(status_name(status_));
  return w;
}

StateMessage Room::state_message() const {
  const MatchState& s = game_.match().state();
  return session::hider_state(*env_->world, s.hider, s.seeker, s.step, game_.match().step_limit(),
                              setup_.request.show_map, std::string(status_name(status_)));
}

InspectMessage Room::inspect_message(const std::optional<Action>& hider_action,
                                     const std::optional<Action>& seeker_action,
                                     const std::optional<std::string>& hider_input) const {
  InspectMessage m;
  m.step = game_.match().state().step;
  m.step_limit = game_.match().step_limit();
  m.hider = game_.match().state().hider;
  m.seeker = game_.match().state().seeker;
  m.hider_sees_seeker = game_.match().hider_sees_seeker();
  m.seeker_sees_hider = game_.match().seeker_sees_hider();
  m.hider_action = hider_action;
  m.seeker_action = seeker_action;
  m.hider_input = hider_input;
  for (std::size_t i = 0; i < last_belief_.size(); ++i) {
    m.belief.emplace_back(env_->bank->strategy(static_cast<int>(i)).name(), last_belief_[i]);
  }
  m.mode = last_mode_;
  m.planning_ms = last_planning_ms_;
  m.overrun = overrun_;
  m.plan = last_plan_;
  m.status = std::string(status_name(status_));
  return m;
}

void Room::broadcast_state(std::shared_ptr<const std::string> state,
                           std::shared_ptr<const std::string> inspect) {
  last_state_ = std::move(state);
  last_inspect_ = std::move(inspect);
  if (auto h = hider_.lock()) h->send(last_state_);
  for (const auto& w : spectators_) {
    if (auto s = w.lock()) s->send(last_state_);
  }
  for (const auto& w : inspectors_) {
    if (auto s = w.lock()) s->send(last_inspect_);
  }
}

void Room::broadcast_status() {
  broadcast_state(shared_text(to_json(state_message())),
                  shared_text(to_json(inspect_message(last_hider_action_, last_seeker_action_,
                                                      last_hider_input_))));
}

void Room::broadcast_all(const std::shared_ptr<const std::string>& message) {
  if (auto h = hider_.lock()) h->send(message);
  for (const auto* list : {&spectators_, &inspectors_}) {
    for (const auto& w : *list) {
      if (auto s = w.lock()) s->send(message);
    }
  }
}

void Room::join(std::shared_ptr<WebsocketSession> session, Hello hello) {
  net::post(strand_, [self = shared_from_this(), session = std::move(session),
                      hello = std::move(hello)] {
    auto refuse = [&](ErrorCode code, std::string text) {
      session->join_refused(code, std::move(text));
    };
    if (hello.role == Role::Hider) {
      if (self->simulated_)
        return refuse(ErrorCode::RoleTaken, "room " + self->code() + " has a simulated hider");
      if (self->status_ == Status::Ended)
        return refuse(ErrorCode::GameOver, "the game in room " + self->code() + " has ended");
      if (!self->hider_.expired())
        return refuse(ErrorCode::RoleTaken, "room " + self->code() + " already has its hider");
      if (self->hider_away_) {
        if (!hello.resume) {
          return refuse(
              ErrorCode::RoleTaken,
              "room " + self->code() + " waits for its hider to rejoin with its resume token");
        }
        if (*hello.resume != self->resume_token_)
          return refuse(ErrorCode::BadResume, "that is not this room's resume token");
        return self->rejoin(session);
      }
      if (hello.resume)
        return refuse(ErrorCode::BadResume,
                      "no hider of room " + self->code() + " is away to resume");
      if (self->resume_token_.empty()) self->resume_token_ = generate_token();
      self->hider_ = session;
    } else if (hello.role == Role::Inspector) {
      self->inspectors_.push_back(session);
    } else {
      self->spectators_.push_back(session);
    }
    // joined() before the first message, so that the session knows its room when the client
    // answers the welcome.
    session->joined(self, hello.role);
    session->send(shared_text(to_json(self->welcome_for(hello.role))));
    spdlog::info("room {}: a {} joined", self->code(), role_name(hello.role));
    if (hello.role == Role::Inspector) session->send(self->cdp_map_);
    if (hello.role == Role::Hider && self->status_ == Status::Waiting) {
      self->begin_session();  // broadcasts the first state to everyone, the hider included
    } else {
      const auto& latest = hello.role == Role::Inspector ? self->last_inspect_ : self->last_state_;
      if (latest) session->send(latest);
      if (self->end_) session->send(self->end_);
    }
    self->update_summary();
  });
}

void Room::leave(std::shared_ptr<WebsocketSession> session) {
  net::post(strand_, [self = shared_from_this(), session = std::move(session)] {
    for (auto* list : {&self->spectators_, &self->inspectors_}) {
      std::erase_if(*list, [&](const auto& w) { return same(w, session); });
    }
    if (same(self->hider_, session) && !self->simulated_) {
      self->hider_.reset();
      if (self->status_ == Status::Running || self->status_ == Status::Paused) self->hider_left();
    }
    self->update_summary();
  });
}

void Room::submit(std::shared_ptr<WebsocketSession> session, ActionInput input,
                  std::chrono::system_clock::time_point received) {
  net::post(strand_, [self = shared_from_this(), session = std::move(session), input, received] {
    auto refuse = [&](ErrorCode code, std::string text) {
      session->send(shared_text(error_message(code, std::move(text))));
    };
    if (!same(self->hider_, session))
      return refuse(ErrorCode::OutOfTurn, "only the room's hider sends actions");
    if (self->status_ == Status::Ended) return refuse(ErrorCode::GameOver, "the game has ended");
    const int step = self->game_.match().state().step;
    if (input.step != step) {
      return refuse(ErrorCode::OutOfTurn, "the action is for step " + std::to_string(input.step) +
                                              " but the game is at step " + std::to_string(step));
    }
    const Cell at = self->game_.match().state().hider.cell;
    if (!self->env_->world->grid().is_legal(at, input.action)) {
      return refuse(ErrorCode::IllegalMove, "the move " + std::string(action_name(input.action)) +
                                                " is not legal from [" + std::to_string(at.row) +
                                                "," + std::to_string(at.col) + "]");
    }
    self->input_ = Input{input.action, iso_time(received)};
    self->try_step();
  });
}

void Room::control(std::shared_ptr<WebsocketSession> session, Control command) {
  net::post(strand_, [self = shared_from_this(), session = std::move(session), command] {
    if (self->status_ == Status::Ended) {
      session->send(shared_text(error_message(ErrorCode::GameOver, "the game has ended")));
      return;
    }
    switch (command.command) {
      case ControlCommand::Pause:
        if (self->status_ == Status::Running) {
          self->status_ = Status::Paused;
          self->broadcast_status();
        }
        break;
      case ControlCommand::Resume:
        if (self->status_ == Status::Paused) {
          self->status_ = Status::Running;
          self->broadcast_status();
          self->try_step();
        }
        break;
      case ControlCommand::Step:
        if (self->status_ == Status::Paused) {
          self->step_once_ = true;
          self->try_step();
        }
        break;
    }
    spdlog::info("room {}: inspector {} (status {})", self->code(), control_name(command.command),
                 status_name(self->status_));
    self->update_summary();
  });
}

void Room::end_at_shutdown() {
  if (status_ == Status::Running || status_ == Status::Paused) {
    spdlog::warn("room {}: the server stops at step {}; the session is abandoned", code(),
                 game_.match().state().step);
    finish("abandoned");
  }
}

void Room::hider_left() {
  hider_away_ = true;
  spdlog::warn("room {}: the hider disconnected at step {}; paused for {} ms for it to rejoin",
               code(), game_.match().state().step, setup_.resume_window.count());
  resume_timer_.expires_after(setup_.resume_window);
  resume_timer_.async_wait(
      net::bind_executor(strand_, [self = shared_from_this()](boost::system::error_code ec) {
        if (ec || !self->hider_away_ || self->status_ == Status::Ended) return;
        spdlog::warn("room {}: the hider did not rejoin in time; the session is abandoned",
                     self->code());
        self->finish("abandoned");
      }));
}

void Room::rejoin(const std::shared_ptr<WebsocketSession>& session) {
  hider_away_ = false;
  resume_timer_.cancel();
  hider_ = session;
  session->joined(shared_from_this(), Role::Hider);
  session->send(shared_text(to_json(welcome_for(Role::Hider))));
  if (last_state_) session->send(last_state_);
  spdlog::info("room {}: the hider rejoined at step {}", code(), game_.match().state().step);
  // A timed step starts its period again: the hider has had no time to answer.
  if (period_ms_ > 0) {
    period_over_ = false;
    last_step_time_ = std::chrono::steady_clock::now();
    arm_timer();
  }
  update_summary();
}

void Room::begin_session() {
  try {
    session_ = log_->begin_session(session_info());
  } catch (const std::exception& e) {
    spdlog::error("room {}: the session log failed: {}", code(), e.what());
    status_ = Status::Ended;
    outcome_ = "error";
    broadcast_all(
        shared_text(error_message(ErrorCode::Internal, "the session log could not be written")));
    update_summary();
    return;
  }
  status_ = Status::Running;
  spdlog::info(
      "room {}: session {} started on {} with the {} seeker, {} hider{}{}, seed {}, {}", code(),
      session_, setup_.request.map, setup_.request.method, hider_kind_name(setup_.request.hider),
      setup_.strategy >= 0 ? " asked to follow " : "",
      setup_.strategy >= 0 ? env_->bank->strategy(setup_.strategy).name() : "", setup_.seed,
      period_ms_ > 0 ? std::to_string(period_ms_) + " ms a step" : std::string("lock-step"));
  last_step_time_ = std::chrono::steady_clock::now();
  broadcast_state(shared_text(to_json(state_message())),
                  shared_text(to_json(inspect_message(std::nullopt, std::nullopt, std::nullopt))));
  update_summary();
  begin_cycle();
}

void Room::begin_cycle() {
  decision_.reset();
  input_.reset();
  overrun_ = false;
  period_over_ = period_ms_ == 0;
  deciding_ = true;
  const SeekerObservation obs = game_.match().seeker_observation();
  net::post(planners_, [self = shared_from_this(), obs] {
    const SeekerDecision made = self->game_.decide(obs);
    Decision d;
    d.action = made.action;
    d.planning_ms = made.planning_ms;
    d.mode = std::string(made.mode);
    d.belief = belief_of(self->game_.seeker());
    if (made.plan && d.mode == "plan") d.plan = plan_view(*made.plan, *self->env_->bank);
    net::post(self->strand_,
              [self, d = std::move(d)]() mutable { self->on_decision(std::move(d)); });
  });
  if (period_ms_ > 0) arm_timer();
}

void Room::arm_timer() {
  timer_.expires_at(last_step_time_ + std::chrono::milliseconds(period_ms_));
  timer_.async_wait(
      net::bind_executor(strand_, [self = shared_from_this()](boost::system::error_code ec) {
        if (ec) return;  // cancelled: re-armed, or the room ended
        self->on_timer();
      }));
}

void Room::on_decision(Decision d) {
  deciding_ = false;
  if (status_ == Status::Ended) return;
  if (period_ms_ > 0 && period_over_) {
    overrun_ = true;
    spdlog::warn(
        "room {}: the seeker's decision for step {} came after the {} ms period (planning took "
        "{:.1f} ms); "
        "the step waited for it",
        code(), game_.match().state().step + 1, period_ms_, d.planning_ms);
  }
  decision_ = std::move(d);
  try_step();
}

void Room::on_timer() {
  if (status_ == Status::Ended) return;
  period_over_ = true;
  try_step();
}

void Room::try_step() {
  if (status_ == Status::Ended || status_ == Status::Waiting || hider_away_) return;
  if (status_ == Status::Paused && !step_once_) return;
  if (!decision_) return;
  if (status_ == Status::Running && !period_over_) return;
  if (period_ms_ == 0 && !simulated_ && !input_ && !step_once_) return;
  step_once_ = false;
  play_step();
}

void Room::play_step() {
  const Decision d = std::move(*decision_);
  decision_.reset();
  Action hider_action = Action::Stay;
  std::optional<std::string> hider_input;
  std::string received_at;
  if (simulated_) {
    hider_action = simulated_->act(game_.match().hider_observation());
  } else if (input_) {
    hider_action = input_->action;
    hider_input = std::string(action_name(input_->action));
    received_at = input_->received_at;
  }
  try {
    game_.step(hider_action, d.action);
  } catch (const std::exception& e) {
    // Both actions were checked to be legal: this is a bug, and the room cannot go on.
    spdlog::error("room {}: the step failed: {}", code(), e.what());
    broadcast_all(shared_text(error_message(ErrorCode::Internal, "the step could not be played")));
    finish("abandoned");
    return;
  }
  last_belief_ = d.belief;
  last_planning_ms_ = d.planning_ms;
  last_mode_ = d.mode;
  last_plan_ = d.plan;
  last_hider_action_ = hider_action;
  last_seeker_action_ = d.action;
  last_hider_input_ = hider_input;

  const MatchState& s = game_.match().state();
  StepRecord rec;
  rec.step = s.step;
  rec.hider_row = s.hider.cell.row;
  rec.hider_col = s.hider.cell.col;
  rec.hider_heading = static_cast<int>(s.hider.heading);
  rec.seeker_row = s.seeker.cell.row;
  rec.seeker_col = s.seeker.cell.col;
  rec.seeker_heading = static_cast<int>(s.seeker.heading);
  rec.hider_sees_seeker = game_.match().hider_sees_seeker();
  rec.seeker_sees_hider = game_.match().seeker_sees_hider();
  rec.hider_action = std::string(action_name(hider_action));
  rec.seeker_action = std::string(action_name(d.action));
  rec.hider_input = hider_input.value_or("");
  rec.input_received_at = received_at;
  rec.belief = d.belief;
  rec.planning_ms = d.planning_ms;
  rec.seeker_mode = d.mode;
  try {
    log_->append_step(session_, rec);  // durable before anyone hears of the step
  } catch (const std::exception& e) {
    spdlog::error("room {}: the session log failed at step {}: {}", code(), s.step, e.what());
    broadcast_all(
        shared_text(error_message(ErrorCode::Internal, "the session log could not be written")));
    finish("abandoned");
    return;
  }
  if (game_.match().over()) status_ = Status::Ended;
  broadcast_state(shared_text(to_json(state_message())),
                  shared_text(to_json(inspect_message(hider_action, d.action, hider_input))));
  const auto deadline = last_step_time_ + std::chrono::milliseconds(period_ms_);
  last_step_time_ = std::chrono::steady_clock::now();
  if (period_ms_ > 0 && status_ != Status::Paused) {  // a paused step has no deadline
    stats_->record(std::chrono::duration<double, std::milli>(last_step_time_ - deadline).count(),
                   overrun_);
  }
  if (game_.match().over()) {
    finish(outcome_name(s.outcome));
    return;
  }
  update_summary();
  begin_cycle();
}

void Room::finish(std::string_view outcome) {
  status_ = Status::Ended;
  outcome_ = std::string(outcome);
  timer_.cancel();
  resume_timer_.cancel();
  hider_away_ = false;
  const int steps = game_.match().state().step;
  if (session_ >= 0) {
    try {
      log_->end_session(session_, *outcome_, steps, iso_time(std::chrono::system_clock::now()));
    } catch (const std::exception& e) {
      spdlog::error("room {}: the session log could not end session {}: {}", code(), session_,
                    e.what());
    }
  }
  spdlog::info("room {}: session {} ended: {} after {} steps", code(), session_, outcome, steps);
  end_ = shared_text(end_message(outcome, steps));
  broadcast_all(end_);
  update_summary();
}

}  // namespace cdp::server
