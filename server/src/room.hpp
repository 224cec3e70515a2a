#pragma once
// A room: one play session, one authoritative Match, on the room's own strand.
//
// Everything that touches the match runs on the strand; players' inputs are posted to it. The
// seeker's decision (SeekerController::act, the RHP planner) runs on the worker pool and its
// result is posted back, so no socket and no other room ever waits for the planner.
//
// One step, in order:
//   1. the cycle begins: the seeker starts deciding on the worker (from what it saw after the
//      last step), and, in timed mode, the step timer starts;
//   2. the step is played when the seeker's decision is in, AND the period is over (timed mode)
//      or the person's action has arrived (lock-step; a simulated hider never waits): the rule is
//      ready_to_step (step_pacing.hpp), with the pause and the inspector's one step. A decision
//      that comes after the period makes the step wait: no step is skipped, the overrun is
//      logged and flagged to the inspector;
//   3. the hider's action: the simulated hider's, or the person's latest input for this step
//      (stay when none came in time);
//   4. Match::step, then the step is queued to the log's writer (log_writer.hpp), which commits
//      it with the other rooms' steps of the moment in one transaction; only once it is
//      committed, the broadcast: `state` to the hider and the spectators, `inspect` to the
//      inspectors (each message made only when someone connected is to get it); `end` when over.
//      While a write is in flight the room's other work (joins, inputs, controls) waits for it,
//      so that nobody sees a step, or a state built from it, before it is in the log.
//
// A timed room steps on a fixed schedule: step k of the session is due `period` after step
// k - 1 was due, counted from the session's start, not from when the previous step went out, so
// a late step does not push the later ones back (the game is not stretched) and its lateness
// is measured against the schedule (StepStats). The schedule starts again after a pause and when
// a person hider rejoins.
//
// The game is the match runner's (cdp/play/match_runner.hpp): the decision is its first half, the
// step its second. Who is in the room and what each role is sent is RoomMembers'; the messages
// themselves are built in room_messages.cpp.
//
// The session starts when the room is made (simulated hider) or when the hider joins (person).
// A person hider who disconnects mid-game pauses the room; it may rejoin with the resume token of
// its welcome within the resume window, after which the session ends as abandoned.

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/thread_pool.hpp>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cdp/inference/environment.hpp"
#include "cdp/planning/seekers.hpp"
#include "cdp/play/match_runner.hpp"
#include "cdp/session/decision_questions.hpp"
#include "log_writer.hpp"
#include "room_members.hpp"
#include "session_names.hpp"
#include "step_pacing.hpp"
#include "step_stats.hpp"

namespace cdp::server {

class WebsocketSession;

// A room as made from a checked RoomRequest.
struct RoomSetup {
  std::string code;
  RoomRequest request;
  int strategy = -1;          // the bank index of request.strategy; -1 when none was asked
  std::string strategy_name;  // its name ("" when none)
  std::uint64_t seed = 0;     // the seed actually used (drawn when the request had none)
  SeekerConfig seeker;
  std::chrono::milliseconds resume_window{60'000};  // see Limits::resume_window
  std::chrono::steady_clock::time_point created_at = std::chrono::steady_clock::now();
  std::string study;         // a study's trial room: the study's name ...
  std::optional<int> trial;  // ... and the trial's number, for its sessions in the log
};

// What GET /api/rooms shows of a room (nothing that helps a hider), and when its game ended.
struct RoomSummary : RoomListing {
  std::optional<std::chrono::steady_clock::time_point> ended_at;
  // For the study's dashboard (not listed): decisions that came after their period, and the
  // slowest decision so far.
  int overruns = 0;
  double max_planning_ms = 0;
};

class Room : public std::enable_shared_from_this<Room> {
 public:
  Room(boost::asio::io_context& ioc, boost::asio::thread_pool& planners,
       std::shared_ptr<const Environment> env, std::shared_ptr<LogWriter> log,
       std::shared_ptr<StepStats> stats, RoomSetup setup);
  Room(const Room&) = delete;
  Room& operator=(const Room&) = delete;

  // Call once, right after construction: a simulated hider's session starts here.
  void start();

  // Each of these may be called from any thread; the work is posted to the room's strand and
  // the answers (welcome, errors, ...) are sent to the session.
  void join(std::shared_ptr<WebsocketSession> session, Hello hello);
  void leave(std::shared_ptr<WebsocketSession> session);
  void submit(std::shared_ptr<WebsocketSession> session, ActionInput input,
              std::chrono::system_clock::time_point received);
  void control(std::shared_ptr<WebsocketSession> session, Control command);

  // The planner debugger (room_debugger.cpp; docs/protocol.md, "The planner debugger"): an
  // inspector's question about a decision, answered on the planners' pool from the decision's
  // inputs without touching the game; and the room's breakpoints, which pause it.
  void question(std::shared_ptr<WebsocketSession> session, Question question);
  void set_breakpoints(Breakpoints breakpoints);

  // The operator ends the game (a study's trial aborted from the dashboard): abandoned, as when
  // the hider does not come back. Any thread; nothing happens to a game that has ended.
  void abandon();

  // At shutdown, once no thread runs the io_context and the planners have stopped: a session in
  // progress ends as abandoned in the log. Called directly, not through the strand.
  void end_at_shutdown();

  const std::string& code() const { return setup_.code; }
  const RoomSetup& setup() const { return setup_; }
  // Any thread.
  RoomSummary summary() const;

 private:
  struct Decision {  // the seeker's half of a step (MatchRunner::decide), made on the worker
    Action action = Action::Stay;
    double planning_ms = 0;
    std::string mode = "start";    // "start" before the first step
    std::vector<double> belief;    // after the step's update
    std::optional<PlanView> plan;  // when the seeker planned
    // What it decided from, for the debugger: the seeker's pose and the hider as it saw it.
    Pose seeker;
    std::optional<Pose> hider;
    // Baseline 2's first action on the same state, when a breakpoint asks for it.
    std::optional<Action> baseline;
    bool predicted_catch = false;  // the plan's chosen branch ends in a catch ...
    int catch_depth = 0;           // ... this many steps ahead
  };
  struct Input {  // the person's latest action for the current step
    Action action = Action::Stay;
    std::string received_at;
  };
  // The latest step, for the inspect message sent again on a pause or to a late joiner.
  struct LastStep {
    Decision seeker;
    bool overrun = false;  // its decision came after its period
    std::optional<Action> hider_action;
    std::optional<Action> seeker_action;
    std::optional<std::string> hider_input;
  };

  // The debugger (room_debugger.cpp).
  void record_decision();
  // On the strand: a question answered on the pool (or no_decision); the breakpoints set.
  void ask(const std::shared_ptr<WebsocketSession>& session, const Question& q);
  void apply_breakpoints(const Breakpoints& b);
  void answer_next();
  // Baseline 2's first action on a decision's state (for cdp_changed_action); on the worker.
  Action baseline_action(const SeekerObservation& obs, const std::vector<double>& belief) const;
  // Whose decisions the debugger answers about: the room's environment and seeker.
  session::DecisionMaker decision_maker() const;
  // After a step: the breakpoint that holds, if any, with the message that says why.
  std::optional<std::pair<BreakWhen, std::string>> breakpoint_hit();
  void check_breakpoints();

  // The game (room.cpp).
  void begin_session();
  void session_logged(const std::string& error);
  void begin_cycle();
  void arm_timer();
  void on_decision(Decision d);
  void on_timer();
  void try_step();
  void play_step();
  void step_logged(LastStep step);
  void record_lateness();
  void finish(std::string_view outcome);
  void fail_log();
  // Work that arrives from outside the room (a join, an input, a control) runs on the strand once
  // no write is in flight; log_then queues a write and goes on with `then` once it is committed.
  template <typename Work>
  void when_logged(Work&& work);
  void log_then(LogWriter::Write write, std::function<void(const std::string&)> then);
  // An event of a person's session (SessionEvent), queued without waiting for it.
  void log_event(std::string_view kind, nlohmann::json detail);
  void run_waiting();
  void hider_left();
  void rejoin(const std::shared_ptr<WebsocketSession>& session);

  // What each role is sent (room_messages.cpp).
  WelcomeMessage welcome_for(Role role) const;
  StateMessage state_message() const;
  InspectMessage inspect_message() const;
  SessionInfo session_info() const;
  // The latest step's messages, made on first need (a late joiner) when nobody got them.
  const std::shared_ptr<const std::string>& latest_state();
  const std::shared_ptr<const std::string>& latest_inspect();
  void broadcast_step();
  void broadcast_all(const std::shared_ptr<const std::string>& message);
  void update_summary();

  boost::asio::strand<boost::asio::io_context::executor_type> strand_;
  boost::asio::thread_pool& planners_;
  std::shared_ptr<const Environment> env_;
  std::shared_ptr<LogWriter> log_;
  std::shared_ptr<StepStats> stats_;
  const RoomSetup setup_;
  const int period_ms_;
  boost::asio::steady_timer timer_;
  boost::asio::steady_timer resume_timer_;

  // Owned by the strand; its seeker and generator are lent to the worker while it decides
  // (MatchRunner::decide), and its match stays the strand's.
  MatchRunner game_;
  std::optional<SimulatedHider> simulated_;
  RoomStatus status_ = RoomStatus::Waiting;
  std::int64_t session_ = -1;  // the log's id, once the session's start is committed
  // The id as the log's writer knows it: set and read only on the writer's thread, so that the
  // room's later writes (its steps, its end at shutdown) name the session even when the room has
  // not yet heard that its start was committed.
  struct LoggedSession {
    std::int64_t id = -1;
  };
  std::shared_ptr<LoggedSession> logged_ = std::make_shared<LoggedSession>();
  bool writing_ = false;                        // a write to the log is in flight
  std::vector<std::function<void()>> waiting_;  // what arrived meanwhile, in order
  std::optional<std::string> outcome_;

  // The pacing of the current step (step_pacing.hpp).
  std::optional<Decision> decision_;
  bool period_over_ = false;
  bool overrun_ = false;
  int overruns_ = 0;
  // A person's timed game has not had its first move yet: step 0 waits for it, untimed.
  bool first_move_pending_ = false;
  // Every step's belief and decision time, for an inspector who joins late (its welcome).
  std::vector<session::HistoryEntry> history_;
  void record_history();
  double max_planning_ms_ = 0;
  bool step_once_ = false;  // the inspector's "step" while paused
  std::optional<Input> input_;
  StepSchedule schedule_;  // when the steps are due (timed rooms)
  LastStep last_;

  // Every step's decision inputs, so that the debugger can plan any of them again.
  session::DecisionTimeline decisions_;
  struct PendingQuestion {
    std::shared_ptr<WebsocketSession> session;
    Question question;
    session::DecisionInputs decision;
  };
  static constexpr std::size_t kMaxQueuedQuestions = 32;
  std::deque<PendingQuestion> questions_;  // asked, not yet on the pool
  bool answering_ = false;                 // one of the room's questions is on the pool
  Breakpoints breakpoints_;
  bool entropy_was_below_ = false;  // entropy_below holds on the step it first does
  std::vector<int> catches_due_;    // steps by which a plan predicted a catch

  RoomMembers<WebsocketSession> members_;
  std::string resume_token_;  // the person hider's, made when it first joins
  bool hider_away_ = false;   // disconnected mid-game: paused until it rejoins or the window ends
  // What a late joiner is sent: the latest step's messages, the CDP map, the end.
  std::shared_ptr<const std::string> last_state_;
  std::shared_ptr<const std::string> last_inspect_;
  std::shared_ptr<const std::string> cdp_map_;
  std::shared_ptr<const std::string> end_;

  mutable std::mutex summary_mutex_;
  RoomSummary summary_;
};

// The time now as ISO 8601 UTC with milliseconds, e.g. "2026-05-01T12:00:00.123Z".
std::string iso_time(std::chrono::system_clock::time_point t);

}  // namespace cdp::server
