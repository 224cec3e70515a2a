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

}  // namespace

namespace {

// A room's start: the game's own rule, and a person's hider facing the most open way, so that the
// first frame shows the room and not a wall (StartRule::hider_faces_open).
StartRule start_rule(HiderKind hider) {
  StartRule rule;
  rule.hider_faces_open = hider == HiderKind::Person;
  return rule;
}

}  // namespace

Room::Room(net::io_context& ioc, net::thread_pool& planners, std::shared_ptr<const Environment> env,
           std::shared_ptr<LogWriter> log, std::shared_ptr<StepStats> stats, RoomSetup setup)
    : strand_(net::make_strand(ioc)),
      planners_(planners),
      env_(std::move(env)),
      log_(std::move(log)),
      stats_(std::move(stats)),
      setup_(std::move(setup)),
      period_ms_(setup_.request.period_ms()),
      timer_(strand_),
      resume_timer_(strand_),
      game_(*env_, setup_.request.method, setup_.seeker, setup_.seed, setup_.request.step_limit,
            start_rule(setup_.request.hider)),
      schedule_(std::chrono::milliseconds(period_ms_)) {
  if (setup_.request.hider == HiderKind::Simulated)
    simulated_.emplace(env_->bank->strategy(setup_.strategy));
  last_.seeker.belief = session::belief_values(game_.seeker());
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

template <typename Work>
void Room::when_logged(Work&& work) {
  net::post(strand_, [self = shared_from_this(), work = std::forward<Work>(work)]() mutable {
    if (self->writing_) {
      self->waiting_.emplace_back(std::move(work));
    } else {
      work();
    }
  });
}

void Room::log_event(std::string_view kind, nlohmann::json detail) {
  // A person's session only: the events are the study's record of what the person did and saw;
  // a simulated hider's steps say everything about it.
  if (simulated_) return;
  session::SessionEvent event{iso_time(std::chrono::system_clock::now()), std::string(kind),
                              game_.match().state().step, detail.dump()};
  // Queued behind the session's start, so its id is known when the event is written; not waited
  // for: nobody is shown anything that depends on it.
  log_->submit(
      [logged = logged_, event = std::move(event)](SessionLog::Batch& batch) {
        if (logged->id >= 0) batch.append_event(logged->id, event);
      },
      [code = code()](const std::string& error) {
        if (!error.empty()) spdlog::warn("room {}: an event could not be logged: {}", code, error);
      });
}

void Room::log_then(LogWriter::Write write, std::function<void(const std::string&)> then) {
  writing_ = true;
  log_->submit(std::move(write), [self = shared_from_this(),
                                  then = std::move(then)](const std::string& error) mutable {
    net::post(self->strand_, [self, then = std::move(then), error] {
      self->writing_ = false;
      then(error);
      self->run_waiting();
    });
  });
}

// What waited for a write, in the order it came, until one of them starts another write.
void Room::run_waiting() {
  std::size_t done = 0;
  while (!writing_ && done < waiting_.size()) {
    auto work = std::move(waiting_[done++]);
    work();
  }
  waiting_.erase(waiting_.begin(), waiting_.begin() + static_cast<std::ptrdiff_t>(done));
}

void Room::join(std::shared_ptr<WebsocketSession> session, Hello hello) {
  when_logged([self = shared_from_this(), session = std::move(session), hello = std::move(hello)] {
    auto refuse = [&](ErrorCode code, std::string text) {
      session->join_refused(code, std::move(text));
    };
    if (hello.role == Role::Hider) {
      if (self->simulated_)
        return refuse(ErrorCode::RoleTaken, "room " + self->code() + " has a simulated hider");
      if (self->status_ == RoomStatus::Ended)
        return refuse(ErrorCode::GameOver, "the game in room " + self->code() + " has ended");
      if (self->members_.hider_connected()) {
        // The token proves the same person, back on a new connection (a reload, a network that
        // dropped) before the old one was seen to be gone: the new one takes the role over.
        const bool playing =
            self->status_ == RoomStatus::Running || self->status_ == RoomStatus::Paused;
        if (!hello.resume || *hello.resume != self->resume_token_ || !playing)
          return refuse(ErrorCode::RoleTaken, "room " + self->code() + " already has its hider");
        self->members_.hider()->replaced("the hider joined again on another connection");
        self->log_event("replaced", json::object());
        return self->rejoin(session);
      }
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
      self->members_.set_hider(session);
    } else {
      self->members_.add_watcher(hello.role, session);
    }
    // joined() before the first message, so that the session knows its room when the client
    // answers the welcome.
    session->joined(self, hello.role);
    session->send(shared_text(to_json(self->welcome_for(hello.role))));
    spdlog::info("room {}: a {} joined", self->code(), role_name(hello.role));
    if (hello.role == Role::Inspector) {
      // Made for the room's first inspector: most rooms never have one.
      if (!self->cdp_map_) {
        self->cdp_map_ = shared_text(cdp_map_message(*self->env_->cdp, *self->env_->world,
                                                     self->setup_.seeker.rhp.cdp_radius));
      }
      session->send(self->cdp_map_);
      if (!self->breakpoints_.set.empty())
        session->send(shared_text(session::to_json(self->breakpoints_)));
    }
    if (hello.role == Role::Hider && self->status_ == RoomStatus::Waiting) {
      self->begin_session();  // broadcasts the first state to everyone, the hider included
      self->log_event("joined", json::object());
    } else if (self->status_ != RoomStatus::Waiting) {
      session->send(hello.role == Role::Inspector ? self->latest_inspect() : self->latest_state());
      if (self->end_) session->send(self->end_);
    }
    self->update_summary();
  });
}

void Room::leave(std::shared_ptr<WebsocketSession> session) {
  when_logged([self = shared_from_this(), session = std::move(session)] {
    if (self->members_.remove(session) && !self->simulated_) {
      if (self->status_ == RoomStatus::Running || self->status_ == RoomStatus::Paused)
        self->hider_left();
    }
    self->update_summary();
  });
}

void Room::submit(std::shared_ptr<WebsocketSession> session, ActionInput input,
                  std::chrono::system_clock::time_point received) {
  when_logged([self = shared_from_this(), session = std::move(session), input, received] {
    auto refuse = [&](ErrorCode code, std::string text) {
      if (self->members_.is_hider(session))
        self->log_event("refused", {{"action", std::string(action_name(input.action))},
                                    {"for_step", input.step},
                                    {"code", std::string(error_code_name(code))}});
      session->send(shared_text(error_message(code, std::move(text))));
    };
    if (!self->members_.is_hider(session))
      return refuse(ErrorCode::OutOfTurn, "only the room's hider sends actions");
    if (self->status_ == RoomStatus::Ended)
      return refuse(ErrorCode::GameOver, "the game has ended");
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
    json detail = {{"action", std::string(action_name(input.action))}};
    if (input.shown_ms) detail["shown_ms"] = *input.shown_ms;
    if (input.pressed_ms) detail["pressed_ms"] = *input.pressed_ms;
    self->log_event("input", std::move(detail));
    self->try_step();
  });
}

void Room::control(std::shared_ptr<WebsocketSession> session, Control command) {
  when_logged([self = shared_from_this(), session = std::move(session), command] {
    if (self->status_ == RoomStatus::Ended) {
      session->send(shared_text(error_message(ErrorCode::GameOver, "the game has ended")));
      return;
    }
    switch (command.command) {
      case ControlCommand::Pause:
        if (self->status_ == RoomStatus::Running) {
          self->status_ = RoomStatus::Paused;
          self->log_event("paused", json::object());
          self->broadcast_step();
        }
        break;
      case ControlCommand::Resume:
        if (self->status_ == RoomStatus::Paused) {
          self->status_ = RoomStatus::Running;
          self->log_event("unpaused", json::object());
          // A step that fell due during the pause is due now: the schedule starts again here.
          self->schedule_.resume(std::chrono::steady_clock::now());
          self->broadcast_step();
          self->try_step();
        }
        break;
      case ControlCommand::Step:
        if (self->status_ == RoomStatus::Paused) {
          self->log_event("stepped", json::object());
          self->step_once_ = true;
          self->try_step();
        }
        break;
    }
    spdlog::info("room {}: inspector {} (status {})", self->code(), control_name(command.command),
                 room_status_name(self->status_));
    self->update_summary();
  });
}

void Room::question(std::shared_ptr<WebsocketSession> session, Question q) {
  when_logged([self = shared_from_this(), session = std::move(session), q = std::move(q)] {
    self->ask(session, q);
  });
}

void Room::set_breakpoints(Breakpoints breakpoints) {
  when_logged(
      [self = shared_from_this(), b = std::move(breakpoints)] { self->apply_breakpoints(b); });
}

void Room::record_history() {
  history_.push_back({game_.match().state().step, last_.seeker.belief, last_.seeker.planning_ms,
                      last_.seeker.mode, last_.overrun});
}

void Room::abandon() {
  when_logged([self = shared_from_this()] {
    if (self->status_ == RoomStatus::Ended) return;
    spdlog::warn("room {}: the operator ended the game at step {}", self->code(),
                 self->game_.match().state().step);
    self->log_event("abandoned", {{"by", "operator"}});
    self->finish("abandoned");
  });
}

void Room::end_at_shutdown() {
  // The answer of a write in flight was posted to the stopped io_context and will never run: what
  // waited for it never will either, and each waiting piece of work holds the room.
  waiting_.clear();
  // A session whose start is still being written is ended too: its end follows its start in the
  // writer's queue.
  const bool starting = status_ == RoomStatus::Waiting && writing_;
  if (status_ == RoomStatus::Running || status_ == RoomStatus::Paused || starting) {
    spdlog::warn("room {}: the server stops at step {}; the session is abandoned", code(),
                 game_.match().state().step);
    finish("abandoned");
  }
}

void Room::hider_left() {
  hider_away_ = true;
  log_event("left", json::object());
  spdlog::warn("room {}: the hider disconnected at step {}; paused for {} ms for it to rejoin",
               code(), game_.match().state().step, setup_.resume_window.count());
  resume_timer_.expires_after(setup_.resume_window);
  resume_timer_.async_wait(
      net::bind_executor(strand_, [self = shared_from_this()](boost::system::error_code ec) {
        if (ec || !self->hider_away_ || self->status_ == RoomStatus::Ended) return;
        spdlog::warn("room {}: the hider did not rejoin in time; the session is abandoned",
                     self->code());
        self->finish("abandoned");
      }));
}

void Room::rejoin(const std::shared_ptr<WebsocketSession>& session) {
  hider_away_ = false;
  log_event("resumed", json::object());
  resume_timer_.cancel();
  members_.set_hider(session);
  session->joined(shared_from_this(), Role::Hider);
  session->send(shared_text(to_json(welcome_for(Role::Hider))));
  session->send(latest_state());
  spdlog::info("room {}: the hider rejoined at step {}", code(), game_.match().state().step);
  // A timed step starts its period again: the hider has had no time to answer.
  if (period_ms_ > 0) {
    period_over_ = false;
    schedule_.begin(std::chrono::steady_clock::now());
    arm_timer();
  }
  update_summary();
}

void Room::begin_session() {
  log_then([logged = logged_, info = session_info()](
               SessionLog::Batch& batch) { logged->id = batch.begin_session(info); },
           [this, logged = logged_](const std::string& error) {
             // The id is read here, on the strand, after the writer's post: no race.
             if (error.empty()) session_ = logged->id;
             session_logged(error);
           });
}

// The session's start is committed (or could not be): the game begins.
void Room::session_logged(const std::string& error) {
  if (!error.empty()) {
    spdlog::error("room {}: the session log failed: {}", code(), error);
    status_ = RoomStatus::Ended;
    outcome_ = "error";
    broadcast_all(
        shared_text(error_message(ErrorCode::Internal, "the session log could not be written")));
    update_summary();
    return;
  }
  status_ = RoomStatus::Running;
  first_move_pending_ = period_ms_ > 0 && !simulated_;
  record_history();
  spdlog::info(
      "room {}: session {} started on {} with the {} seeker, {} hider{}{}, seed {}, {}", code(),
      session_, setup_.request.map, setup_.request.method, hider_kind_name(setup_.request.hider),
      setup_.strategy >= 0 ? " asked to follow " : "",
      setup_.strategy >= 0 ? env_->bank->strategy(setup_.strategy).name() : "", setup_.seed,
      period_ms_ > 0 ? std::to_string(period_ms_) + " ms a step" : std::string("lock-step"));
  broadcast_step();
  schedule_.begin(std::chrono::steady_clock::now());
  update_summary();
  begin_cycle();
}

void Room::begin_cycle() {
  decision_.reset();
  input_.reset();
  overrun_ = false;
  period_over_ = period_ms_ == 0;
  const SeekerObservation obs = game_.match().seeker_observation();
  const bool want_baseline =
      std::any_of(breakpoints_.set.begin(), breakpoints_.set.end(),
                  [](const Breakpoint& b) { return b.when == BreakWhen::CdpChangedAction; });
  net::post(planners_, [self = shared_from_this(), obs, want_baseline] {
    const SeekerDecision made = self->game_.decide(obs);
    Decision d;
    d.action = made.action;
    d.planning_ms = made.planning_ms;
    d.mode = std::string(made.mode);
    d.belief = session::belief_values(self->game_.seeker());
    d.seeker = obs.self;
    d.hider = obs.hider;
    if (made.plan && d.mode == "plan") {
      d.plan = plan_view(*made.plan, *self->env_->bank);
      const CostParts& chosen =
          made.plan->strategies[static_cast<std::size_t>(made.plan->strategy)].parts;
      d.predicted_catch = chosen.caught;
      d.catch_depth = chosen.end_depth;
      if (want_baseline && obs.hider) d.baseline = self->baseline_action(obs, d.belief);
    }
    net::post(self->strand_,
              [self, d = std::move(d)]() mutable { self->on_decision(std::move(d)); });
  });
  if (period_ms_ > 0 && !first_move_pending_) arm_timer();
}

void Room::arm_timer() {
  timer_.expires_at(schedule_.due());
  timer_.async_wait(
      net::bind_executor(strand_, [self = shared_from_this()](boost::system::error_code ec) {
        if (ec) return;  // cancelled: re-armed, or the room ended
        self->on_timer();
      }));
}

void Room::on_decision(Decision d) {
  if (status_ == RoomStatus::Ended) return;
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
  if (status_ == RoomStatus::Ended) return;
  period_over_ = true;
  try_step();
}

void Room::try_step() {
  StepReadiness r;
  r.status = status_;
  r.hider_away = hider_away_;
  r.decided = decision_.has_value();
  // A person's timed game waits for the first move: the clock starts once the person has seen
  // the first frame and answered it, not when their page connected.
  r.timed = period_ms_ > 0 && !first_move_pending_;
  r.period_over = period_over_;
  r.simulated = simulated_.has_value();
  r.hider_input = input_.has_value();
  r.step_once = step_once_;
  if (!ready_to_step(r)) return;
  step_once_ = false;
  play_step();
}

void Room::play_step() {
  Decision d = std::move(*decision_);
  decision_.reset();
  LastStep step;
  Action hider_action = Action::Stay;
  if (simulated_) {
    hider_action = simulated_->act(game_.match().hider_observation());
  } else if (input_) {
    hider_action = input_->action;
    step.hider_input = std::string(action_name(input_->action));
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
  StepRecord rec =
      session::step_record(game_.match(), hider_action, d.action, d.belief, d.planning_ms, d.mode);
  if (input_ && !simulated_) {
    rec.hider_input = std::string(action_name(input_->action));
    rec.input_received_at = input_->received_at;
  }
  step.hider_action = hider_action;
  step.seeker_action = d.action;
  step.seeker = std::move(d);
  step.overrun = overrun_;
  // The step goes out only once it is in the log.
  const int at = rec.step;
  log_then([logged = logged_,
            rec = std::move(rec)](SessionLog::Batch& batch) { batch.append_step(logged->id, rec); },
           [this, step = std::move(step), at](const std::string& error) mutable {
             if (!error.empty()) {
               spdlog::error("room {}: the session log failed at step {}: {}", code(), at, error);
               return fail_log();
             }
             step_logged(std::move(step));
           });
}

// The step just played is committed: everyone hears of it, and the next one begins.
void Room::step_logged(LastStep step) {
  if (step.overrun) ++overruns_;
  max_planning_ms_ = std::max(max_planning_ms_, step.seeker.planning_ms);
  last_ = std::move(step);
  record_history();
  record_decision();
  check_breakpoints();
  if (game_.match().over()) status_ = RoomStatus::Ended;
  broadcast_step();
  record_lateness();
  if (game_.match().over()) {
    finish(outcome_name(game_.match().state().outcome));
    return;
  }
  update_summary();
  begin_cycle();
}

// A timed step's lateness against the schedule; a step played while paused has no deadline,
// and the schedule begins again from it.
void Room::record_lateness() {
  if (period_ms_ == 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (first_move_pending_) {
    // The first move was the person's to make when ready: the schedule begins from it.
    first_move_pending_ = false;
    return schedule_.begin(now);
  }
  if (status_ == RoomStatus::Paused) return schedule_.begin(now);
  stats_->record(schedule_.stepped(now), last_.overrun, period_ms_);
}

// The log could not take a write: the room cannot go on without losing what it would show.
void Room::fail_log() {
  broadcast_all(
      shared_text(error_message(ErrorCode::Internal, "the session log could not be written")));
  finish("abandoned");
}

void Room::finish(std::string_view outcome) {
  status_ = RoomStatus::Ended;
  outcome_ = std::string(outcome);
  timer_.cancel();
  resume_timer_.cancel();
  hider_away_ = false;
  const int steps = game_.match().state().step;
  spdlog::info("room {}: session {} ended: {} after {} steps", code(), session_, outcome, steps);
  end_ = shared_text(end_message(outcome, steps));
  update_summary();
  // The end is queued after the session's start and its steps, and told once it is in the log.
  // The game is over either way: an end the log could not take leaves the session open, and the
  // server's next start closes it as interrupted.
  log_then(
      [logged = logged_, outcome = *outcome_, steps,
       at = iso_time(std::chrono::system_clock::now())](SessionLog::Batch& batch) {
        if (logged->id >= 0) batch.end_session(logged->id, outcome, steps, at);
      },
      [this](const std::string& error) {
        if (!error.empty())
          spdlog::error("room {}: the session log could not end it: {}", code(), error);
        broadcast_all(end_);
      });
}

}  // namespace cdp::server
