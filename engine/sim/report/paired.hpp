#pragma once
// The paired comparison (cdp/study/paired.hpp) as tables and JSON, and its files: STEM.md and
// STEM.json, the tables and every number, and STEM.dat, STEM.gp and STEM.png, a panel per
// baseline with each map's mean paired difference and its interval.

#include <filesystem>
#include <string>
#include <vector>

#include "cdp/study/paired.hpp"
#include "report/gnuplot.hpp"

namespace cdp::report {

// A Markdown table of the pooled rows of `d`, in its order:
// | map | method - baseline | pairs | mean difference | 95% CI | faster | same | slower |
// with steps to two decimals; the CI column names the rows' level.
std::string paired_markdown_table(const std::vector<PairedDifference>& d);

// The same for the per-strategy rows, with a strategy column ("3 east") after the map.
std::string paired_strategy_markdown_table(const std::vector<PairedDifference>& d);

// A JSON array with one object per row of `d` holding every field of PairedDifference (the
// interval as "ci": {"low", "high"}); numbers in full precision.
std::string paired_json(const std::vector<PairedDifference>& d);

// Writes STEM.md, .json, .dat, .gp and .png into `dir`: `method` against each other method of
// the rows but `left_out` (none when empty), start by start, when the rows hold it and another
// method; otherwise removes those files, so that none of an earlier run is left. Returns the
// pooled table, or "" when nothing was written; `figure_warning` tells why STEM.png is missing.
std::string write_paired(const std::filesystem::path& dir, const std::vector<EpisodeRow>& rows,
                         const std::string& method, const std::string& left_out,
                         const std::string& stem, const FigureOptions& figure,
                         std::string& figure_warning);

}  // namespace cdp::report
