#pragma once
// `cdp-server export --db FILE [--session N] --format csv|jsonl`: the session log's data for
// analysis, written to out; with --study, a human-subject study's tables. The command line (CLI11)
// is cdp-server's; this is what it runs.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

namespace cdp::session {

// Writes all sessions' steps, or one session's, as CSV or JSON Lines (SessionLog::export_csv,
// export_jsonl) and returns the exit code: 0, or 1 with a message on stderr for a format other
// than csv and jsonl, a database file that does not exist or is not a session log, a session that
// does not exist, or output that cannot be written. A missing file is never created: a mistyped
// path must not leave an empty database behind and "succeed" with a header and no rows.
int export_command(const std::filesystem::path& db, std::optional<std::int64_t> session,
                   const std::string& format, std::ostream& out);

// `cdp-server export --db FILE --study NAME --table trials|steps|events|answers --format
// csv|jsonl`: a study's data (StudyLog::export_trials, export_steps), with the same checks and exit
// codes, and 1 for a study with no participant in the file (the message lists the studies it
// holds).
// Why `db` cannot be read as a study's data, or "" when it can: the file is missing, not a
// session log, or holds no participant of `study` (the message lists the studies it holds). The
// message starts with the file's name. An older session log's schema is brought up to date.
// Throws what SessionLog and StudyLog throw.
std::string study_data_problem(const std::filesystem::path& db, const std::string& study);

int study_export_command(const std::filesystem::path& db, const std::string& study,
                         const std::string& table, const std::string& format, std::ostream& out);

}  // namespace cdp::session
