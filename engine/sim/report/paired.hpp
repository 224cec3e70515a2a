#pragma once
// The paired comparison's files (cdp/study/paired.hpp): STEM.md and STEM.json, the tables and
// every number, and STEM.dat, STEM.gp and STEM.png, a panel per baseline with each map's mean
// paired difference and its interval.

#include <filesystem>
#include <string>
#include <vector>

#include "cdp/study/paired.hpp"
#include "report/gnuplot.hpp"

namespace cdp::report {

// Writes STEM.md, .json, .dat, .gp and .png into `dir`: `method` against each other method of
// the rows but `left_out` (none when empty), start by start, when the rows hold it and another
// method; otherwise removes those files, so that none of an earlier run is left. Returns the
// pooled table, or "" when nothing was written; `figure_warning` tells why STEM.png is missing.
std::string write_paired(const std::filesystem::path& dir, const std::vector<EpisodeRow>& rows,
                         const std::string& method, const std::string& left_out,
                         const std::string& stem, const FigureOptions& figure,
                         std::string& figure_warning);

}  // namespace cdp::report
