#pragma once
// `cdp-server report --db FILE --study NAME --out DIR`: a human-subject study's result as the
// paper reports its demonstration ("our method took the seeker 27 ± 3 timesteps to catch the
// hider"): steps to catch per condition, mean ± standard error, as a table (Markdown and CSV) and
// a bar chart (PNG), from the study's trials in the session log.
//
// A trial counts once its counted attempt ended caught or escaped; an escape counts as its step
// limit, as the paper's averages and the simulation study (docs/results.md) count it. Practice
// trials and trials not finished are left out, and the table says how many. Two standard errors
// are given: over trials (what the paper's figure is), and over participants' own means (the
// unit a within-participant comparison should be judged on).

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "cdp/session/study_log.hpp"

namespace cdp::session {

struct ConditionResult {
  std::string condition;
  std::string method;
  int trials = 0;  // finished trials
  int caught = 0;
  int unfinished = 0;  // assigned, not (yet) finished
  double mean = 0;     // steps to catch, over trials
  double se = 0;
  int participants = 0;       // with at least one finished trial
  double participant_se = 0;  // SE of the participants' own means
};

// The conditions in order of name. Throws what StudyLog throws.
std::vector<ConditionResult> study_results(const StudyLog& log, const std::string& study);

// Writes DIR/report.md, DIR/steps-to-catch.csv and DIR/steps-to-catch.png and prints the table;
// 0, or 1 with a message on stderr (as the export: a missing file, not a session log, a study
// with no participant, a folder that cannot be written).
int study_report_command(const std::filesystem::path& db, const std::string& study,
                         const std::filesystem::path& out_dir, std::ostream& out);

}  // namespace cdp::session
