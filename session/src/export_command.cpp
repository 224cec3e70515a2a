#include "cdp/session/export_command.hpp"

#include <sqlite3.h>

#include <iostream>
#include <stdexcept>
#include <system_error>

#include "cdp/session/session_log.hpp"
#include "cdp/session/study_log.hpp"
#include "cdp/util/text.hpp"

namespace cdp::session {

namespace {

constexpr const char* kPrefix = "cdp-server export: ";

// Whether the file is already a session log, asked over a read-only connection. SessionLog opens
// read-write and creates its schema in a file without one; an export must leave an empty file, or
// another program's SQLite file, as it found it. Returns the problem, or "" when there is none.
std::string probe(const std::filesystem::path& db) {
  sqlite3* c = nullptr;
  std::string problem;
  if (sqlite3_open_v2(db.string().c_str(), &c, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    problem = std::string("cannot open the database: ") + (c ? sqlite3_errmsg(c) : "out of memory");
  } else {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(c, "PRAGMA user_version", -1, &s, nullptr) != SQLITE_OK ||
        sqlite3_step(s) != SQLITE_ROW) {
      problem = std::string("cannot read the database: ") + sqlite3_errmsg(c);
    } else if (sqlite3_column_int(s, 0) == 0) {
      problem = "not a session log (no schema in it)";
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(c);
  return problem;
}

// The checks both exports make before they open the file: "" when it is a session log.
std::string check_file(const std::filesystem::path& db) {
  std::error_code ec;
  const auto status = std::filesystem::status(db, ec);
  if (status.type() == std::filesystem::file_type::not_found) return "no such database file";
  if (ec) return ec.message();
  if (!std::filesystem::is_regular_file(status)) return "not a database file";
  return probe(db);
}

}  // namespace

std::string study_data_problem(const std::filesystem::path& db, const std::string& study) {
  if (const std::string problem = check_file(db); !problem.empty())
    return db.string() + ": " + problem;
  { const SessionLog log(db); }  // brings an older file's schema up to date
  const StudyLog log(db);
  if (!log.participants(study).empty()) return "";
  const auto names = log.studies();
  return db.string() + ": no participant of a study named '" + study + "' (" +
         (names.empty() ? "it holds no study" : "its studies: " + join(names, ", ")) + ")";
}

int study_export_command(const std::filesystem::path& db, const std::string& study,
                         const std::string& table, const std::string& format, std::ostream& out) {
  if (table != "trials" && table != "steps" && table != "events" && table != "answers") {
    std::cerr << kPrefix << "unknown table '" << table
              << "' (the tables are trials, steps, events and answers)\n";
    return 1;
  }
  if (format != "csv" && format != "jsonl") {
    std::cerr << kPrefix << "unknown format '" << format << "' (the formats are csv and jsonl)\n";
    return 1;
  }
  try {
    if (const std::string problem = study_data_problem(db, study); !problem.empty()) {
      std::cerr << kPrefix << problem << "\n";
      return 1;
    }
    const StudyLog log(db);
    if (table == "trials") log.export_trials(out, study, format);
    if (table == "steps") log.export_steps(out, study, format);
    if (table == "events") log.export_events(out, study, format);
    if (table == "answers") log.export_answers(out, study, format);
    out.flush();
    if (!out) throw std::runtime_error(db.string() + ": the export could not be written");
  } catch (const std::exception& e) {
    std::cerr << kPrefix << e.what() << "\n";
    return 1;
  }
  return 0;
}

int export_command(const std::filesystem::path& db, std::optional<std::int64_t> session,
                   const std::string& format, std::ostream& out) {
  if (format != "csv" && format != "jsonl") {
    std::cerr << kPrefix << "unknown format '" << format << "' (the formats are csv and jsonl)\n";
    return 1;
  }
  if (const std::string problem = check_file(db); !problem.empty()) {
    std::cerr << kPrefix << db.string() << ": " << problem << "\n";
    return 1;
  }
  try {
    const SessionLog log(db);
    if (format == "csv") {
      log.export_csv(out, session);
    } else {
      log.export_jsonl(out, session);
    }
    out.flush();
    if (!out) throw std::runtime_error(db.string() + ": the export could not be written");
  } catch (const std::exception& e) {
    // SessionLog's messages name the file already (an unknown session names the file too).
    std::cerr << kPrefix << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace cdp::session
