#pragma once
// A human-subject study run by the server (docs/study.md): each participant's way through the
// stages (consent, instructions, practice, check, trials, questionnaire, debrief), the rooms of
// their trials, and the HTTP API under /api/study that the study page and the dashboard use.
//
// The participant's progress lives in the session log's study tables, and whether a trial is
// over in its sessions: a trial is done once a session played for it ended caught or escaped.
// So a reload, a lost connection or a restart of the server finds each participant where they
// were; only a game in progress at a restart is lost, and its trial is played again.
// Thread-safe: the network threads call it for every study request.

#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "cdp/session/study_log.hpp"
#include "cdp/session/study_plan.hpp"

namespace cdp::server {

class ServerState;

// An answer to a study request: the HTTP status and the JSON body.
struct StudyAnswer {
  StudyAnswer() = default;
  StudyAnswer(int s, nlohmann::json b) : status(s), body(std::move(b)) {}
  int status = 200;
  nlohmann::json body;
  // A download instead (the export): its text, type and file name.
  std::optional<std::string> text;
  std::string content_type;
  std::string filename;
};

class StudyRunner {
 public:
  // The plan as checked against the server's maps (check_study_maps); throws StudyFileError.
  StudyRunner(session::StudyPlan plan, ServerState& state, const std::filesystem::path& db);

  const session::StudyPlan& plan() const { return plan_; }

  // GET and POST under /api/study: `path` as sent (not decoded), from "/api/study" on, and
  // `query` what followed its "?"; `operator_` whether the request carried the operator token
  // (for the status, the export and aborting a trial). A participant's ID is decoded only after
  // the path is split at its slashes, so that an ID such as "x/abort" (sent as x%2Fabort) is an
  // ID and not a request to abort x's trial.
  StudyAnswer handle(std::string_view method, std::string_view path, std::string_view query,
                     std::string_view body, bool operator_);

 private:
  StudyAnswer progress(const std::string& pid);
  StudyAnswer act(const std::string& pid, const std::string& action, const nlohmann::json& body);
  StudyAnswer status();
  StudyAnswer abort_trial(const std::string& pid);
  StudyAnswer export_table(std::string_view query);

  // The participant, registered and assigned on first sight, moved past the trials it has
  // finished.
  session::StudyParticipant current(const std::string& pid);
  session::StudyParticipant advance(session::StudyParticipant p);
  // The stage after the instructions, or after a trial has ended: practice, check, trial,
  // questionnaire or debrief, by where the participant's trial number has come to.
  std::string stage_for_trial(int trial, bool check_passed) const;
  int practice_count() const;
  int trial_count() const;
  bool trial_done(const std::string& pid, int trial) const;
  std::string live_room(const std::string& pid) const;  // "" when it has none that still runs
  StudyAnswer start_trial(session::StudyParticipant p);
  StudyAnswer check(session::StudyParticipant p, const nlohmann::json& body);
  StudyAnswer questionnaire(session::StudyParticipant p, const nlohmann::json& body);
  nlohmann::json progress_json(const session::StudyParticipant& p) const;
  void set_stage(session::StudyParticipant& p, const std::string& stage, int trial);
  void event(const std::string& pid, const std::string& kind, const nlohmann::json& detail);

  session::StudyPlan plan_;
  ServerState& state_;
  session::StudyLog log_;
  mutable std::mutex mutex_;                  // one participant's request at a time
  std::map<std::string, std::string> rooms_;  // participant -> the room of their current trial
};

}  // namespace cdp::server
