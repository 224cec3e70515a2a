// cdp-sim experiment and cdp-sim merge: the simulation study on the command line. The work is
// in cdp/study/experiment.hpp, its files in report/experiment.hpp; here are the choice of maps,
// the progress line and the report.

#include "cdp/study/experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "cdp/io/map_file.hpp"
#include "commands.hpp"
#include "report/episodes_csv.hpp"
#include "report/experiment.hpp"
#include "report/format.hpp"

namespace cdp::sim {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  }
  return buf;
}

// The map files of --maps: every file of the folder for "all", else each name or path of the
// comma list, in the order given.
std::vector<std::filesystem::path> chosen_maps(const std::string& maps,
                                               const std::filesystem::path& maps_dir) {
  if (maps == "all") {
    auto files = list_map_files(maps_dir);
    if (files.empty())
      throw std::invalid_argument("--maps all: no map files in " + maps_dir.string());
    return files;
  }
  std::vector<std::filesystem::path> files;
  std::size_t start = 0;
  while (start <= maps.size()) {
    const std::size_t comma = std::min(maps.find(',', start), maps.size());
    const std::string name = maps.substr(start, comma - start);
    if (name.empty())
      throw std::invalid_argument("--maps '" + maps + "': an empty name in the list");
    files.push_back(resolve_map(name, maps_dir));
    start = comma + 1;
  }
  return files;
}

void print_report(const report::OutputReport& outputs, const std::filesystem::path& out) {
  std::cout << report::summary_markdown_table(outputs.summary);
  if (!outputs.paired_table.empty()) std::cout << "\n" << outputs.paired_table;
  std::cout << "\nwrote " << (out / "episodes.csv").string()
            << ", summary.json, summary.md, fig5.dat, fig5.gp";
  if (!outputs.paired_table.empty())
    std::cout << ", paired.md, paired.json (cdp-watch's: paired-watch.*)";
  std::cout << (outputs.figure_drawn ? ", fig5.png\n" : "\n");
  std::cout << "the mechanism (plans changed by the CDP term, entropy drops, identification): "
            << (out / "mechanism.md").string() << ", mechanism.json\n";
  if (!outputs.figure_drawn) std::cerr << "cdp-sim: warning: " << outputs.figure_warning << "\n";
}

// settings.json: what produced this folder's numbers, so that a run can be repeated exactly.
void write_settings(const ExperimentOptions& o, const std::vector<std::string>& methods,
                    const std::vector<StudyMap>& maps) {
  const SeekerConfig c = o.method_options.seeker;
  nlohmann::json limits = nlohmann::json::object();
  for (const StudyMap& m : maps) limits[m.name] = m.step_limit.value_or(o.step_limit);
  const nlohmann::json settings = {
      {"maps", o.maps},
      {"methods", methods},
      {"episodes", o.episodes},
      {"seed", o.seed},
      {"shard", o.shard},
      {"step_limit",
       o.map_step_limits ? nlohmann::json("each map's own") : nlohmann::json(o.step_limit)},
      {"theta", o.method_options.theta},
      {"seeker", nlohmann::json::parse(seeker_config_json(c))},
      {"rules", nlohmann::json::parse(rules_json(study_rules(o.study)))},
      {"design", nlohmann::json::parse(episode_design_json(episode_design(o.study, o.step_limit)))},
  };
  nlohmann::json all = settings;
  all["step_limits"] = limits;
  if (o.map_step_limits) all["design"]["step_limit"] = "each map's own";
  report::write_text(std::filesystem::path(o.out) / "settings.json", all.dump(2) + "\n");
}

}  // namespace

ProgressCallback progress_printer(const std::string& label, const std::string& unit) {
  // A line every 2 s at most, and the last one always: enough to see it move and to estimate
  // the end, not so much that a long run's log drowns.
  const auto start = Clock::now();
  auto last = std::make_shared<Clock::time_point>(start);
  return [label, unit, start, last](std::size_t done, std::size_t total) {
    const auto now = Clock::now();
    if (done < total && now - *last < std::chrono::seconds(2)) return;
    *last = now;
    const double elapsed = seconds_since(start);
    const double eta = elapsed / static_cast<double>(done) * static_cast<double>(total - done);
    std::cerr << label << ": " << done << "/" << total << " " << unit << " ("
              << (100 * done / total) << "%), " << clock_text(elapsed) << " elapsed, ETA "
              << clock_text(eta) << "\n";
  };
}

std::vector<std::filesystem::path> chosen_map_files(const std::string& maps,
                                                    const std::filesystem::path& maps_dir) {
  return chosen_maps(maps, maps_dir);
}

double elapsed_seconds(std::chrono::steady_clock::time_point since) { return seconds_since(since); }

int experiment(const std::filesystem::path& maps_dir, const ExperimentOptions& o) {
  const auto t0 = Clock::now();
  // Everything that can be wrong on the command line is checked before the slow part.
  const std::vector<std::string> methods = parse_methods(o.methods);
  const Shard shard = parse_shard(o.shard);
  const auto files = chosen_maps(o.maps, maps_dir);
  PolicyBankConfig bank;
  bank.rules = study_rules(o.study);

  // Each map's environment (its policy bank rollouts and CDP map) is built once and then shared
  // read-only by all threads. Two files of the same name would share seeds and rows: refused.
  std::vector<StudyMap> maps;
  std::set<std::string> names;
  for (const auto& file : files) {
    Map map = load_map_file(file);
    if (!names.insert(map.name).second)
      throw std::invalid_argument("map '" + map.name + "' given twice in --maps");
    const auto tb = Clock::now();
    std::string name = map.name;
    const std::optional<int> own = o.map_step_limits
                                       ? std::optional<int>(map.step_limit.value_or(o.step_limit))
                                       : std::nullopt;
    maps.push_back(
        StudyMap{name, Environment::build(std::move(map), bank, o.method_options.theta), own});
    std::cerr << "experiment: built " << name << " (" << maps.back().env->bank->size()
              << " strategies) in " << clock_text(seconds_since(tb)) << "\n";
  }

  const auto all = make_work_list(maps, methods, o.episodes, o.seed);
  const auto items = select_shard(all, shard);
  RunOptions run;
  run.jobs =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run.design = episode_design(o.study, o.step_limit);
  run.config = o.method_options.seeker;
  std::cerr << "experiment: " << items.size() << " episodes";
  if (shard.count > 1)
    std::cerr << " (shard " << shard.index << "/" << shard.count << " of " << all.size() << ")";
  std::cerr << " on " << run.jobs << " thread" << (run.jobs == 1 ? "" : "s") << "\n";

  const ProgressCallback progress = progress_printer("experiment");
  auto rows = run_work(maps, items, run, progress);
  // With each map's own limit, the report names none (step_limit_of finds one if all agree).
  const report::OutputReport outputs = report::write_outputs(
      o.out, std::move(rows), o.map_step_limits ? std::nullopt : std::optional<int>(o.step_limit));
  write_settings(o, methods, maps);
  print_report(outputs, o.out);
  std::cerr << "experiment: done in " << clock_text(seconds_since(t0)) << "\n";
  return 0;
}

int merge(const std::filesystem::path& out, const std::vector<std::string>& shard_dirs) {
  std::vector<std::filesystem::path> dirs(shard_dirs.begin(), shard_dirs.end());
  auto rows = report::merge_shards(dirs);
  std::cerr << "merge: " << rows.size() << " episodes from " << dirs.size() << " folder"
            << (dirs.size() == 1 ? "" : "s") << "\n";
  // The step limit is not in the CSV; write_outputs takes it from the escapes.
  const report::OutputReport outputs = report::write_outputs(out, std::move(rows));
  print_report(outputs, out);
  return 0;
}

}  // namespace cdp::sim
