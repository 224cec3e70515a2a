#pragma once
// The files of one run of the simulation study (cdp/study/experiment.hpp), all in one folder:
//   episodes.csv   one row per episode (episodes_csv.hpp); the raw data, and the input of merge
//   summary.json   one object per (map, method): the numbers of Fig. 5 and a few more
//   summary.md     the same as a Markdown table, plus mean steps per strategy for each map
//   fig5.dat/.gp   the figure's data and a gnuplot script, for a researcher to restyle
//   fig5.png       the figure, when gnuplot is installed
//   paired.md/json the CDP seeker minus each baseline, start by start, with bootstrap
//                  intervals (paired.hpp); when the rows hold cdp and another method
//   mechanism.md/json  how the methods differ on the way to the catch (mechanism.hpp)
//
// The rows are sorted before they are written, so the files of a run, of its shards merged, and
// of any --jobs are identical except for the planning times (wall-clock): episodes.csv's last
// column, planning_ms, and the ms per plan of summary.json and summary.md made from it.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cdp/study/experiment.hpp"
#include "report/gnuplot.hpp"

namespace cdp::report {

// The main table of summary.md: one line per (map, method). Also what cdp-sim prints.
std::string summary_markdown_table(const std::vector<SummaryRow>& summary);

// summary.json: an array of one object per row, fields named as in SummaryRow, null for what is
// not set.
std::string summary_json(const std::vector<SummaryRow>& summary);

// summary.md: a title, what the columns mean, the main table, and per map a strategy x method
// table of mean steps (± se). `step_limit` is named when known.
std::string summary_markdown(const std::vector<SummaryRow>& summary,
                             const std::vector<EpisodeRow>& rows, std::optional<int> step_limit);

// What write_outputs did.
struct OutputReport {
  std::vector<SummaryRow> summary;
  bool figure_drawn = false;
  std::string figure_warning;  // why fig5.png is missing, when it is
  std::string paired_table;    // paired.md's pooled table, "" when there was nothing to pair
};

// Sorts the rows and writes every file listed at the top of this file into `dir` (created
// if missing; existing files of the same names are replaced). `step_limit` is named in the
// figure's label; when not given, it is taken from the escaped rows (all escapes end at it).
// A missing or failing gnuplot is not an error: fig5.dat and fig5.gp are still written and the
// report says why there is no picture. Throws std::runtime_error when a file cannot be written.
OutputReport write_outputs(const std::filesystem::path& dir, std::vector<EpisodeRow> rows,
                           std::optional<int> step_limit = std::nullopt,
                           const FigureOptions& figure = {});

}  // namespace cdp::report
