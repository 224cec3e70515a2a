#include "cdp/session/study_log.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cdp/world/grid.hpp"
#include "csv_text.hpp"

namespace cdp::session {

namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

constexpr int kBusyTimeoutMs = 5000;  // as SessionLog's: the server's group commits are short

[[noreturn]] void fail(sqlite3* db, const fs::path& file, const std::string& what) {
  throw std::runtime_error(file.string() + ": " + what + ": " + sqlite3_errmsg(db));
}

struct Finalize {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Statement = std::unique_ptr<sqlite3_stmt, Finalize>;

// A statement with its parameters bound in turn, and its rows read column by column.
class Query {
 public:
  Query(sqlite3* db, const fs::path& file, const std::string& sql, std::string what)
      : db_(db), file_(file), what_(std::move(what)) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) fail(db, file, what_);
    s_.reset(s);
  }
  Query& text(const std::string& v) {
    check(
        sqlite3_bind_text64(s_.get(), ++bound_, v.data(), v.size(), SQLITE_TRANSIENT, SQLITE_UTF8));
    return *this;
  }
  Query& integer(std::int64_t v) {
    check(sqlite3_bind_int64(s_.get(), ++bound_, v));
    return *this;
  }
  bool next() {
    col_ = 0;
    const int rc = sqlite3_step(s_.get());
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) fail(db_, file_, what_);
    return false;
  }
  void run() {
    while (next()) {
    }
  }
  bool null() const { return sqlite3_column_type(s_.get(), col_) == SQLITE_NULL; }
  std::string col_text() {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(s_.get(), col_));
    const auto n = static_cast<std::size_t>(sqlite3_column_bytes(s_.get(), col_++));
    return p ? std::string(p, n) : std::string();
  }
  std::optional<std::string> col_optional_text() {
    if (null()) return ++col_, std::nullopt;
    return col_text();
  }
  std::int64_t col_int() { return sqlite3_column_int64(s_.get(), col_++); }
  double col_real() { return sqlite3_column_double(s_.get(), col_++); }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) fail(db_, file_, what_);
  }
  sqlite3* db_;
  const fs::path& file_;
  std::string what_;
  Statement s_;
  int bound_ = 0;
  int col_ = 0;
};

std::vector<std::string> string_list(const std::string& json_text) {
  const auto j = nlohmann::json::parse(json_text, nullptr, false);
  std::vector<std::string> out;
  if (j.is_array())
    for (const auto& v : j)
      if (v.is_string()) out.push_back(v.get<std::string>());
  return out;
}

StudyParticipant read_participant(Query& q) {
  StudyParticipant p;
  p.participant = q.col_text();
  p.number = static_cast<int>(q.col_int());
  p.condition_order = string_list(q.col_text());
  p.stage = q.col_text();
  p.trial = static_cast<int>(q.col_int());
  p.created_at = q.col_text();
  p.updated_at = q.col_text();
  return p;
}
constexpr const char* kParticipantColumns =
    "participant, number, condition_order, stage, trial, created_at, updated_at";

// Rows written as CSV (RFC 4180: a header, CRLF, text quoted when it holds a comma, a quote or a
// line break; booleans true/false; null empty) or JSON Lines, from one ordered object per row.
class TableWriter {
 public:
  TableWriter(std::ostream& out, const std::string& format, const fs::path& file)
      : out_(out), csv_(format == "csv"), file_(file) {
    if (format != "csv" && format != "jsonl")
      throw std::invalid_argument("unknown format '" + format +
                                  "' (the formats are csv and jsonl)");
  }
  // CSV needs its columns before the first row: the caller names them (the belief's vary).
  void header(const std::vector<std::string>& columns) {
    columns_ = columns;
    if (!csv_) return;
    std::string line;
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (i) line += ',';
      detail::append_csv_text(line, columns[i]);
    }
    write(line + "\r\n");
  }
  void row(const ojson& r) {
    if (!csv_) return write(r.dump() + "\n");
    std::string line;
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      if (i) line += ',';
      const auto it = r.find(columns_[i]);
      if (it == r.end() || it->is_null()) continue;
      if (it->is_string())
        detail::append_csv_text(line, it->get<std::string>());
      else
        line += it->dump();
    }
    write(line + "\r\n");
  }

 private:
  void write(const std::string& s) {
    out_ << s;
    if (!out_) throw std::runtime_error(file_.string() + ": the export could not be written");
  }
  std::ostream& out_;
  bool csv_;
  const fs::path& file_;
  std::vector<std::string> columns_;
};

// The attempt that counts for a trial: the first that ended caught or escaped, else the latest.
const TrialSession* counted(const std::vector<TrialSession>& attempts) {
  for (const auto& a : attempts)
    if (a.outcome == "caught" || a.outcome == "escaped") return &a;
  return attempts.empty() ? nullptr : &attempts.back();
}

std::string heading_letters(std::int64_t h) {
  if (h < 0 || h >= kHeadingCount) return "?";
  return std::string(heading_name(static_cast<Heading>(h)));
}

}  // namespace

StudyLog::StudyLog(const fs::path& file) : file_(file) {
  if (sqlite3_open_v2(file.string().c_str(), &db_, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw std::runtime_error(file.string() + ": cannot open the session log for the study: " + msg);
  }
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
  try {
    exec("PRAGMA foreign_keys = ON", "cannot turn on foreign keys");
    Query q(db_, file_, "SELECT count(*) FROM sqlite_master WHERE name = 'study_participants'",
            "cannot read the schema");
    if (!q.next() || q.col_int() != 1)
      throw std::runtime_error(file.string() +
                               ": the session log has no study tables; open it "
                               "with this version's cdp-server first");
  } catch (...) {
    sqlite3_close(db_);
    throw;
  }
}

StudyLog::~StudyLog() { sqlite3_close(db_); }

void StudyLog::exec(const char* sql, const std::string& what) const {
  if (sqlite3_exec(db_, sql, nullptr, nullptr, nullptr) != SQLITE_OK) fail(db_, file_, what);
}

std::optional<StudyParticipant> StudyLog::participant(const std::string& study,
                                                      const std::string& participant) const {
  std::lock_guard lock(mutex_);
  Query q(db_, file_,
          std::string("SELECT ") + kParticipantColumns +
              " FROM study_participants WHERE study = ? AND participant = ?",
          "cannot read a participant");
  q.text(study).text(participant);
  if (!q.next()) return std::nullopt;
  return read_participant(q);
}

std::vector<StudyParticipant> StudyLog::participants(const std::string& study) const {
  std::lock_guard lock(mutex_);
  Query q(db_, file_,
          std::string("SELECT ") + kParticipantColumns +
              " FROM study_participants WHERE study = ? ORDER BY number",
          "cannot read the participants");
  q.text(study);
  std::vector<StudyParticipant> out;
  while (q.next()) out.push_back(read_participant(q));
  return out;
}

std::vector<std::string> StudyLog::studies() const {
  std::lock_guard lock(mutex_);
  Query q(db_, file_, "SELECT DISTINCT study FROM study_participants ORDER BY study",
          "cannot read the studies");
  std::vector<std::string> out;
  while (q.next()) out.push_back(q.col_text());
  return out;
}

std::vector<StudyTrial> StudyLog::trials(const std::string& study,
                                         const std::string& participant) const {
  std::lock_guard lock(mutex_);
  Query q(db_, file_,
          "SELECT trial, practice, condition, method, map, strategy, seed, room_request, "
          "strategies FROM study_trials WHERE study = ? AND participant = ? ORDER BY trial",
          "cannot read the trials");
  q.text(study).text(participant);
  std::vector<StudyTrial> out;
  while (q.next()) {
    StudyTrial t;
    t.trial = static_cast<int>(q.col_int());
    t.practice = q.col_int() != 0;
    t.condition = q.col_text();
    t.method = q.col_text();
    t.map = q.col_text();
    t.strategy = q.col_text();
    t.seed = std::stoull(q.col_text());
    t.room_request = q.col_text();
    t.strategies = string_list(q.col_text());
    out.push_back(std::move(t));
  }
  return out;
}

StudyParticipant StudyLog::register_participant(const std::string& study,
                                                const std::string& participant,
                                                const std::string& stage, const std::string& now,
                                                const Assign& assign) {
  {
    std::lock_guard lock(mutex_);
    exec("BEGIN IMMEDIATE", "cannot register a participant");
    try {
      Query seen(db_, file_, "SELECT 1 FROM study_participants WHERE study = ? AND participant = ?",
                 "cannot read a participant");
      seen.text(study).text(participant);
      if (!seen.next()) {
        Query earlier_q(db_, file_,
                        "SELECT condition_order FROM study_participants WHERE study = ? "
                        "ORDER BY number",
                        "cannot read the earlier assignments");
        earlier_q.text(study);
        std::vector<std::vector<std::string>> earlier;
        while (earlier_q.next()) earlier.push_back(string_list(earlier_q.col_text()));
        const int number = static_cast<int>(earlier.size());
        const auto [order, trials] = assign(number, earlier);
        Query add(db_, file_,
                  "INSERT INTO study_participants (study, participant, number, condition_order, "
                  "stage, trial, created_at, updated_at) VALUES (?, ?, ?, ?, ?, 0, ?, ?)",
                  "cannot register a participant");
        add.text(study).text(participant).integer(number).text(nlohmann::json(order).dump());
        add.text(stage).text(now).text(now).run();
        for (const auto& t : trials) {
          Query row(db_, file_,
                    "INSERT INTO study_trials (study, participant, trial, practice, condition, "
                    "method, map, strategy, seed, room_request, strategies) VALUES (?, ?, ?, ?, "
                    "?, ?, ?, ?, ?, ?, ?)",
                    "cannot store a participant's trials");
          row.text(study).text(participant).integer(t.trial).integer(t.practice ? 1 : 0);
          row.text(t.condition).text(t.method).text(t.map).text(t.strategy);
          row.text(std::to_string(t.seed)).text(t.room_request);
          row.text(nlohmann::json(t.strategies).dump()).run();
        }
      }
      exec("COMMIT", "cannot register a participant");
    } catch (...) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }
  return *this->participant(study, participant);
}

void StudyLog::set_progress(const std::string& study, const std::string& participant,
                            const std::string& stage, int trial, const std::string& now) {
  std::lock_guard lock(mutex_);
  Query q(db_, file_,
          "UPDATE study_participants SET stage = ?, trial = ?, updated_at = ? WHERE study = ? AND "
          "participant = ?",
          "cannot store a participant's progress");
  q.text(stage).integer(trial).text(now).text(study).text(participant).run();
}

void StudyLog::add_response(const std::string& study, const std::string& participant,
                            const std::string& kind, const std::string& item,
                            const std::string& value, const std::string& now) {
  std::lock_guard lock(mutex_);
  Query q(db_, file_,
          "INSERT INTO study_responses (study, participant, kind, item, value, answered_at) "
          "VALUES (?, ?, ?, ?, ?, ?)",
          "cannot store an answer");
  q.text(study).text(participant).text(kind).text(item).text(value).text(now).run();
}

int StudyLog::responses(const std::string& study, const std::string& participant,
                        const std::string& kind) const {
  std::lock_guard lock(mutex_);
  Query q(db_, file_,
          "SELECT count(*) FROM study_responses WHERE study = ? AND participant = ? AND kind = ?",
          "cannot read a participant's answers");
  q.text(study).text(participant).text(kind);
  return q.next() ? static_cast<int>(q.col_int()) : 0;
}

void StudyLog::add_event(const std::string& study, const std::string& participant,
                         const std::string& kind, const std::string& detail,
                         const std::string& now) {
  std::lock_guard lock(mutex_);
  Query q(db_, file_,
          "INSERT INTO study_events (study, participant, at, kind, detail) VALUES (?, ?, ?, ?, ?)",
          "cannot store an event");
  q.text(study).text(participant).text(now).text(kind).text(detail).run();
}

std::vector<TrialSession> StudyLog::trial_sessions(const std::string& study,
                                                   const std::string& participant,
                                                   int trial) const {
  std::lock_guard lock(mutex_);
  Query q(db_, file_,
          "SELECT id, outcome, steps, started_at, ended_at FROM sessions WHERE study = ? AND "
          "participant = ? AND trial = ? ORDER BY id",
          "cannot read a trial's sessions");
  q.text(study).text(participant).integer(trial);
  std::vector<TrialSession> out;
  while (q.next()) {
    TrialSession s;
    s.id = q.col_int();
    s.outcome = q.col_optional_text();
    s.steps = static_cast<int>(q.col_int());
    s.started_at = q.col_text();
    s.ended_at = q.col_optional_text();
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<TrialResult> StudyLog::trial_results(const std::string& study) const {
  std::vector<TrialResult> out;
  for (const auto& p : participants(study)) {
    for (const auto& t : trials(study, p.participant)) {
      TrialResult r;
      r.participant = p;
      r.trial = t;
      const auto request = nlohmann::json::parse(t.room_request, nullptr, false);
      r.step_limit = request.is_object() ? request.value("step_limit", 0) : 0;
      const auto attempts = trial_sessions(study, p.participant, t.trial);
      r.attempts = static_cast<int>(attempts.size());
      if (const TrialSession* s = counted(attempts)) r.counted = *s;
      out.push_back(std::move(r));
    }
  }
  return out;
}

void StudyLog::export_trials(std::ostream& out, const std::string& study,
                             const std::string& format) const {
  TableWriter table(out, format, file_);
  table.header({"study", "participant", "participant_number", "trial", "practice", "condition",
                "method", "map", "strategy", "seed", "step_limit", "attempts", "session_id",
                "outcome", "caught", "steps", "started_at", "ended_at"});
  for (const auto& res : trial_results(study)) {
    const auto& t = res.trial;
    const auto& s = res.counted;
    ojson r;
    r["study"] = study;
    r["participant"] = res.participant.participant;
    r["participant_number"] = res.participant.number;
    r["trial"] = t.trial;
    r["practice"] = t.practice;
    r["condition"] = t.condition;
    r["method"] = t.method;
    r["map"] = t.map;
    r["strategy"] = t.strategy;
    r["seed"] = t.seed;
    r["step_limit"] = res.step_limit;
    r["attempts"] = res.attempts;
    r["session_id"] = s ? ojson(s->id) : ojson(nullptr);
    r["outcome"] = s && s->outcome ? ojson(*s->outcome) : ojson(nullptr);
    r["caught"] = s && s->outcome ? ojson(*s->outcome == "caught") : ojson(nullptr);
    r["steps"] = s ? ojson(s->steps) : ojson(nullptr);
    r["started_at"] = s ? ojson(s->started_at) : ojson(nullptr);
    r["ended_at"] = s && s->ended_at ? ojson(*s->ended_at) : ojson(nullptr);
    table.row(r);
  }
}

void StudyLog::export_answers(std::ostream& out, const std::string& study,
                              const std::string& format) const {
  TableWriter table(out, format, file_);
  table.header(
      {"study", "participant", "participant_number", "kind", "item", "value", "answered_at"});
  std::lock_guard lock(mutex_);
  Query q(db_, file_,
          "SELECT r.participant, p.number, r.kind, r.item, r.value, r.answered_at FROM "
          "study_responses r JOIN study_participants p ON p.study = r.study AND p.participant = "
          "r.participant WHERE r.study = ? ORDER BY p.number, r.id",
          "cannot read the answers to export");
  q.text(study);
  while (q.next()) {
    ojson r;
    r["study"] = study;
    r["participant"] = q.col_text();
    r["participant_number"] = q.col_int();
    r["kind"] = q.col_text();
    r["item"] = q.col_text();
    r["value"] = q.col_text();
    r["answered_at"] = q.col_text();
    table.row(r);
  }
}

void StudyLog::export_events(std::ostream& out, const std::string& study,
                             const std::string& format) const {
  TableWriter table(out, format, file_);
  table.header({"study", "participant", "participant_number", "trial", "practice", "condition",
                "session_id", "at", "kind", "step", "detail"});
  for (const auto& p : participants(study)) {
    for (const auto& t : trials(study, p.participant)) {
      for (const auto& s : trial_sessions(study, p.participant, t.trial)) {
        std::lock_guard lock(mutex_);
        Query q(db_, file_,
                "SELECT at, kind, step, detail FROM events WHERE session_id = ? ORDER BY id",
                "cannot read the events to export");
        q.integer(s.id);
        while (q.next()) {
          ojson r;
          r["study"] = study;
          r["participant"] = p.participant;
          r["participant_number"] = p.number;
          r["trial"] = t.trial;
          r["practice"] = t.practice;
          r["condition"] = t.condition;
          r["session_id"] = s.id;
          r["at"] = q.col_text();
          r["kind"] = q.col_text();
          r["step"] = q.col_int();
          r["detail"] = q.col_text();  // a JSON object, as text in both formats
          table.row(r);
        }
      }
    }
  }
}

void StudyLog::export_steps(std::ostream& out, const std::string& study,
                            const std::string& format) const {
  TableWriter table(out, format, file_);
  struct Counted {
    StudyParticipant p;
    StudyTrial t;
    std::int64_t session;
  };
  std::vector<Counted> rows;
  std::vector<std::string> strategies;  // every strategy name, in order of first appearance
  for (const auto& p : participants(study)) {
    for (const auto& t : trials(study, p.participant)) {
      const auto attempts = trial_sessions(study, p.participant, t.trial);
      if (const TrialSession* s = counted(attempts)) rows.push_back({p, t, s->id});
      for (const auto& name : t.strategies)
        if (std::find(strategies.begin(), strategies.end(), name) == strategies.end())
          strategies.push_back(name);
    }
  }
  std::vector<std::string> columns{"study",
                                   "participant",
                                   "participant_number",
                                   "trial",
                                   "practice",
                                   "condition",
                                   "method",
                                   "map",
                                   "strategy",
                                   "session_id",
                                   "step",
                                   "hider_row",
                                   "hider_col",
                                   "hider_heading",
                                   "seeker_row",
                                   "seeker_col",
                                   "seeker_heading",
                                   "hider_sees_seeker",
                                   "seeker_sees_hider",
                                   "hider_action",
                                   "seeker_action",
                                   "hider_input",
                                   "input_received_at",
                                   "planning_ms",
                                   "seeker_mode",
                                   "state_sent_at",
                                   "input_shown_ms",
                                   "input_pressed_ms"};
  for (const auto& s : strategies) columns.push_back("belief_" + s);
  table.header(columns);
  std::lock_guard lock(mutex_);
  for (const auto& c : rows) {
    // The step's timings from the session's events: when the state after it was first sent, and
    // the client's clock when it drew the state before it and when the key was pressed.
    std::map<std::int64_t, std::string> sent;
    std::map<std::int64_t, std::pair<ojson, ojson>> input;
    Query e(db_, file_,
            "SELECT kind, step, at, detail FROM events WHERE session_id = ? AND kind IN ('sent', "
            "'input') ORDER BY id",
            "cannot read the events to export");
    e.integer(c.session);
    while (e.next()) {
      const std::string kind = e.col_text();
      const std::int64_t step = e.col_int();
      const std::string at = e.col_text();
      const auto detail = nlohmann::json::parse(e.col_text(), nullptr, false);
      if (kind == "sent") sent.emplace(step, at);  // the first: a pause sends it again
      if (kind == "input" && detail.is_object())
        input[step + 1] = {
            detail.contains("shown_ms") ? ojson(detail["shown_ms"]) : ojson(nullptr),
            detail.contains("pressed_ms") ? ojson(detail["pressed_ms"]) : ojson(nullptr)};
    }
    Query q(db_, file_,
            "SELECT step, hider_row, hider_col, hider_heading, seeker_row, seeker_col, "
            "seeker_heading, hider_sees_seeker, seeker_sees_hider, hider_action, seeker_action, "
            "hider_input, input_received_at, planning_ms, seeker_mode, belief FROM steps WHERE "
            "session_id = ? ORDER BY step",
            "cannot read the steps to export");
    q.integer(c.session);
    while (q.next()) {
      ojson r;
      r["study"] = study;
      r["participant"] = c.p.participant;
      r["participant_number"] = c.p.number;
      r["trial"] = c.t.trial;
      r["practice"] = c.t.practice;
      r["condition"] = c.t.condition;
      r["method"] = c.t.method;
      r["map"] = c.t.map;
      r["strategy"] = c.t.strategy;
      r["session_id"] = c.session;
      r["step"] = q.col_int();
      r["hider_row"] = q.col_int();
      r["hider_col"] = q.col_int();
      r["hider_heading"] = heading_letters(q.col_int());
      r["seeker_row"] = q.col_int();
      r["seeker_col"] = q.col_int();
      r["seeker_heading"] = heading_letters(q.col_int());
      r["hider_sees_seeker"] = q.col_int() != 0;
      r["seeker_sees_hider"] = q.col_int() != 0;
      r["hider_action"] = q.col_text();
      r["seeker_action"] = q.col_text();
      r["hider_input"] = q.col_text();
      r["input_received_at"] = q.col_text();
      r["planning_ms"] = q.col_real();
      r["seeker_mode"] = q.col_text();
      const std::int64_t step = r["step"].get<std::int64_t>();
      r["state_sent_at"] = sent.contains(step) ? ojson(sent[step]) : ojson(nullptr);
      r["input_shown_ms"] = input.contains(step) ? input[step].first : ojson(nullptr);
      r["input_pressed_ms"] = input.contains(step) ? input[step].second : ojson(nullptr);
      const auto belief = nlohmann::json::parse(q.col_text(), nullptr, false);
      for (std::size_t k = 0; k < c.t.strategies.size(); ++k)
        if (belief.is_array() && k < belief.size())
          r["belief_" + c.t.strategies[k]] = belief[k].get<double>();
      table.row(r);
    }
  }
}

}  // namespace cdp::session
