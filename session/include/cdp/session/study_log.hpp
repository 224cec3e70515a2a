#pragma once
// The study tables of the session log (session_log.cpp has their schema): each participant's
// assignment and progress, their trials as assigned, their answers and the events of their run;
// and the study's data for analysis, one row per trial and one per step (docs/study.md).
//
// Over its own SQLite connection to the session log's file, which SessionLog has made (schema 3
// or later). The server writes a few rows per participant and page, from its network thread:
// SQLite's busy timeout orders them with the log's group commits. Thread-safe.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

struct sqlite3;

namespace cdp::session {

struct StudyParticipant {
  std::string participant;
  int number = 0;                            // 0, 1, ... in order of first visit
  std::vector<std::string> condition_order;  // the conditions' names as assigned
  std::string stage;                         // docs/study.md's stages
  int trial = 0;                             // the current trial's number
  std::string created_at, updated_at;
};

struct StudyTrial {
  int trial = 0;
  bool practice = false;
  std::string condition, method, map, strategy;
  std::uint64_t seed = 0;
  std::string room_request;             // the RoomRequest as JSON, to make the room from
  std::vector<std::string> strategies;  // the map's strategies in the belief's order
};

// A session played for a trial (an attempt): several when a game was abandoned or interrupted.
struct TrialSession {
  std::int64_t id = 0;
  std::optional<std::string> outcome;
  int steps = 0;
  std::string started_at;
  std::optional<std::string> ended_at;
};

// One assigned trial with what was played for it: how many attempts, and the one that counts (the
// first that ended caught or escaped, else the latest; none when never played).
struct TrialResult {
  StudyParticipant participant;
  StudyTrial trial;
  int step_limit = 0;  // from the trial's room request
  int attempts = 0;
  std::optional<TrialSession> counted;
};

class StudyLog {
 public:
  // Opens the session log's file; throws std::runtime_error naming it when it cannot, or when its
  // schema has no study tables (a file not yet opened by this version's SessionLog).
  explicit StudyLog(const std::filesystem::path& file);
  ~StudyLog();
  StudyLog(const StudyLog&) = delete;
  StudyLog& operator=(const StudyLog&) = delete;

  std::optional<StudyParticipant> participant(const std::string& study,
                                              const std::string& participant) const;
  std::vector<StudyParticipant> participants(const std::string& study) const;
  std::vector<std::string> studies() const;  // the names of the studies with participants
  std::vector<StudyTrial> trials(const std::string& study, const std::string& participant) const;

  // A participant's assignment: given its number and the earlier participants' condition orders,
  // its own order and trials.
  using Assign = std::function<std::pair<std::vector<std::string>, std::vector<StudyTrial>>(
      int number, const std::vector<std::vector<std::string>>& earlier)>;
  // The participant as registered: at first sight numbered and assigned in one transaction (so
  // two first visits at once get two numbers), with `stage`; else as it was.
  StudyParticipant register_participant(const std::string& study, const std::string& participant,
                                        const std::string& stage, const std::string& now,
                                        const Assign& assign);
  void set_progress(const std::string& study, const std::string& participant,
                    const std::string& stage, int trial, const std::string& now);
  // kind: consent, check or questionnaire; value: JSON text.
  void add_response(const std::string& study, const std::string& participant,
                    const std::string& kind, const std::string& item, const std::string& value,
                    const std::string& now);
  // How many answers of a kind the participant has given.
  int responses(const std::string& study, const std::string& participant,
                const std::string& kind) const;
  void add_event(const std::string& study, const std::string& participant, const std::string& kind,
                 const std::string& detail, const std::string& now);

  // Every assigned trial of the study, by participant number then trial.
  std::vector<TrialResult> trial_results(const std::string& study) const;

  // The sessions of one trial, in the order played.
  std::vector<TrialSession> trial_sessions(const std::string& study, const std::string& participant,
                                           int trial) const;

  // The data of a study, format "csv" or "jsonl" (CSV by RFC 4180, as SessionLog's export):
  //   trials: one row per assigned trial, with its condition and the attempt that counts (the
  //           first that ended caught or escaped, else the latest), its outcome and steps;
  //   steps:  one row per step of the counted attempts, headings and actions as compass letters,
  //           the belief as one column per strategy named belief_<strategy>, and the step's
  //           timings from the events (when its state was sent; the client's shown_ms and
  //           pressed_ms of the input it played).
  void export_trials(std::ostream& out, const std::string& study, const std::string& format) const;
  void export_steps(std::ostream& out, const std::string& study, const std::string& format) const;
  //   events: every event of every session played for the study's trials (all attempts).
  void export_events(std::ostream& out, const std::string& study, const std::string& format) const;
  //   answers: every answer (consent, each check attempt, each questionnaire item), its value as
  //            JSON text (a number, a string, a list of choice numbers).
  void export_answers(std::ostream& out, const std::string& study, const std::string& format) const;

 private:
  void exec(const char* sql, const std::string& what) const;

  mutable std::mutex mutex_;
  sqlite3* db_ = nullptr;
  std::filesystem::path file_;
};

}  // namespace cdp::session
