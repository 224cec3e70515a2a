#include "cdp/session/study_report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>

#include "cdp/io/means_figure.hpp"
#include "cdp/io/render.hpp"
#include "cdp/session/export_command.hpp"
#include "cdp/session/session_log.hpp"

namespace cdp::session {

namespace {

constexpr const char* kPrefix = "cdp-server report: ";

// Mean and standard error (sample SD / sqrt(n); 0 for one value).
std::pair<double, double> mean_se(const std::vector<double>& v) {
  if (v.empty()) return {0, 0};
  const double n = static_cast<double>(v.size());
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
  if (v.size() < 2) return {mean, 0};
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / (n - 1)) / std::sqrt(n)};
}

std::string fixed(double v, int decimals = 1) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string table_markdown(const std::vector<ConditionResult>& results) {
  std::ostringstream md;
  md << "| condition | method | steps to catch (mean ± SE over trials) | SE over participants | "
        "trials | caught | participants | not finished |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results)
    md << "| " << r.condition << " | " << r.method << " | " << fixed(r.mean) << " ± " << fixed(r.se)
       << " | " << fixed(r.participant_se) << " | " << r.trials << " | " << r.caught << " | "
       << r.participants << " | " << r.unfinished << " |\n";
  return md.str();
}

}  // namespace

std::vector<ConditionResult> study_results(const StudyLog& log, const std::string& study) {
  struct Values {
    std::string method;
    std::vector<double> steps;
    std::map<std::string, std::vector<double>> by_participant;
    int caught = 0, unfinished = 0;
  };
  std::map<std::string, Values> by_condition;
  for (const auto& r : log.trial_results(study)) {
    if (r.trial.practice) continue;
    Values& v = by_condition[r.trial.condition];
    v.method = r.trial.method;
    const auto& s = r.counted;
    const bool finished = s && (s->outcome == "caught" || s->outcome == "escaped");
    if (!finished) {
      ++v.unfinished;
      continue;
    }
    const bool caught = s->outcome == "caught";
    // An escape counts as the step limit: the seeker did not catch within it.
    const double steps = caught ? s->steps : (r.step_limit > 0 ? r.step_limit : s->steps);
    v.caught += caught ? 1 : 0;
    v.steps.push_back(steps);
    v.by_participant[r.participant.participant].push_back(steps);
  }
  std::vector<ConditionResult> out;
  for (const auto& [name, v] : by_condition) {
    ConditionResult c;
    c.condition = name;
    c.method = v.method;
    c.trials = static_cast<int>(v.steps.size());
    c.caught = v.caught;
    c.unfinished = v.unfinished;
    std::tie(c.mean, c.se) = mean_se(v.steps);
    std::vector<double> means;
    for (const auto& [pid, steps] : v.by_participant) means.push_back(mean_se(steps).first);
    c.participants = static_cast<int>(means.size());
    c.participant_se = mean_se(means).second;
    out.push_back(std::move(c));
  }
  return out;
}

int study_report_command(const std::filesystem::path& db, const std::string& study,
                         const std::filesystem::path& out_dir, std::ostream& out) {
  try {
    // The export's checks: the same file problems, the same messages.
    if (const std::string problem = study_data_problem(db, study); !problem.empty()) {
      std::cerr << kPrefix << problem << "\n";
      return 1;
    }
    const StudyLog log(db);
    const auto results = study_results(log, study);
    std::filesystem::create_directories(out_dir);
    const std::string table = table_markdown(results);
    std::ofstream md(out_dir / "report.md");
    md << "# Study " << study << ": steps to catch per condition\n\n"
       << "Escapes count as the step limit; practice trials and unfinished ones are left out.\n\n"
       << table << "\n![steps to catch](steps-to-catch.png)\n";
    std::ofstream csv(out_dir / "steps-to-catch.csv");
    csv << "condition,method,trials,caught,not_finished,mean,se,participants,participant_se\n";
    for (const auto& r : results)
      csv << r.condition << ',' << r.method << ',' << r.trials << ',' << r.caught << ','
          << r.unfinished << ',' << fixed(r.mean, 3) << ',' << fixed(r.se, 3) << ','
          << r.participants << ',' << fixed(r.participant_se, 3) << '\n';
    if (!md || !csv) throw std::runtime_error(out_dir.string() + ": cannot write the report");
    std::vector<MeanBar> bars;
    for (const auto& r : results) bars.push_back({r.condition, r.mean, r.se, r.trials});
    if (!bars.empty()) {
      MeansFigureOptions options;
      options.title = "Study " + study + ": steps to catch";
      options.value_label = "steps to catch (mean +/- SE)";
      options.caption = "escapes count as the step limit";
      write_png(render_means_figure(bars, options), out_dir / "steps-to-catch.png");
    }
    out << table;
    out << "written: " << (out_dir / "report.md").string() << ", steps-to-catch.csv, "
        << (bars.empty() ? "no figure (no finished trial)" : "steps-to-catch.png") << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << kPrefix << e.what() << "\n";
    return 1;
  }
}

}  // namespace cdp::session
