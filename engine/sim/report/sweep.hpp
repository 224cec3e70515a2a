#pragma once
// The sensitivity sweep's files (cdp/study/sweep.hpp), in one folder:
//   cells.json            the cells: id, label, the values of every axis, and their settings
//   cells/ID/episodes.csv every episode of a cell (the input of merge_sweep_shards)
//   sweep.csv, sweep.md   per cell and map: CDP minus Baseline 2, start by start, with its
//                         bootstrap interval, the counts of faster / same / slower starts, and
//                         the CDP seeker's sightings per episode
//   sweep.png             the heatmap: one panel per map, a column per grid combination, a row
//                         per variant, coloured by the mean paired difference

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "cdp/study/sweep.hpp"

namespace cdp::report {

// cells.json's text: the spec's axes, seed, episodes and maps, and every cell's id, labels and
// settings (sweep_settings_json). merge_sweep_shards compares it whole, so that shards of
// another sweep, or of this one run with other flags, are never joined.
std::string sweep_cells_json(const SweepSpec& spec, const std::vector<SweepCell>& cells);

// Writes cells.json, cells/ID/episodes.csv (the rows sorted), sweep.csv, sweep.md and sweep.png
// into `dir`. Returns the results (summarize_sweep).
std::vector<SweepResult> write_sweep_outputs(const std::filesystem::path& dir,
                                             const SweepSpec& spec,
                                             const std::vector<SweepCell>& cells,
                                             std::vector<std::vector<EpisodeRow>> rows_by_cell,
                                             const BootstrapOptions& bootstrap);

// The rows of every cell from the shards' folders. Throws std::runtime_error naming the folder
// when its cells.json is not `cells_json` (a shard of another sweep, or run with other flags),
// and what merge_shards throws when a cell's rows overlap.
std::vector<std::vector<EpisodeRow>> merge_sweep_shards(
    const std::vector<std::filesystem::path>& dirs, const std::string& cells_json,
    std::size_t cell_count);

}  // namespace cdp::report
