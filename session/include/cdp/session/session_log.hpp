#pragma once
// The session log: every play session and every step of it, in SQLite (WAL mode), enough to
// replay a session exactly and to analyse it in pandas or R (export to CSV or JSON Lines).
//
// A step is committed before it is broadcast: append_step() returns only once the row is durable
// in the WAL, so a crash loses at most the step in flight. All calls are thread-safe (one
// connection behind a mutex): rooms on different strands log concurrently.
//
// The file (schema version 3, PRAGMA user_version; see session_log.cpp for the tables and the
// migrations: version 2 added the outcome 'interrupted', version 3 the study columns and tables):
//   sessions  one row per session: the SessionInfo fields, ended_at, outcome, steps
//   steps     one row per step, PRIMARY KEY (session_id, step); belief as a JSON array
//   study_*   the participants of human-subject studies, their trials, answers and events,
//             written by StudyLog (study_log.hpp) over its own connection
// A session's outcome is caught, escaped or abandoned, as its room ended it, or interrupted: the
// server stopped without ending it (killed, crashed, the machine lost power) and a later start
// closed it (close_interrupted()); NULL while it runs.
// The seed is stored as decimal TEXT, since SQLite's integers are signed 64-bit.
// Other processes may read the file while the server writes it (WAL): `cdp-server export` does.

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "cdp/game/match.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace cdp {
class SeekerController;
}

namespace cdp::session {

struct SessionInfo {
  std::string room;            // the room's code
  std::string map;             // the map's name
  std::string method;          // cdp, distance, random
  std::string hider_kind;      // "person" or "simulated"
  std::string strategy_asked;  // the strategy the person is asked to follow (or the simulated one)
  std::string participant;     // the participant id, as the study designer gave it
  std::uint64_t seed = 0;      // the seed of the start and of the seeker's random choices
  int step_limit = 100;
  int step_period_ms = 0;   // 0: lock-step
  std::string config_json;  // the seeker's settings, as JSON, for exact replay
  std::string started_at;   // ISO 8601 UTC
  // A trial of a human-subject study (docs/study.md): the study's name and the trial's number in
  // the participant's list; "" and none for a room made by hand.
  std::string study;
  std::optional<int> trial;
};

struct StepRecord {
  int step = 0;  // the step number after this step (1, 2, ...)
  // Poses after the step: cell and heading (0..7, counter-clockwise from east).
  int hider_row = 0, hider_col = 0, hider_heading = 0;
  int seeker_row = 0, seeker_col = 0, seeker_heading = 0;
  bool hider_sees_seeker = false;
  bool seeker_sees_hider = false;
  std::string hider_action;  // the action the hider played this step (action_name())
  std::string seeker_action;
  std::string hider_input;        // what the person sent ("" for a simulated hider or no input)
  std::string input_received_at;  // ISO 8601 UTC with milliseconds, "" when none
  std::vector<double> belief;     // after this step's update, one per strategy
  double planning_ms = 0;         // the seeker's decision time for this step
  std::string seeker_mode;        // plan, queue, explore, random
};

// Something that happened in a session besides a step (docs/study.md, "The data"): kind is
// joined, left, resumed, replaced, paused, unpaused, stepped, input, refused or sent; step the
// step the game was at; detail a JSON object.
struct SessionEvent {
  std::string at;  // ISO 8601 UTC with milliseconds
  std::string kind;
  int step = 0;
  std::string detail = "{}";
};

// The record of the step just played, as every writer of a log makes it: the match after the
// step, both actions, and the seeker's decision (its belief after the step's update, its
// planning time, how it decided). What the person sent, and when, is the caller's to add.
StepRecord step_record(const Match& after, Action hider_action, Action seeker_action,
                       std::vector<double> belief, double planning_ms, std::string_view mode);

// The seeker's belief as one probability per strategy of the bank; empty for a seeker without one.
std::vector<double> belief_values(const SeekerController& seeker);

class SessionLog {
 public:
  // Opens (creating if needed) the database and its schema; throws std::runtime_error naming the
  // file and SQLite's message when it cannot.
  explicit SessionLog(const std::filesystem::path& file);
  ~SessionLog();
  SessionLog(const SessionLog&) = delete;
  SessionLog& operator=(const SessionLog&) = delete;

  // A new session; returns its id.
  std::int64_t begin_session(const SessionInfo& info);
  // Appends one step; durable when it returns. Throws std::runtime_error on failure: a step number
  // already logged for the session (never overwritten), an unknown session, a session that has
  // ended, a belief or planning_ms that is not a finite number.
  void append_step(std::int64_t session, const StepRecord& step);
  // Ends a session: outcome is "caught", "escaped" or "abandoned"; steps is the last step number.
  // Throws std::invalid_argument for another outcome ("interrupted" too: that is
  // close_interrupted's), a negative steps or an unknown session, and std::runtime_error for a
  // session that has already ended (its outcome is kept).
  void end_session(std::int64_t session, const std::string& outcome, int steps,
                   const std::string& ended_at);
  // Closes every session that has not ended, in one transaction, and returns how many: outcome
  // "interrupted", steps its highest logged step (0 without steps), ended_at the latest time its
  // steps hold (the input_received_at of its last step with a person's input) or else its
  // started_at. For a server at its start, before it opens a room: every session still open then
  // was left open by a run that stopped without ending it. It must not be called while another
  // process is writing sessions to the file: their running sessions would be closed under them.
  int close_interrupted();
  // Logs an event of a session; std::runtime_error for an unknown session (its foreign key) or a
  // detail that is not a JSON object. Events may come after the session's end (a late
  // disconnect).
  void append_event(std::int64_t session, const SessionEvent& event);

  // Writes in one transaction: one commit, so one fsync, for all of them. A server whose rooms
  // step together logs their steps in one batch (group commit) rather than one commit each.
  // The calls are those above and throw as they do; a call that throws leaves the batch's other
  // writes standing, unless its error rolled back the whole transaction, after which every call
  // and commit() throw. Nothing is durable before commit() returns; a batch destroyed without
  // it is rolled back. The batch holds the log: other calls on it, from any thread, wait for it.
  class Batch {
   public:
    explicit Batch(SessionLog& log);  // BEGIN IMMEDIATE; throws when it cannot
    ~Batch();
    Batch(const Batch&) = delete;
    Batch& operator=(const Batch&) = delete;

    std::int64_t begin_session(const SessionInfo& info);
    void append_step(std::int64_t session, const StepRecord& step);
    void append_event(std::int64_t session, const SessionEvent& event);
    void end_session(std::int64_t session, const std::string& outcome, int steps,
                     const std::string& ended_at);
    void commit();

   private:
    template <typename Write>
    auto guarded(Write&& write);

    SessionLog& log_;
    std::unique_lock<std::mutex> lock_;
  };

  struct Session {
    std::int64_t id = 0;
    SessionInfo info;
    std::optional<std::string> ended_at;
    std::optional<std::string> outcome;  // caught, escaped, abandoned, interrupted
    int steps = 0;
  };
  // All sessions by id; the steps of one in step order (std::invalid_argument if it does not
  // exist).
  std::vector<Session> sessions() const;
  std::vector<StepRecord> steps(std::int64_t session) const;
  std::vector<SessionEvent> events(std::int64_t session) const;  // in the order logged

  // The data for analysis: one row per step with its session's fields, all sessions or one, in
  // session then step order (a session without steps has no rows). A session that does not exist
  // is std::invalid_argument, before anything is written.
  //   CSV: a header row; belief as belief_0..belief_{n-1}, n the widest belief in the export (empty
  //        fields for narrower ones); RFC 4180: CRLF line ends, a text field quoted when it holds a
  //        comma, a quote or a line break; booleans true/false; a session not ended has empty
  //        ended_at and outcome.
  //   JSON Lines: one object per step, the same fields, belief an array, null for not ended.
  // Both read one snapshot (a read transaction), so a server writing meanwhile cannot tear them.
  void export_csv(std::ostream& out, std::optional<std::int64_t> session = std::nullopt) const;
  void export_jsonl(std::ostream& out, std::optional<std::int64_t> session = std::nullopt) const;

 private:
  void close() noexcept;
  void open_schema();
  // The writes, with mutex_ held by the caller (a single call, or a Batch).
  std::int64_t begin_session_locked(const SessionInfo& info);
  void append_step_locked(std::int64_t session, const StepRecord& step);
  void append_event_locked(std::int64_t session, const SessionEvent& event);
  void end_session_locked(std::int64_t session, const std::string& outcome, int steps,
                          const std::string& ended_at);

  mutable std::mutex mutex_;
  sqlite3* db_ = nullptr;
  std::filesystem::path file_;
  // Prepared once, for the calls a running server makes (append_step every step).
  sqlite3_stmt* insert_session_ = nullptr;
  sqlite3_stmt* insert_step_ = nullptr;
  sqlite3_stmt* insert_event_ = nullptr;
  sqlite3_stmt* end_session_ = nullptr;
};

}  // namespace cdp::session
