#include "cdp/session/session_log.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "cdp/inference/belief.hpp"
#include "cdp/planning/seeker_controller.hpp"
#include "csv_text.hpp"

namespace cdp::session {

namespace {

namespace fs = std::filesystem;

// PRAGMA user_version of the schema below. A later version of this file raises it and migrates
// older files in open_schema(); a file from a later version is refused rather than misread.
//   1  the first schema
//   2  the outcome 'interrupted' (a session a crashed server left open, closed at the next start)
//   3  the sessions' study and trial, their events, and the study tables (kStudyTables)
constexpr int kSchemaVersion = 3;
// PRAGMA application_id ("CDPL"): tells a session log from any other SQLite file.
constexpr int kApplicationId = 0x4344504C;
// Another process holding the file (an export, the sqlite3 shell, a checkpoint) makes a call wait
// this long before it fails, instead of failing at once with "database is locked".
constexpr int kBusyTimeoutMs = 5000;

// Plain columns, so that the file reads in the sqlite3 shell and in any SQLite binding as is.
// seed is decimal TEXT: a uint64 above 2^63 does not fit SQLite's signed 64-bit INTEGER, and
// reinterpreting the bits would show a negative number to anyone who reads the file directly.
// The two flags are 0/1. belief is a JSON array of numbers (one per strategy of the policy bank,
// whose size varies with the map), written with the shortest text that reads back to the same
// double. ended_at and outcome are NULL until the session ends. The trigger keeps steps from being
// added to a session that has ended, so that the outcome and step count stay true.
// The sessions table is written under a given name: the migration from version 1 builds the new
// table beside the old one before it takes the old one's place.
std::string sessions_table(std::string_view name) {
  return "CREATE TABLE " + std::string(name) + R"sql( (
  id             INTEGER PRIMARY KEY AUTOINCREMENT,
  room           TEXT    NOT NULL,
  map            TEXT    NOT NULL,
  method         TEXT    NOT NULL,
  hider_kind     TEXT    NOT NULL,
  strategy_asked TEXT    NOT NULL,
  participant    TEXT    NOT NULL,
  seed           TEXT    NOT NULL CHECK (seed <> '' AND seed NOT GLOB '*[^0-9]*'),
  step_limit     INTEGER NOT NULL,
  step_period_ms INTEGER NOT NULL,
  config_json    TEXT    NOT NULL,
  started_at     TEXT    NOT NULL,
  ended_at       TEXT,
  outcome        TEXT    CHECK (outcome IN ('caught', 'escaped', 'abandoned', 'interrupted')),
  steps          INTEGER NOT NULL DEFAULT 0,
  study          TEXT    NOT NULL DEFAULT '',
  trial          INTEGER
);
)sql";
}
// Version 2 to 3: the two study columns, added in place (their defaults fill the old rows).
constexpr const char* kMigrate2To3 = R"sql(
ALTER TABLE sessions ADD COLUMN study TEXT NOT NULL DEFAULT '';
ALTER TABLE sessions ADD COLUMN trial INTEGER;
)sql";
// What happened in a session besides its steps (version 3): the hider joined, left, came back; the
// inspector paused; each input with the client's timings; when each step's state was sent. One
// row each, in the order they happened; detail is a JSON object (docs/study.md lists the kinds).
constexpr const char* kEventsTable = R"sql(
CREATE TABLE events (
  id         INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions (id),
  at         TEXT    NOT NULL,
  kind       TEXT    NOT NULL,
  step       INTEGER NOT NULL,
  detail     TEXT    NOT NULL
);
CREATE INDEX events_by_session ON events (session_id, id);
)sql";
// The human-subject studies (docs/study.md), written by StudyLog. A participant's trials are
// stored as assigned, at their first visit, so that the data say what each was meant to play
// even for trials never reached; the sessions played for a trial carry its study and number.
// Answers and events are kept in the order they came, value and detail as JSON text.
constexpr const char* kStudyTables = R"sql(
CREATE TABLE study_participants (
  study           TEXT    NOT NULL,
  participant     TEXT    NOT NULL,
  number          INTEGER NOT NULL,
  condition_order TEXT    NOT NULL,
  stage           TEXT    NOT NULL,
  trial           INTEGER NOT NULL DEFAULT 0,
  created_at      TEXT    NOT NULL,
  updated_at      TEXT    NOT NULL,
  PRIMARY KEY (study, participant),
  UNIQUE (study, number)
);
CREATE TABLE study_trials (
  study        TEXT    NOT NULL,
  participant  TEXT    NOT NULL,
  trial        INTEGER NOT NULL,
  practice     INTEGER NOT NULL CHECK (practice IN (0, 1)),
  condition    TEXT    NOT NULL,
  method       TEXT    NOT NULL,
  map          TEXT    NOT NULL,
  strategy     TEXT    NOT NULL,
  seed         TEXT    NOT NULL,
  room_request TEXT    NOT NULL,
  strategies   TEXT    NOT NULL,
  PRIMARY KEY (study, participant, trial),
  FOREIGN KEY (study, participant) REFERENCES study_participants (study, participant)
);
CREATE TABLE study_responses (
  id          INTEGER PRIMARY KEY AUTOINCREMENT,
  study       TEXT NOT NULL,
  participant TEXT NOT NULL,
  kind        TEXT NOT NULL CHECK (kind IN ('consent', 'check', 'questionnaire')),
  item        TEXT NOT NULL,
  value       TEXT NOT NULL,
  answered_at TEXT NOT NULL,
  FOREIGN KEY (study, participant) REFERENCES study_participants (study, participant)
);
CREATE TABLE study_events (
  id          INTEGER PRIMARY KEY AUTOINCREMENT,
  study       TEXT NOT NULL,
  participant TEXT NOT NULL,
  at          TEXT NOT NULL,
  kind        TEXT NOT NULL,
  detail      TEXT NOT NULL,
  FOREIGN KEY (study, participant) REFERENCES study_participants (study, participant)
);
CREATE INDEX sessions_by_trial ON sessions (study, participant, trial);
)sql";
constexpr const char* kStepsTable = R"sql(
CREATE TABLE steps (
  session_id        INTEGER NOT NULL REFERENCES sessions (id),
  step              INTEGER NOT NULL,
  hider_row         INTEGER NOT NULL,
  hider_col         INTEGER NOT NULL,
  hider_heading     INTEGER NOT NULL,
  seeker_row        INTEGER NOT NULL,
  seeker_col        INTEGER NOT NULL,
  seeker_heading    INTEGER NOT NULL,
  hider_sees_seeker INTEGER NOT NULL CHECK (hider_sees_seeker IN (0, 1)),
  seeker_sees_hider INTEGER NOT NULL CHECK (seeker_sees_hider IN (0, 1)),
  hider_action      TEXT    NOT NULL,
  seeker_action     TEXT    NOT NULL,
  hider_input       TEXT    NOT NULL,
  input_received_at TEXT    NOT NULL,
  belief            TEXT    NOT NULL,
  planning_ms       REAL    NOT NULL,
  seeker_mode       TEXT    NOT NULL,
  PRIMARY KEY (session_id, step)
);
)sql";
constexpr const char* kTrigger = R"sql(
CREATE TRIGGER steps_only_while_running BEFORE INSERT ON steps
  WHEN (SELECT ended_at FROM sessions WHERE id = NEW.session_id) IS NOT NULL
BEGIN
  SELECT RAISE(ABORT, 'the session has ended');
END;
)sql";

// Version 1 to 2: the outcome's CHECK takes 'interrupted'. SQLite cannot change a CHECK in
// place, so the sessions table is rebuilt as SQLite documents it (ALTER TABLE, "Making Other
// Kinds Of Table Schema Changes"): the new table beside the old, every row copied with its id,
// the old dropped, the new renamed. The trigger names the sessions table in its body, so it goes
// first and comes back last (a rename checks every trigger against the tables there are). The
// steps are not touched. AUTOINCREMENT's high-water mark is carried over, so that no id is ever
// handed out twice. Runs inside open_schema()'s transaction with foreign keys off (dropping the
// referenced table would otherwise delete through the steps' reference); the caller checks the
// references before it commits.
constexpr const char* kMigrate1To2 = R"sql(
DROP TRIGGER steps_only_while_running;
INSERT INTO sessions_v2 (id, room, map, method, hider_kind, strategy_asked, participant, seed,
                         step_limit, step_period_ms, config_json, started_at, ended_at, outcome,
                         steps)
  SELECT id, room, map, method, hider_kind, strategy_asked, participant, seed, step_limit,
         step_period_ms, config_json, started_at, ended_at, outcome, steps
  FROM sessions ORDER BY id;
CREATE TEMP TABLE sequence_v1 AS SELECT seq FROM sqlite_sequence WHERE name = 'sessions';
DROP TABLE sessions;
ALTER TABLE sessions_v2 RENAME TO sessions;
INSERT INTO temp.sequence_v1 SELECT seq FROM sqlite_sequence WHERE name = 'sessions';
DELETE FROM sqlite_sequence WHERE name = 'sessions';
INSERT INTO sqlite_sequence (name, seq)
  SELECT 'sessions', max(seq) FROM temp.sequence_v1 HAVING count(*) > 0;
DROP TABLE temp.sequence_v1;
)sql";

// The columns as SessionLog reads them, in the order read_session() and read_step() take them.
constexpr const char* kSessionColumns =
    "s.id, s.room, s.map, s.method, s.hider_kind, s.strategy_asked, s.participant, s.seed, "
    "s.step_limit, "
    "s.step_period_ms, s.config_json, s.started_at, s.ended_at, s.outcome, s.steps, s.study, "
    "s.trial";
constexpr const char* kStepColumns =
    "t.step, t.hider_row, t.hider_col, t.hider_heading, t.seeker_row, t.seeker_col, "
    "t.seeker_heading, "
    "t.hider_sees_seeker, t.seeker_sees_hider, t.hider_action, t.seeker_action, t.hider_input, "
    "t.input_received_at, t.belief, t.planning_ms, t.seeker_mode";

// The export's columns: the session's, then the step's, then belief_0..belief_{n-1}.
constexpr std::array<const char*, 15> kSessionHeader{
    "session_id",     "room",        "map",      "method",     "hider_kind",
    "strategy_asked", "participant", "seed",     "step_limit", "step_period_ms",
    "config_json",    "started_at",  "ended_at", "outcome",    "steps"};
constexpr std::array<const char*, 15> kStepHeader{
    "step",          "hider_row",      "hider_col",         "hider_heading",     "seeker_row",
    "seeker_col",    "seeker_heading", "hider_sees_seeker", "seeker_sees_hider", "hider_action",
    "seeker_action", "hider_input",    "input_received_at", "planning_ms",       "seeker_mode"};

// The outcomes a room ends a session with (end_session). The log's fourth, 'interrupted', is
// only ever written by close_interrupted(): a room that is running has not been interrupted.
const std::array<std::string_view, 3> kOutcomes{"caught", "escaped", "abandoned"};

std::string session_text(std::int64_t session) { return "session " + std::to_string(session); }
std::string step_text(std::int64_t session, int step) {
  return "step " + std::to_string(step) + " of " + session_text(session);
}

[[noreturn]] void fail(sqlite3* db, const fs::path& file, const std::string& what) {
  throw std::runtime_error(file.string() + ": " + what + ": " +
                           (db ? sqlite3_errmsg(db) : "out of memory"));
}

void exec(sqlite3* db, const fs::path& file, const char* sql, const std::string& what) {
  if (sqlite3_exec(db, sql, nullptr, nullptr, nullptr) != SQLITE_OK) fail(db, file, what);
}

struct StatementDeleter {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Statement = std::unique_ptr<sqlite3_stmt, StatementDeleter>;

sqlite3_stmt* prepare_raw(sqlite3* db, const fs::path& file, const std::string& sql,
                          unsigned flags) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v3(db, sql.c_str(), -1, flags, &s, nullptr) != SQLITE_OK) {
    sqlite3_finalize(s);
    fail(db, file, "cannot prepare \"" + sql + "\"");
  }
  return s;
}
Statement prepare(sqlite3* db, const fs::path& file, const std::string& sql) {
  return Statement(prepare_raw(db, file, sql, 0));
}

// One step of a query: true with a row, false when done.
bool next_row(sqlite3_stmt* s, sqlite3* db, const fs::path& file, const std::string& what) {
  const int rc = sqlite3_step(s);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(db, file, what);
}

// A kept statement is reset and its parameters cleared however the call ends, so that the next
// call starts clean and no parameter points at a caller's string that is gone (SQLITE_STATIC).
class Use {
 public:
  explicit Use(sqlite3_stmt* s) : s_(s) {}
  ~Use() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  Use(const Use&) = delete;
  Use& operator=(const Use&) = delete;

 private:
  sqlite3_stmt* s_;
};

// Binds parameters 1, 2, ... in turn. Text is bound without a copy: the strings outlive the step.
class Binder {
 public:
  Binder(sqlite3_stmt* s, sqlite3* db, const fs::path& file, std::string what)
      : s_(s), db_(db), file_(file), what_(std::move(what)) {}
  Binder& text(const std::string& v) {
    return check(sqlite3_bind_text64(s_, ++index_, v.data(), v.size(), SQLITE_STATIC, SQLITE_UTF8));
  }
  Binder& integer(std::int64_t v) { return check(sqlite3_bind_int64(s_, ++index_, v)); }
  Binder& real(double v) { return check(sqlite3_bind_double(s_, ++index_, v)); }
  Binder& optional_integer(std::optional<int> v) {
    return v ? integer(*v) : check(sqlite3_bind_null(s_, ++index_));
  }

 private:
  Binder& check(int rc) {
    if (rc != SQLITE_OK) fail(db_, file_, what_);
    return *this;
  }
  sqlite3_stmt* s_;
  sqlite3* db_;
  const fs::path& file_;
  std::string what_;
  int index_ = 0;
};

// Reads columns 0, 1, ... of the current row in turn; a value that is not what this program
// writes (a file edited by hand, or damaged) is an error naming the file, never a silent default.
class Row {
 public:
  Row(sqlite3_stmt* s, const fs::path& file) : s_(s), file_(file) {}

  std::string text() {
    const int c = column(SQLITE_TEXT);
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(s_, c));
    return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(s_, c)))
             : std::string();
  }
  std::optional<std::string> optional_text() {
    if (sqlite3_column_type(s_, col_) == SQLITE_NULL) {
      ++col_;
      return std::nullopt;
    }
    return text();
  }
  std::int64_t int64() { return sqlite3_column_int64(s_, column(SQLITE_INTEGER)); }
  std::optional<int> optional_integer() {
    if (sqlite3_column_type(s_, col_) == SQLITE_NULL) {
      ++col_;
      return std::nullopt;
    }
    return integer();
  }
  int integer() {
    const std::int64_t v = int64();
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      bad(col_ - 1, "out of range");
    return static_cast<int>(v);
  }
  bool flag() {
    const std::int64_t v = int64();
    if (v != 0 && v != 1) bad(col_ - 1, "not 0 or 1");
    return v == 1;
  }
  double real() {
    // SQLite may store a REAL with an integral value as an integer; either reads as a double.
    const int c = col_++;
    const int type = sqlite3_column_type(s_, c);
    if (type != SQLITE_FLOAT && type != SQLITE_INTEGER) bad(c, "not a number");
    return sqlite3_column_double(s_, c);
  }
  std::uint64_t seed() {
    const std::string s = text();
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size())
      bad(col_ - 1, "'" + s + "' is not a uint64");
    return v;
  }
  std::vector<double> belief() {
    const std::string s = text();
    const auto j = nlohmann::json::parse(s, nullptr, /*allow_exceptions=*/false);
    if (!j.is_array()) bad(col_ - 1, "not a JSON array");
    std::vector<double> out;
    out.reserve(j.size());
    for (const auto& x : j) {
      if (!x.is_number()) bad(col_ - 1, "not a JSON array of numbers");
      out.push_back(x.get<double>());
    }
    return out;
  }

 private:
  int column(int type) {
    const int c = col_++;
    if (sqlite3_column_type(s_, c) != type) bad(c, "of the wrong type");
    return c;
  }
  [[noreturn]] void bad(int c, const std::string& problem) const {
    const char* name = sqlite3_column_name(s_, c);
    throw std::runtime_error(file_.string() + ": column " + (name ? name : "?") + " is " + problem);
  }
  sqlite3_stmt* s_;
  const fs::path& file_;
  int col_ = 0;
};

SessionLog::Session read_session(Row& r) {
  SessionLog::Session s;
  s.id = r.int64();
  s.info.room = r.text();
  s.info.map = r.text();
  s.info.method = r.text();
  s.info.hider_kind = r.text();
  s.info.strategy_asked = r.text();
  s.info.participant = r.text();
  s.info.seed = r.seed();
  s.info.step_limit = r.integer();
  s.info.step_period_ms = r.integer();
  s.info.config_json = r.text();
  s.info.started_at = r.text();
  s.ended_at = r.optional_text();
  s.outcome = r.optional_text();
  s.steps = r.integer();
  s.info.study = r.text();
  s.info.trial = r.optional_integer();
  return s;
}

StepRecord read_step(Row& r) {
  StepRecord t;
  t.step = r.integer();
  t.hider_row = r.integer();
  t.hider_col = r.integer();
  t.hider_heading = r.integer();
  t.seeker_row = r.integer();
  t.seeker_col = r.integer();
  t.seeker_heading = r.integer();
  t.hider_sees_seeker = r.flag();
  t.seeker_sees_hider = r.flag();
  t.hider_action = r.text();
  t.seeker_action = r.text();
  t.hider_input = r.text();
  t.input_received_at = r.text();
  t.belief = r.belief();
  t.planning_ms = r.real();
  t.seeker_mode = r.text();
  return t;
}

// The shortest text that reads back as the same double (std::to_chars), for the belief column and
// the CSV export: exact, and as short as the numbers allow. Only finite values reach it.
void append_double(std::string& out, double v) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), ec == std::errc() ? end : buf.data());
}

std::string belief_json(const std::vector<double>& belief) {
  std::string s = "[";
  for (std::size_t k = 0; k < belief.size(); ++k) {
    if (k) s += ',';
    append_double(s, belief[k]);
  }
  return s + "]";
}

using detail::append_csv_text;  // RFC 4180 (csv_text.hpp)

// A read transaction: the export's queries see one snapshot of the file, even while another
// connection (the server) commits steps.
class ReadTransaction {
 public:
  ReadTransaction(sqlite3* db, const fs::path& file) : db_(db) {
    exec(db, file, "BEGIN", "cannot begin a read");
  }
  ~ReadTransaction() { sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr); }
  ReadTransaction(const ReadTransaction&) = delete;
  ReadTransaction& operator=(const ReadTransaction&) = delete;

 private:
  sqlite3* db_;
};

void require_session(sqlite3* db, const fs::path& file, std::int64_t session) {
  const auto s = prepare(db, file, "SELECT 1 FROM sessions WHERE id = ?");
  Binder(s.get(), db, file, "looking up " + session_text(session)).integer(session);
  if (!next_row(s.get(), db, file, "looking up " + session_text(session))) {
    throw std::invalid_argument(session_text(session) + " does not exist in " + file.string());
  }
}

// The export's query: every step joined with its session, in session then step order.
Statement export_query(sqlite3* db, const fs::path& file, std::optional<std::int64_t> session) {
  std::string sql = std::string("SELECT ") + kSessionColumns + ", " + kStepColumns +
                    " FROM steps t JOIN sessions s ON s.id = t.session_id";
  if (session) sql += " WHERE t.session_id = ?";
  sql += " ORDER BY t.session_id, t.step";
  auto s = prepare(db, file, sql);
  if (session) Binder(s.get(), db, file, "exporting " + session_text(*session)).integer(*session);
  return s;
}

void write(std::ostream& out, const std::string& text, const fs::path& file) {
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) throw std::runtime_error(file.string() + ": the export could not be written");
}

}  // namespace

SessionLog::SessionLog(const std::filesystem::path& file) : file_(file) {
  const int rc = sqlite3_open_v2(file.string().c_str(), &db_,
                                 SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    close();
    throw std::runtime_error(file.string() + ": cannot open the session log: " + message);
  }
  try {
    // Constraint failures then say which constraint (the duplicate step, the unknown session).
    sqlite3_extended_result_codes(db_, 1);
    sqlite3_busy_timeout(db_, kBusyTimeoutMs);
    exec(db_, file_, "PRAGMA foreign_keys = ON", "cannot turn on foreign keys");
    // WAL: readers (an export during a study) never block the server's writes, nor it theirs, and
    // a commit appends to the log instead of rewriting pages in place.
    {
      const auto s = prepare(db_, file_, "PRAGMA journal_mode = WAL");
      std::string mode;
      if (next_row(s.get(), db_, file_, "cannot turn on WAL mode")) {
        Row r(s.get(), file_);
        mode = r.text();
      }
      if (mode != "wal") {
        throw std::runtime_error(
            file_.string() + ": cannot turn on WAL mode (the journal mode stays '" + mode + "')");
      }
    }
    // FULL, not WAL's usual NORMAL: with NORMAL a commit is not synced to disk, so a power cut or
    // an OS crash can lose the last committed steps, and the header promises that a step
    // append_step() returned for (and the server then broadcast) is on disk. The price is one
    // fsync per step, small against a step period of hundreds of milliseconds.
    exec(db_, file_, "PRAGMA synchronous = FULL", "cannot set synchronous = FULL");
    open_schema();

    insert_session_ = prepare_raw(
        db_, file_,
        "INSERT INTO sessions (room, map, method, hider_kind, strategy_asked, participant, "
        "seed, step_limit, step_period_ms, config_json, started_at, study, trial) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
        SQLITE_PREPARE_PERSISTENT);
    insert_step_ = prepare_raw(
        db_, file_,
        "INSERT INTO steps (session_id, step, hider_row, hider_col, hider_heading, seeker_row, "
        "seeker_col, seeker_heading, hider_sees_seeker, seeker_sees_hider, hider_action, "
        "seeker_action, hider_input, input_received_at, belief, planning_ms, seeker_mode) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
        SQLITE_PREPARE_PERSISTENT);
    insert_event_ = prepare_raw(db_, file_,
                                "INSERT INTO events (session_id, at, kind, step, detail) "
                                "VALUES (?, ?, ?, ?, ?)",
                                SQLITE_PREPARE_PERSISTENT);
    end_session_ = prepare_raw(db_, file_,
                               "UPDATE sessions SET ended_at = ?, outcome = ?, steps = ? "
                               "WHERE id = ? AND ended_at IS NULL",
                               SQLITE_PREPARE_PERSISTENT);
  } catch (...) {
    close();
    throw;
  }
}

SessionLog::~SessionLog() { close(); }

void SessionLog::close() noexcept {
  for (sqlite3_stmt** s : {&insert_session_, &insert_step_, &insert_event_, &end_session_}) {
    sqlite3_finalize(*s);
    *s = nullptr;
  }
  // With every statement finalized this closes; the last connection also checkpoints the WAL.
  sqlite3_close(db_);
  db_ = nullptr;
}

// Creates the schema in a new file, checks that an existing one is a session log this program can
// read, and is where a later schema version migrates older files (inside the same transaction).
void SessionLog::open_schema() {
  const auto pragma_int = [this](const char* sql) {
    const auto s = prepare(db_, file_, sql);
    if (!next_row(s.get(), db_, file_, std::string("cannot read ") + sql)) return 0;
    return sqlite3_column_int(s.get(), 0);
  };
  const auto check_existing = [&](int version) {
    if (pragma_int("PRAGMA application_id") != kApplicationId) {
      throw std::runtime_error(file_.string() +
                               ": an SQLite file, but not a session log (another application_id)");
    }
    if (version > kSchemaVersion) {
      throw std::runtime_error(file_.string() + ": the session log has schema version " +
                               std::to_string(version) + ", newer than this program's " +
                               std::to_string(kSchemaVersion) +
                               "; open it with a newer cdp-server");
    }
  };

  int version = pragma_int("PRAGMA user_version");
  if (version != 0) check_existing(version);
  if (version == kSchemaVersion) return;

  // Off for the migration's rebuild of the sessions table (kMigrate1To2): the pragma does nothing
  // inside a transaction, so it is set around it, and back on however the transaction ends.
  exec(db_, file_, "PRAGMA foreign_keys = OFF", "cannot turn off foreign keys to migrate");
  // IMMEDIATE: two servers opening a new file at once do not both create the schema, nor both
  // migrate an older one.
  exec(db_, file_, "BEGIN IMMEDIATE", "cannot begin creating the schema");
  try {
    version = pragma_int("PRAGMA user_version");
    if (version == 0) {
      if (pragma_int("SELECT count(*) FROM sqlite_master") != 0) {
        throw std::runtime_error(
            file_.string() +
            ": an SQLite file with tables, but not a session log (no schema version)");
      }
      exec(db_, file_,
           (sessions_table("sessions") + kStepsTable + kTrigger + kEventsTable + kStudyTables)
               .c_str(),
           "cannot create the schema");
      exec(db_, file_, ("PRAGMA application_id = " + std::to_string(kApplicationId)).c_str(),
           "cannot set the application id");
      exec(db_, file_, ("PRAGMA user_version = " + std::to_string(kSchemaVersion)).c_str(),
           "cannot set the schema version");
    } else {
      check_existing(version);
    }
    if (version != 0 && version < kSchemaVersion) {
      // Migrations from version v to v + 1, in turn.
      if (version == 1) {
        const std::string what = "cannot migrate the session log from schema version 1 to 2";
        exec(db_, file_, sessions_table("sessions_v2").c_str(), what);
        exec(db_, file_, kMigrate1To2, what);
        exec(db_, file_, kTrigger, what);
      }
      // (From version 1 the rebuilt table has the study columns already.)
      if (version == 2)
        exec(db_, file_, kMigrate2To3, "cannot migrate the session log from schema version 2 to 3");
      exec(db_, file_, (std::string(kEventsTable) + kStudyTables).c_str(),
           "cannot add the events and study tables to the session log");
      // With foreign keys off nothing checked the steps' references while the tables moved.
      const auto check = prepare(db_, file_, "PRAGMA foreign_key_check");
      if (next_row(check.get(), db_, file_, "cannot check the migrated session log")) {
        throw std::runtime_error(file_.string() + ": migrating from schema version " +
                                 std::to_string(version) +
                                 " would leave a step without its session; the file is unchanged");
      }
      exec(db_, file_, ("PRAGMA user_version = " + std::to_string(kSchemaVersion)).c_str(),
           "cannot set the schema version");
    }
    // (Another process may have made or migrated the schema meanwhile: then nothing was done.)
    exec(db_, file_, "COMMIT", "cannot commit the schema");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    sqlite3_exec(db_, "PRAGMA foreign_keys = ON", nullptr, nullptr, nullptr);
    throw;
  }
  exec(db_, file_, "PRAGMA foreign_keys = ON", "cannot turn on foreign keys");
}

std::int64_t SessionLog::begin_session(const SessionInfo& info) {
  std::lock_guard lock(mutex_);
  return begin_session_locked(info);
}

void SessionLog::append_step(std::int64_t session, const StepRecord& step) {
  std::lock_guard lock(mutex_);
  append_step_locked(session, step);  // autocommit: durable, with synchronous = FULL, on return
}

void SessionLog::end_session(std::int64_t session, const std::string& outcome, int steps,
                             const std::string& ended_at) {
  std::lock_guard lock(mutex_);
  end_session_locked(session, outcome, steps, ended_at);
}

std::int64_t SessionLog::begin_session_locked(const SessionInfo& info) {
  const std::string seed = std::to_string(info.seed);
  const std::string what = "cannot begin a session in room " + info.room;
  const Use use(insert_session_);
  Binder(insert_session_, db_, file_, what)
      .text(info.room)
      .text(info.map)
      .text(info.method)
      .text(info.hider_kind)
      .text(info.strategy_asked)
      .text(info.participant)
      .text(seed)
      .integer(info.step_limit)
      .integer(info.step_period_ms)
      .text(info.config_json)
      .text(info.started_at)
      .text(info.study)
      .optional_integer(info.trial);
  if (sqlite3_step(insert_session_) != SQLITE_DONE) fail(db_, file_, what);
  return sqlite3_last_insert_rowid(db_);
}

void SessionLog::append_step_locked(std::int64_t session, const StepRecord& step) {
  // NaN would be stored as NULL, infinity would not read back from the JSON: refused here, where
  // the message can say what was wrong.
  for (std::size_t k = 0; k < step.belief.size(); ++k) {
    if (!std::isfinite(step.belief[k])) {
      throw std::runtime_error(file_.string() + ": " + step_text(session, step.step) + ": belief[" +
                               std::to_string(k) + "] is not a finite number");
    }
  }
  if (!std::isfinite(step.planning_ms)) {
    throw std::runtime_error(file_.string() + ": " + step_text(session, step.step) +
                             ": planning_ms is not a finite number");
  }
  const std::string belief = belief_json(step.belief);
  const std::string what = "cannot append " + step_text(session, step.step);
  const Use use(insert_step_);
  Binder(insert_step_, db_, file_, what)
      .integer(session)
      .integer(step.step)
      .integer(step.hider_row)
      .integer(step.hider_col)
      .integer(step.hider_heading)
      .integer(step.seeker_row)
      .integer(step.seeker_col)
      .integer(step.seeker_heading)
      .integer(step.hider_sees_seeker ? 1 : 0)
      .integer(step.seeker_sees_hider ? 1 : 0)
      .text(step.hider_action)
      .text(step.seeker_action)
      .text(step.hider_input)
      .text(step.input_received_at)
      .text(belief)
      .real(step.planning_ms)
      .text(step.seeker_mode);
  if (sqlite3_step(insert_step_) == SQLITE_DONE) return;
  switch (sqlite3_extended_errcode(db_)) {
    case SQLITE_CONSTRAINT_PRIMARYKEY:
      throw std::runtime_error(file_.string() + ": " + what + ": the step is already in the log");
    case SQLITE_CONSTRAINT_FOREIGNKEY:
      throw std::runtime_error(file_.string() + ": " + what + ": " + session_text(session) +
                               " does not exist");
    default:
      fail(db_, file_, what);  // the trigger's "the session has ended" among them
  }
}

void SessionLog::end_session_locked(std::int64_t session, const std::string& outcome, int steps,
                                    const std::string& ended_at) {
  if (std::find(kOutcomes.begin(), kOutcomes.end(), outcome) == kOutcomes.end()) {
    throw std::invalid_argument("ending " + session_text(session) + ": outcome '" + outcome +
                                "' is not caught, escaped or abandoned");
  }
  if (steps < 0) {
    throw std::invalid_argument("ending " + session_text(session) + ": steps is " +
                                std::to_string(steps));
  }
  const std::string what = "cannot end " + session_text(session);
  {
    const Use use(end_session_);
    Binder(end_session_, db_, file_, what)
        .text(ended_at)
        .text(outcome)
        .integer(steps)
        .integer(session);
    if (sqlite3_step(end_session_) != SQLITE_DONE) fail(db_, file_, what);
    if (sqlite3_changes64(db_) == 1) return;
  }
  // Nothing updated: the session does not exist, or has ended already (its outcome stands).
  require_session(db_, file_, session);
  throw std::runtime_error(file_.string() + ": " + what + ": it has already ended");
}

// A batch's statements share one transaction. A statement that fails on a constraint (the
// duplicate step, the ended session) undoes only itself (SQLite's ON CONFLICT ABORT) and the
// batch goes on; an error that makes SQLite roll the whole transaction back (a full disk, an I/O
// error) breaks the batch: every later call and the commit throw, so that nothing is taken for
// committed that was not.
SessionLog::Batch::Batch(SessionLog& log) : log_(log), lock_(log.mutex_) {
  exec(log_.db_, log_.file_, "BEGIN IMMEDIATE", "cannot begin a batch of writes");
}

SessionLog::Batch::~Batch() {
  if (!sqlite3_get_autocommit(log_.db_))
    sqlite3_exec(log_.db_, "ROLLBACK", nullptr, nullptr, nullptr);
}

template <typename Write>
auto SessionLog::Batch::guarded(Write&& write) {
  if (sqlite3_get_autocommit(log_.db_)) {
    throw std::runtime_error(log_.file_.string() +
                             ": the batch's transaction was rolled back by an earlier error");
  }
  return write();
}

std::int64_t SessionLog::Batch::begin_session(const SessionInfo& info) {
  return guarded([&] { return log_.begin_session_locked(info); });
}

void SessionLog::Batch::append_step(std::int64_t session, const StepRecord& step) {
  guarded([&] { log_.append_step_locked(session, step); });
}

void SessionLog::Batch::end_session(std::int64_t session, const std::string& outcome, int steps,
                                    const std::string& ended_at) {
  guarded([&] { log_.end_session_locked(session, outcome, steps, ended_at); });
}

void SessionLog::Batch::commit() {
  guarded([&] { exec(log_.db_, log_.file_, "COMMIT", "cannot commit a batch of writes"); });
}

int SessionLog::close_interrupted() {
  // ended_at is a time the log itself holds, not the time of this call: the call may come hours
  // or days after the crash (whenever the server is next started), and "now" would make the
  // session look as if it had run all that while. The latest input time of its steps is the last
  // moment the log shows the session alive; a session whose steps hold no time (a simulated
  // hider, or no input yet) is dated by its start. Both are lower bounds of when it stopped,
  // never guesses past it. steps counts the rows as they are, so that the export and the replay
  // agree with the session's row.
  static constexpr const char* kClose = R"sql(
UPDATE sessions SET
  outcome = 'interrupted',
  steps = (SELECT coalesce(max(t.step), 0) FROM steps t WHERE t.session_id = sessions.id),
  ended_at = coalesce((SELECT t.input_received_at FROM steps t
                       WHERE t.session_id = sessions.id AND t.input_received_at <> ''
                       ORDER BY t.step DESC LIMIT 1),
                      started_at)
WHERE ended_at IS NULL
)sql";
  std::lock_guard lock(mutex_);
  // One statement, so one transaction: all the open sessions are closed, or none is.
  exec(db_, file_, kClose, "cannot close the sessions left open");
  return static_cast<int>(sqlite3_changes64(db_));
}

std::vector<SessionLog::Session> SessionLog::sessions() const {
  std::lock_guard lock(mutex_);
  const auto s = prepare(
      db_, file_, std::string("SELECT ") + kSessionColumns + " FROM sessions s ORDER BY s.id");
  std::vector<Session> out;
  while (next_row(s.get(), db_, file_, "cannot read the sessions")) {
    Row r(s.get(), file_);
    out.push_back(read_session(r));
  }
  return out;
}

void SessionLog::append_event(std::int64_t session, const SessionEvent& event) {
  std::lock_guard lock(mutex_);
  append_event_locked(session, event);
}

void SessionLog::Batch::append_event(std::int64_t session, const SessionEvent& event) {
  guarded([&] { log_.append_event_locked(session, event); });
}

void SessionLog::append_event_locked(std::int64_t session, const SessionEvent& event) {
  const auto detail = nlohmann::json::parse(event.detail, nullptr, false);
  if (!detail.is_object())
    throw std::runtime_error(file_.string() + ": " + session_text(session) + ": the " + event.kind +
                             " event's detail is not a JSON object");
  const std::string what = "cannot log an event of " + session_text(session);
  const Use use(insert_event_);
  Binder(insert_event_, db_, file_, what)
      .integer(session)
      .text(event.at)
      .text(event.kind)
      .integer(event.step)
      .text(event.detail);
  if (sqlite3_step(insert_event_) != SQLITE_DONE) fail(db_, file_, what);
}

std::vector<SessionEvent> SessionLog::events(std::int64_t session) const {
  std::lock_guard lock(mutex_);
  const ReadTransaction snapshot(db_, file_);
  require_session(db_, file_, session);
  const auto s = prepare(
      db_, file_, "SELECT at, kind, step, detail FROM events WHERE session_id = ? ORDER BY id");
  const std::string what = "cannot read the events of " + session_text(session);
  Binder(s.get(), db_, file_, what).integer(session);
  std::vector<SessionEvent> out;
  while (next_row(s.get(), db_, file_, what)) {
    Row r(s.get(), file_);
    SessionEvent e;
    e.at = r.text();
    e.kind = r.text();
    e.step = r.integer();
    e.detail = r.text();
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<StepRecord> SessionLog::steps(std::int64_t session) const {
  std::lock_guard lock(mutex_);
  const ReadTransaction snapshot(db_, file_);
  require_session(db_, file_, session);
  const std::string sql = std::string("SELECT ") + kStepColumns +
                          " FROM steps t WHERE t.session_id = ? ORDER BY t.step";
  const auto s = prepare(db_, file_, sql);
  const std::string what = "cannot read the steps of " + session_text(session);
  Binder(s.get(), db_, file_, what).integer(session);
  std::vector<StepRecord> out;
  while (next_row(s.get(), db_, file_, what)) {
    Row r(s.get(), file_);
    out.push_back(read_step(r));
  }
  return out;
}

void SessionLog::export_csv(std::ostream& out, std::optional<std::int64_t> session) const {
  std::lock_guard lock(mutex_);
  const ReadTransaction snapshot(db_, file_);
  if (session) require_session(db_, file_, *session);

  // The belief columns: as many as the widest belief among the exported steps.
  std::int64_t width = 0;
  {
    std::string sql = "SELECT coalesce(max(json_array_length(belief)), 0) FROM steps";
    if (session) sql += " WHERE session_id = ?";
    const auto s = prepare(db_, file_, sql);
    if (session) Binder(s.get(), db_, file_, "cannot count the belief columns").integer(*session);
    if (next_row(s.get(), db_, file_, "cannot count the belief columns"))
      width = sqlite3_column_int64(s.get(), 0);
  }

  std::string line;
  for (const char* h : kSessionHeader) line.append(line.empty() ? "" : ",").append(h);
  for (const char* h : kStepHeader) line.append(",").append(h);
  for (std::int64_t k = 0; k < width; ++k) line.append(",belief_").append(std::to_string(k));
  line += "\r\n";
  write(out, line, file_);

  const auto s = export_query(db_, file_, session);
  while (next_row(s.get(), db_, file_, "cannot read the steps to export")) {
    Row r(s.get(), file_);
    const Session ses = read_session(r);
    const StepRecord t = read_step(r);
    const SessionInfo& i = ses.info;
    line.clear();
    const auto text = [&line](const std::string& v) {
      line += ',';
      append_csv_text(line, v);
    };
    const auto number = [&line](auto v) { line.append(",").append(std::to_string(v)); };
    const auto flag = [&line](bool v) { line.append(v ? ",true" : ",false"); };
    line += std::to_string(ses.id);
    text(i.room);
    text(i.map);
    text(i.method);
    text(i.hider_kind);
    text(i.strategy_asked);
    text(i.participant);
    number(i.seed);
    number(i.step_limit);
    number(i.step_period_ms);
    text(i.config_json);
    text(i.started_at);
    text(ses.ended_at.value_or(""));
    text(ses.outcome.value_or(""));
    number(ses.steps);
    number(t.step);
    number(t.hider_row);
    number(t.hider_col);
    number(t.hider_heading);
    number(t.seeker_row);
    number(t.seeker_col);
    number(t.seeker_heading);
    flag(t.hider_sees_seeker);
    flag(t.seeker_sees_hider);
    text(t.hider_action);
    text(t.seeker_action);
    text(t.hider_input);
    text(t.input_received_at);
    line += ',';
    append_double(line, t.planning_ms);
    text(t.seeker_mode);
    for (std::int64_t k = 0; k < width; ++k) {
      line += ',';
      if (static_cast<std::size_t>(k) < t.belief.size())
        append_double(line, t.belief[static_cast<std::size_t>(k)]);
    }
    line += "\r\n";
    write(out, line, file_);
  }
}

void SessionLog::export_jsonl(std::ostream& out, std::optional<std::int64_t> session) const {
  std::lock_guard lock(mutex_);
  const ReadTransaction snapshot(db_, file_);
  if (session) require_session(db_, file_, *session);

  const auto s = export_query(db_, file_, session);
  while (next_row(s.get(), db_, file_, "cannot read the steps to export")) {
    Row r(s.get(), file_);
    const Session ses = read_session(r);
    const StepRecord t = read_step(r);
    const SessionInfo& i = ses.info;
    const auto optional = [](const std::optional<std::string>& v) {
      return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
    };
    // ordered_json: the fields in the CSV's order, session first, not sorted by name.
    nlohmann::ordered_json j;
    j["session_id"] = ses.id;
    j["room"] = i.room;
    j["map"] = i.map;
    j["method"] = i.method;
    j["hider_kind"] = i.hider_kind;
    j["strategy_asked"] = i.strategy_asked;
    j["participant"] = i.participant;
    j["seed"] = i.seed;  // an unsigned JSON number, exact (nlohmann writes uint64 as is)
    j["step_limit"] = i.step_limit;
    j["step_period_ms"] = i.step_period_ms;
    j["config_json"] = i.config_json;  // the text as given: parsing it is the reader's choice
    j["started_at"] = i.started_at;
    j["ended_at"] = optional(ses.ended_at);
    j["outcome"] = optional(ses.outcome);
    j["steps"] = ses.steps;
    j["step"] = t.step;
    j["hider_row"] = t.hider_row;
    j["hider_col"] = t.hider_col;
    j["hider_heading"] = t.hider_heading;
    j["seeker_row"] = t.seeker_row;
    j["seeker_col"] = t.seeker_col;
    j["seeker_heading"] = t.seeker_heading;
    j["hider_sees_seeker"] = t.hider_sees_seeker;
    j["seeker_sees_hider"] = t.seeker_sees_hider;
    j["hider_action"] = t.hider_action;
    j["seeker_action"] = t.seeker_action;
    j["hider_input"] = t.hider_input;
    j["input_received_at"] = t.input_received_at;
    j["planning_ms"] = t.planning_ms;
    j["seeker_mode"] = t.seeker_mode;
    j["belief"] = t.belief;
    // A person's input that is not valid UTF-8 is written with U+FFFD rather than failing the
    // whole export; the database keeps the bytes as sent.
    write(out, j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n",
          file_);
  }
}

StepRecord step_record(const Match& after, Action hider_action, Action seeker_action,
                       std::vector<double> belief, double planning_ms, std::string_view mode) {
  const MatchState& s = after.state();
  StepRecord r;
  r.step = s.step;
  r.hider_row = s.hider.cell.row;
  r.hider_col = s.hider.cell.col;
  r.hider_heading = static_cast<int>(s.hider.heading);
  r.seeker_row = s.seeker.cell.row;
  r.seeker_col = s.seeker.cell.col;
  r.seeker_heading = static_cast<int>(s.seeker.heading);
  r.hider_sees_seeker = after.hider_sees_seeker();
  r.seeker_sees_hider = after.seeker_sees_hider();
  r.hider_action = std::string(action_name(hider_action));
  r.seeker_action = std::string(action_name(seeker_action));
  r.belief = std::move(belief);
  r.planning_ms = planning_ms;
  r.seeker_mode = std::string(mode);
  return r;
}

std::vector<double> belief_values(const SeekerController& seeker) {
  std::vector<double> out;
  if (const Belief* b = seeker.belief()) {
    const Eigen::VectorXd p = b->probabilities();
    out.assign(p.data(), p.data() + p.size());
  }
  return out;
}

}  // namespace cdp::session
