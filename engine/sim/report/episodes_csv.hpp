#pragma once
// episodes.csv: one row per episode of the simulation study (cdp/study/experiment.hpp), the raw
// data of a run and the input of merge. Written with planning_ms, the one wall-clock column,
// last, so that the files of two runs differ only at the ends of their lines.

#include <filesystem>
#include <string_view>
#include <vector>

#include "cdp/study/experiment.hpp"

namespace cdp::report {

inline constexpr std::string_view kEpisodesCsvHeader =
    "map,method,strategy,strategy_name,episode,seed,steps,caught,identified_step,sightings,plans,"
    "changed_plans,unseen_sightings,cdp_sightings,cdp_entropy_drop,other_sightings,"
    "other_entropy_drop,planning_ms";

// Writes the header and one line per row, in the given order. identified_step is empty when
// it is -1; caught is 0 or 1; the entropy drops and planning_ms in the shortest form that reads
// back exactly; planning_ms, the one wall-clock column, last. Fields
// with a comma or quote are quoted as RFC 4180 says; a name with a line break is refused
// (std::invalid_argument), since the reader takes one record per line.
void write_episodes_csv(const std::filesystem::path& file, const std::vector<EpisodeRow>& rows);

// Reads what write_episodes_csv wrote: write then read gives the same rows. Throws
// std::runtime_error "FILE:LINE: message" on a missing file, a header other than
// kEpisodesCsvHeader (such as a file written before the mechanism's columns), a wrong field
// count or a field that does not parse.
std::vector<EpisodeRow> read_episodes_csv(const std::filesystem::path& file);

// Reads episodes.csv from every folder and returns all rows, sorted (sort_rows). Throws
// std::runtime_error naming the (map, method, strategy, episode) and both files when a key
// appears twice (a shard given twice, or overlapping shard runs), and whatever
// read_episodes_csv throws.
std::vector<EpisodeRow> merge_shards(const std::vector<std::filesystem::path>& shard_dirs);

}  // namespace cdp::report
