#include "cdp/session/session_log.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "cdp/session/export_command.hpp"

namespace {

namespace fs = std::filesystem;
using cdp::session::SessionInfo;
using cdp::session::SessionLog;
using cdp::session::StepRecord;

// A folder of its own per test (and per process: ctest runs tests in parallel), removed after.
class SessionLogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("cdp_session_log_test_" + std::to_string(::getpid()) + "_" +
                                        info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    file_ = dir_ / "log.db";
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  fs::path dir_;
  fs::path file_;
};

SessionInfo info(const std::string& participant = "P-01") {
  SessionInfo i;
  i.room = "K7QX";
  i.map = "office";
  i.method = "cdp";
  i.hider_kind = "person";
  i.strategy_asked = "hide-behind-plant";
  i.participant = participant;
  i.seed = 0xF00DFACECAFEBEEFull;  // above 2^63: SQLite's signed INTEGER could not hold it
  i.step_limit = 120;
  i.step_period_ms = 500;
  i.config_json = R"({"horizon":5,"weights":[1.0,0.5]})";
  i.started_at = "2024-05-01T10:00:00Z";
  return i;
}

StepRecord step(int n, std::size_t strategies = 3) {
  StepRecord s;
  s.step = n;
  s.hider_row = 3 + n;
  s.hider_col = 4;
  s.hider_heading = n % 8;
  s.seeker_row = 10;
  s.seeker_col = 11 - n;
  s.seeker_heading = 7 - n % 8;
  s.hider_sees_seeker = n % 2 == 0;
  s.seeker_sees_hider = n % 3 == 0;
  s.hider_action = "forward";
  s.seeker_action = "turn_left";
  s.hider_input = n % 2 ? "ArrowUp" : "";
  s.input_received_at = n % 2 ? "2024-05-01T10:00:0" + std::to_string(n % 10) + ".123Z" : "";
  for (std::size_t k = 0; k < strategies; ++k)
    s.belief.push_back(1.0 / 3.0 + 1e-17 * static_cast<double>(k) + 0.1 * n);
  s.belief.push_back(5e-324);  // the smallest subnormal: must survive the text round trip
  s.planning_ms = 12.345678901234567 + n;
  s.seeker_mode = "plan";
  return s;
}

void expect_same(const StepRecord& a, const StepRecord& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.hider_row, b.hider_row);
  EXPECT_EQ(a.hider_col, b.hider_col);
  EXPECT_EQ(a.hider_heading, b.hider_heading);
  EXPECT_EQ(a.seeker_row, b.seeker_row);
  EXPECT_EQ(a.seeker_col, b.seeker_col);
  EXPECT_EQ(a.seeker_heading, b.seeker_heading);
  EXPECT_EQ(a.hider_sees_seeker, b.hider_sees_seeker);
  EXPECT_EQ(a.seeker_sees_hider, b.seeker_sees_hider);
  EXPECT_EQ(a.hider_action, b.hider_action);
  EXPECT_EQ(a.seeker_action, b.seeker_action);
  EXPECT_EQ(a.hider_input, b.hider_input);
  EXPECT_EQ(a.input_received_at, b.input_received_at);
  EXPECT_EQ(a.belief, b.belief);  // exact: bit for bit, not within a tolerance
  EXPECT_EQ(a.planning_ms, b.planning_ms);
  EXPECT_EQ(a.seeker_mode, b.seeker_mode);
}

void expect_same(const SessionInfo& a, const SessionInfo& b) {
  EXPECT_EQ(a.room, b.room);
  EXPECT_EQ(a.map, b.map);
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.hider_kind, b.hider_kind);
  EXPECT_EQ(a.strategy_asked, b.strategy_asked);
  EXPECT_EQ(a.participant, b.participant);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.step_limit, b.step_limit);
  EXPECT_EQ(a.step_period_ms, b.step_period_ms);
  EXPECT_EQ(a.config_json, b.config_json);
  EXPECT_EQ(a.started_at, b.started_at);
  EXPECT_EQ(a.study, b.study);
  EXPECT_EQ(a.trial, b.trial);
}

// A second connection of our own, to look at the file as SQLite sees it.
class Raw {
 public:
  explicit Raw(const fs::path& file) {
    const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
    if (sqlite3_open_v2(file.string().c_str(), &db_, flags, nullptr) != SQLITE_OK) {
      ADD_FAILURE() << "cannot open " << file << ": " << sqlite3_errmsg(db_);
    }
  }
  ~Raw() { sqlite3_close(db_); }
  std::string text(const std::string& sql) const {
    sqlite3_stmt* s = nullptr;
    std::string out;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) == SQLITE_OK &&
        sqlite3_step(s) == SQLITE_ROW) {
      const auto* p = sqlite3_column_text(s, 0);
      out = p ? reinterpret_cast<const char*>(p) : "NULL";
    } else {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
    }
    sqlite3_finalize(s);
    return out;
  }
  void exec(const std::string& sql) const {
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
    }
  }

 private:
  sqlite3* db_ = nullptr;
};

// A small RFC 4180 reader: quoted fields with doubled quotes, commas and line breaks inside,
// records ended by CRLF.
std::vector<std::vector<std::string>> read_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      EXPECT_TRUE(field.empty()) << "a quote inside an unquoted field at " << i;
      quoted = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\r') {
      EXPECT_TRUE(i + 1 < text.size() && text[i + 1] == '\n') << "a CR without LF at " << i;
      row.push_back(field);
      field.clear();
      rows.push_back(row);
      row.clear();
      ++i;
    } else {
      EXPECT_NE(c, '\n') << "a bare LF ends a record at " << i;
      field += c;
    }
  }
  EXPECT_FALSE(quoted) << "unterminated quoted field";
  EXPECT_TRUE(row.empty() && field.empty()) << "the last record has no CRLF";
  return rows;
}

// A double as the CSV wrote it, read exactly (std::stod refuses a subnormal with out_of_range).
double number(const std::string& text) {
  double v = std::numeric_limits<double>::quiet_NaN();
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  EXPECT_TRUE(ec == std::errc() && end == text.data() + text.size())
      << "not a number: '" << text << "'";
  return v;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k] == name) return k;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

std::vector<nlohmann::json> read_jsonl(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    out.push_back(nlohmann::json::parse(line));  // throws on a bad line
  return out;
}

TEST_F(SessionLogTest, CreatesTheSchema) {
  { SessionLog log(file_); }
  ASSERT_TRUE(fs::exists(file_));
  const Raw raw(file_);
  EXPECT_EQ(raw.text("PRAGMA user_version"), "3");
  EXPECT_EQ(raw.text("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name LIKE "
                     "'study_%'"),
            "4");
  EXPECT_EQ(raw.text("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN "
                     "('sessions', 'steps')"),
            "2");
  EXPECT_EQ(raw.text("SELECT count(*) FROM pragma_table_info('steps') WHERE pk > 0"),
            "2");  // (session_id, step)
  EXPECT_EQ(raw.text("SELECT type FROM pragma_table_info('sessions') WHERE name = 'seed'"), "TEXT");
  // Opening again keeps the file as it is.
  { SessionLog again(file_); }
  EXPECT_EQ(raw.text("PRAGMA user_version"), "3");
}

TEST_F(SessionLogTest, SessionsAndStepsRoundTripExactly) {
  SessionLog log(file_);
  SessionInfo a = info();
  a.seed = std::numeric_limits<std::uint64_t>::max();
  const char participant[] = "nul\0inside, \"quoted\"\nand \xC3\xA9";  // a NUL, a line break, UTF-8
  a.participant = std::string(participant, sizeof participant - 1);
  a.study = "pilot";
  a.trial = 3;
  const auto id = log.begin_session(a);
  std::vector<StepRecord> written;
  for (int n = 1; n <= 5; ++n) written.push_back(step(n));
  written[2].belief = {};  // an empty belief too
  written[3].planning_ms = 0.1 + 0.2;
  for (const auto& s : written) log.append_step(id, s);

  const auto sessions = log.sessions();
  ASSERT_EQ(sessions.size(), 1u);
  EXPECT_EQ(sessions[0].id, id);
  expect_same(sessions[0].info, a);
  EXPECT_EQ(sessions[0].info.seed, std::numeric_limits<std::uint64_t>::max());
  EXPECT_FALSE(sessions[0].ended_at);
  EXPECT_FALSE(sessions[0].outcome);
  EXPECT_EQ(sessions[0].steps, 0);

  const auto read = log.steps(id);
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t k = 0; k < read.size(); ++k) expect_same(read[k], written[k]);

  // The seed is stored as decimal text, readable in the sqlite3 shell.
  const Raw raw(file_);
  EXPECT_EQ(raw.text("SELECT seed FROM sessions"), "18446744073709551615");
}

TEST_F(SessionLogTest, StepsComeBackInStepOrder) {
  SessionLog log(file_);
  const auto id = log.begin_session(info());
  const auto other = log.begin_session(info("P-02"));
  for (const int n : {3, 1, 10, 2}) log.append_step(id, step(n));
  log.append_step(other, step(5));
  std::vector<int> numbers;
  for (const auto& s : log.steps(id)) numbers.push_back(s.step);
  EXPECT_EQ(numbers, (std::vector<int>{1, 2, 3, 10}));
  EXPECT_EQ(log.steps(other).size(), 1u);
  EXPECT_TRUE(log.steps(log.begin_session(info())).empty());
}

TEST_F(SessionLogTest, EndSessionSetsTheOutcome) {
  SessionLog log(file_);
  const auto a = log.begin_session(info());
  const auto b = log.begin_session(info());
  for (int n = 1; n <= 3; ++n) log.append_step(a, step(n));
  log.end_session(a, "caught", 3, "2024-05-01T10:02:00Z");
  const auto sessions = log.sessions();
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_EQ(sessions[0].outcome, "caught");
  EXPECT_EQ(sessions[0].ended_at, "2024-05-01T10:02:00Z");
  EXPECT_EQ(sessions[0].steps, 3);
  EXPECT_FALSE(sessions[1].outcome);

  // The outcome stands: no second end, no steps after it, only the three outcomes.
  EXPECT_THROW(log.end_session(a, "abandoned", 3, "2024-05-01T10:03:00Z"), std::runtime_error);
  EXPECT_EQ(log.sessions()[0].outcome, "caught");
  EXPECT_THROW(log.append_step(a, step(4)), std::runtime_error);
  EXPECT_THROW(log.end_session(b, "won", 0, "t"), std::invalid_argument);
  EXPECT_THROW(log.end_session(b, "escaped", -1, "t"), std::invalid_argument);
  EXPECT_THROW(log.end_session(999, "escaped", 0, "t"), std::invalid_argument);
}

// A step as a person's room logs it: with the time the person's input came.
StepRecord step_at(int n, const std::string& received_at) {
  StepRecord s = step(n);
  s.hider_input = received_at.empty() ? "" : "ArrowUp";
  s.input_received_at = received_at;
  return s;
}

TEST_F(SessionLogTest, CloseInterruptedClosesTheOpenSessionsOnly) {
  SessionLog log(file_);
  const auto ended = log.begin_session(info("ended"));
  for (int n = 1; n <= 2; ++n) log.append_step(ended, step(n));
  log.end_session(ended, "caught", 2, "2024-05-01T10:05:00Z");

  // Open with steps: the last step without input (the person sent nothing for it), so the latest
  // time is step 3's.
  SessionInfo person = info("person");
  person.started_at = "2024-05-01T11:00:00Z";
  const auto open_person = log.begin_session(person);
  log.append_step(open_person, step_at(1, "2024-05-01T11:00:01.250Z"));
  log.append_step(open_person, step_at(2, "2024-05-01T11:00:02.500Z"));
  log.append_step(open_person, step_at(3, "2024-05-01T11:00:03.750Z"));
  log.append_step(open_person, step_at(4, ""));
  // Open with steps that hold no time (a simulated hider): dated by its start.
  SessionInfo simulated = info("simulated");
  simulated.started_at = "2024-05-01T12:00:00Z";
  const auto open_simulated = log.begin_session(simulated);
  for (int n = 1; n <= 7; ++n) log.append_step(open_simulated, step_at(n, ""));
  // Open without a step.
  SessionInfo empty = info("empty");
  empty.started_at = "2024-05-01T13:00:00Z";
  const auto open_empty = log.begin_session(empty);

  EXPECT_EQ(log.close_interrupted(), 3);
  const auto sessions = log.sessions();
  ASSERT_EQ(sessions.size(), 4u);
  EXPECT_EQ(sessions[0].id, ended);
  EXPECT_EQ(sessions[0].outcome, "caught");
  EXPECT_EQ(sessions[0].ended_at, "2024-05-01T10:05:00Z");
  EXPECT_EQ(sessions[0].steps, 2);
  EXPECT_EQ(sessions[1].id, open_person);
  EXPECT_EQ(sessions[1].outcome, "interrupted");
  EXPECT_EQ(sessions[1].steps, 4);
  EXPECT_EQ(sessions[1].ended_at, "2024-05-01T11:00:03.750Z");
  EXPECT_EQ(sessions[2].id, open_simulated);
  EXPECT_EQ(sessions[2].outcome, "interrupted");
  EXPECT_EQ(sessions[2].steps, 7);
  EXPECT_EQ(sessions[2].ended_at, "2024-05-01T12:00:00Z");
  EXPECT_EQ(sessions[3].id, open_empty);
  EXPECT_EQ(sessions[3].outcome, "interrupted");
  EXPECT_EQ(sessions[3].steps, 0);
  EXPECT_EQ(sessions[3].ended_at, "2024-05-01T13:00:00Z");
  // Nothing of the steps is lost or changed.
  ASSERT_EQ(log.steps(open_person).size(), 4u);
  expect_same(log.steps(open_person)[2], step_at(3, "2024-05-01T11:00:03.750Z"));
  EXPECT_EQ(log.steps(open_simulated).size(), 7u);

  // Closed like any ended session: no steps after it, no second end; a second call closes none.
  EXPECT_THROW(log.append_step(open_simulated, step(8)), std::runtime_error);
  EXPECT_THROW(log.end_session(open_empty, "abandoned", 0, "t"), std::runtime_error);
  EXPECT_EQ(log.close_interrupted(), 0);
  EXPECT_EQ(log.sessions()[1].ended_at, "2024-05-01T11:00:03.750Z");
  // The outcome is the log's to write at a start, not a room's.
  EXPECT_THROW(log.end_session(log.begin_session(info()), "interrupted", 0, "t"),
               std::invalid_argument);
}

TEST_F(SessionLogTest, TheExportShowsAnInterruptedSession) {
  {
    SessionLog log(file_);
    const auto id = log.begin_session(info());
    for (int n = 1; n <= 3; ++n) log.append_step(id, step_at(n, ""));
  }
  SessionLog log(file_);
  ASSERT_EQ(log.close_interrupted(), 1);
  std::ostringstream csv;
  log.export_csv(csv);
  const auto rows = read_csv(csv.str());
  ASSERT_EQ(rows.size(), 4u);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r][column(rows[0], "outcome")], "interrupted");
    EXPECT_EQ(rows[r][column(rows[0], "steps")], "3");
    EXPECT_EQ(rows[r][column(rows[0], "ended_at")], "2024-05-01T10:00:00Z");
    EXPECT_EQ(rows[r][column(rows[0], "step")], std::to_string(r));
  }
  std::ostringstream jsonl;
  log.export_jsonl(jsonl);
  const auto lines = read_jsonl(jsonl.str());
  ASSERT_EQ(lines.size(), 3u);
  for (const auto& j : lines) {
    EXPECT_EQ(j.at("outcome"), "interrupted");
    EXPECT_EQ(j.at("steps"), 3);
  }
}

// The version 1 schema as that version wrote it, to hold the migration to it.
constexpr const char* kSchemaVersion1 = R"sql(
CREATE TABLE sessions (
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
  outcome        TEXT    CHECK (outcome IN ('caught', 'escaped', 'abandoned')),
  steps          INTEGER NOT NULL DEFAULT 0
);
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
CREATE TRIGGER steps_only_while_running BEFORE INSERT ON steps
  WHEN (SELECT ended_at FROM sessions WHERE id = NEW.session_id) IS NOT NULL
BEGIN
  SELECT RAISE(ABORT, 'the session has ended');
END;
PRAGMA application_id = 1128550476;
PRAGMA user_version = 1;
)sql";

TEST_F(SessionLogTest, AVersion1LogIsMigratedWhole) {
  const std::string columns =
      "(room, map, method, hider_kind, strategy_asked, participant, seed, step_limit, "
      "step_period_ms, config_json, started_at";
  {
    const Raw raw(file_);
    raw.exec(kSchemaVersion1);
    for (int k = 1; k <= 4; ++k) {
      raw.exec("INSERT INTO sessions " + columns +
               ") VALUES ('R', 'office', 'cdp', 'person', 's', 'P" + std::to_string(k) +
               "', '18446744073709551615', 100, 0, '{}', '2024-05-01T10:00:0" + std::to_string(k) +
               "Z')");
    }
    raw.exec(
        "INSERT INTO steps VALUES (1, 1, 1, 2, 3, 4, 5, 6, 0, 1, 'stay', 'forward', '', '', "
        "'[0.5,0.5]', 1.5, 'plan')");
    raw.exec(
        "UPDATE sessions SET ended_at = '2024-05-01T10:09:00Z', outcome = 'escaped', "
        "steps = 1 WHERE id = 1");
    raw.exec("DELETE FROM sessions WHERE id = 4");  // AUTOINCREMENT must not hand out 4 again
    for (int n = 1; n <= 3; ++n) {
      raw.exec("INSERT INTO steps VALUES (2, " + std::to_string(n) +
               ", 1, 2, 3, 4, 5, 6, 0, 1, 'stay', 'forward', 'ArrowUp', '2024-05-01T10:00:1" +
               std::to_string(n) + "Z', '[0.25,0.75]', 2.5, 'plan')");
    }
  }
  SessionLog log(file_);
  const Raw raw(file_);
  EXPECT_EQ(raw.text("PRAGMA user_version"), "3");
  EXPECT_EQ(raw.text("SELECT count(*) FROM pragma_foreign_key_check"), "0");  // none orphaned
  EXPECT_EQ(raw.text("SELECT count(*) FROM sessions WHERE study = '' AND trial IS NULL"), "3");
  EXPECT_EQ(raw.text("SELECT count(*) FROM steps"), "4");
  EXPECT_EQ(raw.text("SELECT count(*) FROM sqlite_master WHERE name = 'sessions_v2'"), "0");
  EXPECT_EQ(raw.text("SELECT count(*) FROM sqlite_master WHERE type = 'trigger'"), "1");
  auto sessions = log.sessions();
  ASSERT_EQ(sessions.size(), 3u);
  EXPECT_EQ(sessions[0].outcome, "escaped");
  EXPECT_EQ(sessions[0].ended_at, "2024-05-01T10:09:00Z");
  EXPECT_EQ(sessions[1].info.participant, "P2");
  EXPECT_EQ(sessions[1].info.seed, std::numeric_limits<std::uint64_t>::max());
  EXPECT_FALSE(sessions[1].outcome);
  EXPECT_EQ(log.steps(2).size(), 3u);
  EXPECT_EQ(log.steps(2)[2].input_received_at, "2024-05-01T10:00:13Z");
  // The trigger is back: an ended session takes no step.
  EXPECT_THROW(log.append_step(1, step(2)), std::runtime_error);
  // The new outcome is allowed, and the ids go on after the highest ever handed out.
  EXPECT_EQ(log.close_interrupted(), 2);
  sessions = log.sessions();
  EXPECT_EQ(sessions[1].outcome, "interrupted");
  EXPECT_EQ(sessions[1].steps, 3);
  EXPECT_EQ(sessions[1].ended_at, "2024-05-01T10:00:13Z");
  EXPECT_EQ(sessions[2].steps, 0);
  EXPECT_EQ(sessions[2].ended_at, "2024-05-01T10:00:03Z");
  EXPECT_EQ(log.begin_session(info()), 5);
}

TEST_F(SessionLogTest, ADuplicateStepIsRefused) {
  SessionLog log(file_);
  const auto id = log.begin_session(info());
  log.append_step(id, step(1));
  StepRecord again = step(1);
  again.seeker_mode = "random";
  try {
    log.append_step(id, again);
    FAIL() << "a second step 1 was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file_.string()), std::string::npos) << what;
    EXPECT_NE(what.find("step 1 of session " + std::to_string(id)), std::string::npos) << what;
    EXPECT_NE(what.find("already in the log"), std::string::npos) << what;
  }
  const auto read = log.steps(id);
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].seeker_mode, "plan");  // not overwritten
  // The statement is usable after the failure.
  log.append_step(id, step(2));
  EXPECT_EQ(log.steps(id).size(), 2u);
}

TEST_F(SessionLogTest, BadStepsAreRefused) {
  SessionLog log(file_);
  const auto id = log.begin_session(info());
  EXPECT_THROW(log.append_step(id + 1, step(1)), std::runtime_error);  // no such session
  StepRecord nan = step(1);
  nan.belief[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(log.append_step(id, nan), std::runtime_error);
  StepRecord inf = step(1);
  inf.planning_ms = std::numeric_limits<double>::infinity();
  EXPECT_THROW(log.append_step(id, inf), std::runtime_error);
  EXPECT_TRUE(log.steps(id).empty());
  EXPECT_THROW(log.steps(id + 1), std::invalid_argument);
}

TEST_F(SessionLogTest, WalModeIsOn) {
  SessionLog log(file_);
  log.append_step(log.begin_session(info()), step(1));
  const Raw raw(file_);
  EXPECT_EQ(raw.text("PRAGMA journal_mode"),
            "wal");  // stored in the file: every connection sees it
  EXPECT_TRUE(fs::exists(dir_ / "log.db-wal"));
}

TEST_F(SessionLogTest, ASecondConnectionSeesCommittedSteps) {
  SessionLog writer(file_);
  const auto id = writer.begin_session(info());
  for (int n = 1; n <= 3; ++n) writer.append_step(id, step(n));
  {
    // While the writer is open, before any checkpoint: the steps are committed in the WAL.
    const SessionLog reader(file_);
    ASSERT_EQ(reader.steps(id).size(), 3u);
    expect_same(reader.steps(id)[2], step(3));
  }
  writer.append_step(id, step(4));
  const SessionLog reader(file_);
  EXPECT_EQ(reader.steps(id).size(), 4u);
  expect_same(reader.sessions()[0].info, info());
}

// A batch: several sessions' writes in one transaction, seen by another connection only once
// committed; a write refused in it leaves the others standing.
TEST_F(SessionLogTest, ABatchCommitsItsWritesTogether) {
  SessionLog log(file_);
  const auto first = log.begin_session(info("P-01"));
  log.append_step(first, step(1));
  std::int64_t second = -1;
  {
    SessionLog::Batch batch(log);
    second = batch.begin_session(info("P-02"));
    batch.append_step(first, step(2));
    batch.append_step(second, step(1));
    EXPECT_THROW(batch.append_step(first, step(1)), std::runtime_error);  // already logged
    batch.end_session(first, "caught", 2, "2026-01-01T00:00:10.000Z");
    {
      const SessionLog reader(file_);
      EXPECT_EQ(reader.sessions().size(), 1u);  // nothing of the batch yet
      EXPECT_EQ(reader.steps(first).size(), 1u);
    }
    batch.commit();
  }
  const SessionLog reader(file_);
  const auto sessions = reader.sessions();
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_EQ(sessions[0].outcome, "caught");
  EXPECT_EQ(reader.steps(first).size(), 2u);
  ASSERT_EQ(reader.steps(second).size(), 1u);
  expect_same(reader.steps(second)[0], step(1));
}

TEST_F(SessionLogTest, ABatchNotCommittedIsRolledBack) {
  SessionLog log(file_);
  const auto id = log.begin_session(info());
  {
    SessionLog::Batch batch(log);
    batch.append_step(id, step(1));
    batch.end_session(id, "escaped", 1, "2026-01-01T00:00:10.000Z");
  }
  EXPECT_TRUE(log.steps(id).empty());
  EXPECT_FALSE(log.sessions()[0].outcome);
  // The log goes on as before.
  log.append_step(id, step(1));
  EXPECT_EQ(log.steps(id).size(), 1u);
}

TEST_F(SessionLogTest, ThreadsAppendingToDifferentSessionsLoseNothing) {
  SessionLog log(file_);
  constexpr int kThreads = 4;
  constexpr int kSteps = 25;
  std::vector<std::int64_t> ids(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      ids[static_cast<std::size_t>(t)] = log.begin_session(info("P-" + std::to_string(t)));
      for (int n = 1; n <= kSteps; ++n)
        log.append_step(ids[static_cast<std::size_t>(t)], step(n, 2 + t));
      log.end_session(ids[static_cast<std::size_t>(t)], "escaped", kSteps, "2024-05-01T11:00:00Z");
    });
  }
  for (auto& th : threads) th.join();

  const SessionLog reader(file_);
  ASSERT_EQ(reader.sessions().size(), static_cast<std::size_t>(kThreads));
  for (int t = 0; t < kThreads; ++t) {
    const auto read = reader.steps(ids[static_cast<std::size_t>(t)]);
    ASSERT_EQ(read.size(), static_cast<std::size_t>(kSteps));
    for (int n = 1; n <= kSteps; ++n)
      expect_same(read[static_cast<std::size_t>(n - 1)], step(n, 2 + t));
  }
}

TEST_F(SessionLogTest, CsvExportParsesBack) {
  SessionLog log(file_);
  const std::string tricky = "P,07 \"the quick\" one";
  const auto a = log.begin_session(info(tricky));
  const auto b = log.begin_session(info("P-08"));
  log.append_step(a, step(1, 2));  // 3 beliefs (the subnormal is the last)
  log.append_step(a, step(2, 2));
  log.append_step(b, step(1, 4));  // 5 beliefs: the widest
  log.end_session(a, "caught", 2, "2024-05-01T10:05:00Z");

  std::ostringstream out;
  log.export_csv(out);
  const auto rows = read_csv(out.str());
  ASSERT_EQ(rows.size(), 4u);  // header and three steps
  const auto& h = rows[0];
  const std::vector<std::string> expected{"session_id",
                                          "room",
                                          "map",
                                          "method",
                                          "hider_kind",
                                          "strategy_asked",
                                          "participant",
                                          "seed",
                                          "step_limit",
                                          "step_period_ms",
                                          "config_json",
                                          "started_at",
                                          "ended_at",
                                          "outcome",
                                          "steps",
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
                                          "belief_0",
                                          "belief_1",
                                          "belief_2",
                                          "belief_3",
                                          "belief_4"};
  EXPECT_EQ(h, expected);
  for (const auto& r : rows) EXPECT_EQ(r.size(), h.size());

  // The quoting as written, and the field as read.
  EXPECT_NE(out.str().find(",\"P,07 \"\"the quick\"\" one\","), std::string::npos);
  EXPECT_EQ(rows[1][column(h, "participant")], tricky);
  EXPECT_EQ(rows[3][column(h, "participant")], "P-08");
  EXPECT_EQ(rows[1][column(h, "config_json")], info().config_json);
  EXPECT_EQ(rows[1][column(h, "seed")], std::to_string(info().seed));
  EXPECT_EQ(rows[1][column(h, "session_id")], std::to_string(a));
  EXPECT_EQ(rows[1][column(h, "outcome")], "caught");
  EXPECT_EQ(rows[1][column(h, "steps")], "2");
  EXPECT_EQ(rows[3][column(h, "outcome")], "");  // not ended
  EXPECT_EQ(rows[3][column(h, "ended_at")], "");
  EXPECT_EQ(rows[2][column(h, "step")], "2");
  EXPECT_EQ(rows[2][column(h, "hider_sees_seeker")], "true");
  EXPECT_EQ(rows[2][column(h, "seeker_sees_hider")], "false");
  EXPECT_EQ(rows[1][column(h, "hider_input")], "ArrowUp");
  EXPECT_EQ(number(rows[1][column(h, "planning_ms")]), step(1).planning_ms);

  // Beliefs exact, the narrower session's extra columns empty.
  const auto b1 = step(1, 2).belief;
  for (std::size_t k = 0; k < b1.size(); ++k) {
    EXPECT_EQ(number(rows[1][column(h, "belief_" + std::to_string(k))]), b1[k]) << k;
  }
  EXPECT_EQ(rows[1][column(h, "belief_3")], "");
  EXPECT_EQ(rows[1][column(h, "belief_4")], "");
  const auto b3 = step(1, 4).belief;
  for (std::size_t k = 0; k < b3.size(); ++k) {
    EXPECT_EQ(number(rows[3][column(h, "belief_" + std::to_string(k))]), b3[k]) << k;
  }
}

TEST_F(SessionLogTest, CsvExportOfAnEmptyLogIsItsHeader) {
  const SessionLog log(file_);
  std::ostringstream out;
  log.export_csv(out);
  const auto rows = read_csv(out.str());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].back(), "seeker_mode");  // no belief columns without steps
}

TEST_F(SessionLogTest, JsonlExportLinesParse) {
  SessionLog log(file_);
  const auto a = log.begin_session(info("P,\"09\""));
  log.append_step(a, step(1));
  log.append_step(a, step(2));
  log.end_session(a, "escaped", 2, "2024-05-01T10:06:00Z");
  const auto b = log.begin_session(info());
  log.append_step(b, step(1, 6));

  std::ostringstream out;
  log.export_jsonl(out);
  const auto lines = read_jsonl(out.str());
  ASSERT_EQ(lines.size(), 3u);
  const auto& j = lines[0];
  EXPECT_EQ(j.at("session_id").get<std::int64_t>(), a);
  EXPECT_EQ(j.at("participant"), "P,\"09\"");
  EXPECT_TRUE(j.at("seed").is_number_unsigned());
  EXPECT_EQ(j.at("seed").get<std::uint64_t>(), info().seed);
  EXPECT_EQ(j.at("config_json"), info().config_json);
  EXPECT_EQ(j.at("outcome"), "escaped");
  EXPECT_EQ(j.at("ended_at"), "2024-05-01T10:06:00Z");
  EXPECT_EQ(j.at("steps"), 2);
  EXPECT_EQ(j.at("step"), 1);
  EXPECT_EQ(j.at("hider_row"), step(1).hider_row);
  EXPECT_EQ(j.at("seeker_heading"), step(1).seeker_heading);
  EXPECT_EQ(j.at("hider_sees_seeker"), false);
  EXPECT_EQ(j.at("planning_ms").get<double>(), step(1).planning_ms);
  EXPECT_EQ(j.at("seeker_mode"), "plan");
  EXPECT_EQ(j.at("belief").get<std::vector<double>>(), step(1).belief);
  EXPECT_EQ(lines[1].at("step"), 2);
  EXPECT_TRUE(lines[2].at("outcome").is_null());
  EXPECT_TRUE(lines[2].at("ended_at").is_null());
  EXPECT_EQ(lines[2].at("belief").get<std::vector<double>>(), step(1, 6).belief);
}

TEST_F(SessionLogTest, ExportOfOneSessionOnly) {
  SessionLog log(file_);
  const auto a = log.begin_session(info("A"));
  const auto b = log.begin_session(info("B"));
  for (int n = 1; n <= 2; ++n) log.append_step(a, step(n, 7));  // wider than b's
  for (int n = 1; n <= 3; ++n) log.append_step(b, step(n, 1));

  std::ostringstream csv;
  log.export_csv(csv, b);
  const auto rows = read_csv(csv.str());
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].back(), "belief_1");  // b's width, not a's
  for (std::size_t r = 1; r < rows.size(); ++r)
    EXPECT_EQ(rows[r][column(rows[0], "participant")], "B");

  std::ostringstream jsonl;
  log.export_jsonl(jsonl, a);
  const auto lines = read_jsonl(jsonl.str());
  ASSERT_EQ(lines.size(), 2u);
  for (const auto& j : lines) EXPECT_EQ(j.at("session_id").get<std::int64_t>(), a);
}

TEST_F(SessionLogTest, AnUnknownSessionIsInvalidArgument) {
  SessionLog log(file_);
  log.append_step(log.begin_session(info()), step(1));
  for (const bool csv : {true, false}) {
    std::ostringstream out;
    try {
      csv ? log.export_csv(out, 4242) : log.export_jsonl(out, 4242);
      FAIL() << "session 4242 was exported";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("4242"), std::string::npos) << e.what();
    }
    EXPECT_EQ(out.str(), "");  // nothing written before the error
  }
}

TEST_F(SessionLogTest, OpeningInAMissingFolderNamesThePath) {
  const fs::path bad = dir_ / "no-such-folder" / "log.db";
  try {
    SessionLog log(bad);
    FAIL() << "opened " << bad;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(bad.parent_path()));
}

// A version 2 file (a v1 file migrated once, by the previous program): the sessions table
// without the study columns, no study tables. It is made from the version 1 schema with the
// version 2 table's CHECK, which is what version 2 wrote.
TEST_F(SessionLogTest, AVersion2LogGainsTheStudyColumnsAndTables) {
  {
    const Raw raw(file_);
    raw.exec(kSchemaVersion1);
    raw.exec(
        "INSERT INTO sessions (room, map, method, hider_kind, strategy_asked, participant, "
        "seed, step_limit, step_period_ms, config_json, started_at) VALUES ('R', 'office', "
        "'cdp', 'person', 's', 'P1', '7', 100, 0, '{}', '2024-05-01T10:00:00Z')");
    raw.exec("PRAGMA user_version = 2");
  }
  SessionLog log(file_);
  const Raw raw(file_);
  EXPECT_EQ(raw.text("PRAGMA user_version"), "3");
  EXPECT_EQ(raw.text("SELECT study || '|' || ifnull(trial, 'none') FROM sessions"), "|none");
  EXPECT_EQ(raw.text("SELECT count(*) FROM sqlite_master WHERE name LIKE 'study_%'"), "4");
  SessionInfo in_study = info();
  in_study.study = "pilot";
  in_study.trial = 0;
  const auto id = log.begin_session(in_study);
  EXPECT_EQ(log.sessions().back().id, id);
  EXPECT_EQ(log.sessions().back().info.trial, 0);
}

TEST_F(SessionLogTest, ANewerSchemaVersionIsRefused) {
  { SessionLog log(file_); }
  { Raw(file_).exec("PRAGMA user_version = 4"); }
  try {
    SessionLog log(file_);
    FAIL() << "opened a version 4 file";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file_.string()), std::string::npos) << what;
    EXPECT_NE(what.find("newer"), std::string::npos) << what;
  }
}

TEST_F(SessionLogTest, AnotherSqliteFileIsNotTakenOver) {
  { Raw(file_).exec("CREATE TABLE other (x)"); }
  EXPECT_THROW(SessionLog log(file_), std::runtime_error);
  EXPECT_EQ(Raw(file_).text("PRAGMA user_version"), "0");
}

TEST_F(SessionLogTest, ExportCommandOnAMissingDatabaseFails) {
  const fs::path missing = dir_ / "missing.db";
  std::ostringstream out;
  ::testing::internal::CaptureStderr();
  const int code = cdp::session::export_command(missing, std::nullopt, "csv", out);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 1);
  EXPECT_NE(err.find(missing.string()), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_EQ(out.str(), "");
}

TEST_F(SessionLogTest, ExportCommandCodesAndMessages) {
  {
    SessionLog log(file_);
    log.append_step(log.begin_session(info()), step(1));
  }
  const auto run = [&](const fs::path& db, std::optional<std::int64_t> session,
                       const std::string& format, std::string& err) {
    std::ostringstream out;
    ::testing::internal::CaptureStderr();
    const int code = cdp::session::export_command(db, session, format, out);
    err = ::testing::internal::GetCapturedStderr();
    return std::make_pair(code, out.str());
  };
  std::string err;
  auto [code, text] = run(file_, std::nullopt, "jsonl", err);
  EXPECT_EQ(code, 0) << err;
  EXPECT_EQ(read_jsonl(text).size(), 1u);
  EXPECT_EQ(err, "");

  std::tie(code, text) = run(file_, 1, "csv", err);
  EXPECT_EQ(code, 0) << err;
  EXPECT_EQ(read_csv(text).size(), 2u);

  std::tie(code, text) = run(file_, std::nullopt, "xlsx", err);
  EXPECT_EQ(code, 1);
  EXPECT_NE(err.find("xlsx"), std::string::npos) << err;

  std::tie(code, text) = run(file_, 77, "csv", err);
  EXPECT_EQ(code, 1);
  EXPECT_NE(err.find("session 77"), std::string::npos) << err;
  EXPECT_EQ(text, "");

  // An empty file is not a session log, and is left empty.
  const fs::path empty = dir_ / "empty.db";
  { std::ofstream touch(empty); }
  std::tie(code, text) = run(empty, std::nullopt, "csv", err);
  EXPECT_EQ(code, 1);
  EXPECT_NE(err.find("not a session log"), std::string::npos) << err;
  EXPECT_EQ(fs::file_size(empty), 0u);

  std::tie(code, text) = run(dir_, std::nullopt, "csv", err);  // a folder
  EXPECT_EQ(code, 1);
  EXPECT_NE(err.find("not a database file"), std::string::npos) << err;
}

}  // namespace
