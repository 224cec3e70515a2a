// cdp-sim sweep: the sensitivity sweep on the command line. The cells and their results are in
// cdp/study/sweep.hpp, their files in report/sweep.hpp; here are the environments each cell
// needs, the work list, its shards, the progress line and the report.

#include "cdp/study/sweep.hpp"

#include <iostream>
#include <map>
#include <thread>
#include <tuple>

#include "cdp/io/map_file.hpp"
#include "commands.hpp"
#include "report/sweep.hpp"

namespace cdp::sim {

namespace {

SweepSpec spec_from(const SweepOptions& o) {
  SweepSpec spec = default_sweep_spec();
  if (!o.grid.empty()) {
    spec.grid.clear();
    for (const auto& g : o.grid) spec.grid.push_back(parse_sweep_axis(g));
  }
  if (o.vary.size() == 1 && o.vary.front() == "none") {
    spec.vary.clear();
  } else if (!o.vary.empty()) {
    spec.vary.clear();
    for (const auto& v : o.vary) spec.vary.push_back(parse_sweep_axis(v));
  }
  return spec;
}

// The environments the cells need: one per map and distinct (rules, theta), built once and
// shared by every cell that needs it. env_of[cell][map] is an index into `envs`.
struct Environments {
  std::vector<StudyMap> envs;
  std::vector<std::vector<std::size_t>> env_of;
};

Environments build_environments(const std::vector<Map>& maps, const std::vector<SweepCell>& cells,
                                int jobs) {
  // The slow part, the world and the policy bank, depends on the map and the rules alone; the
  // CDP map also on theta. So banks are built once per (map, rules), and each (map, rules,
  // theta) gets an environment sharing its bank.
  struct Bank {
    std::size_t map;
    Rules rules;
    std::shared_ptr<const Environment> env;  // built with the first theta that asked for it
    int theta;
  };
  std::vector<Bank> banks;
  std::map<std::pair<std::size_t, std::string>, std::size_t> bank_of;
  std::map<std::tuple<std::size_t, std::string, int>, std::size_t> env_index;
  std::vector<std::pair<std::size_t, int>> env_jobs;  // (bank, theta) per environment
  Environments e;
  for (const SweepCell& c : cells) {
    std::vector<std::size_t> per_map;
    for (std::size_t m = 0; m < maps.size(); ++m) {
      const std::string rules = rules_json(c.settings.rules);
      auto [b, new_bank] = bank_of.emplace(std::make_pair(m, rules), banks.size());
      if (new_bank) banks.push_back({m, c.settings.rules, nullptr, c.settings.theta});
      auto [it, added] =
          env_index.emplace(std::make_tuple(m, rules, c.settings.theta), env_jobs.size());
      if (added) env_jobs.emplace_back(b->second, c.settings.theta);
      per_map.push_back(it->second);
    }
    e.env_of.push_back(std::move(per_map));
  }
  std::cerr << "sweep: building " << banks.size() << " policy banks for " << env_jobs.size()
            << " environments (" << maps.size() << " maps)\n";
  run_parallel(
      banks.size(), jobs,
      [&](std::size_t k) {
        PolicyBankConfig config;
        config.rules = banks[k].rules;
        banks[k].env = Environment::build(maps[banks[k].map], config, banks[k].theta);
      },
      progress_printer("sweep", "policy banks"));
  for (const auto& [b, theta] : env_jobs) {
    const Bank& bank = banks[b];
    auto env = std::make_shared<Environment>(*bank.env);
    if (theta != bank.theta) env->cdp = std::make_shared<const CdpMap>(*env->bank, theta);
    e.envs.push_back(StudyMap{maps[bank.map].name, std::move(env), std::nullopt});
  }
  return e;
}

// Every episode of every cell, in the order cell, map, method, strategy, episode; item k
// belongs to cell cell_of[k]. The seeds do not depend on the cell (common random numbers).
struct SweepWork {
  std::vector<WorkItem> items;
  std::vector<int> cell_of;
};

SweepWork make_work(const Environments& e, const std::vector<SweepCell>& cells,
                    std::size_t map_count, const SweepOptions& o) {
  SweepWork w;
  for (const SweepCell& c : cells) {
    for (std::size_t m = 0; m < map_count; ++m) {
      const std::size_t env = e.env_of[static_cast<std::size_t>(c.id)][m];
      const StudyMap& sm = e.envs[env];
      for (const std::string method : {"cdp", "distance"}) {
        for (int k = 0; k < sm.env->bank->size(); ++k) {
          for (int ep = 0; ep < o.episodes; ++ep) {
            w.items.push_back(WorkItem{env, method, k, ep, episode_seed(o.seed, sm.name, k, ep)});
            w.cell_of.push_back(c.id);
          }
        }
      }
    }
  }
  return w;
}

std::vector<std::vector<EpisodeRow>> run_cells(const std::vector<Map>& maps,
                                               const std::vector<SweepCell>& cells,
                                               const SweepOptions& o, int jobs) {
  const Environments e = build_environments(maps, cells, jobs);
  const SweepWork all = make_work(e, cells, maps.size(), o);
  const Shard shard = parse_shard(o.shard);
  std::vector<std::size_t> mine;
  for (std::size_t k = static_cast<std::size_t>(shard.index - 1); k < all.items.size();
       k += static_cast<std::size_t>(shard.count)) {
    mine.push_back(k);
  }
  std::cerr << "sweep: " << cells.size() << " cells, " << mine.size() << " episodes";
  if (shard.count > 1)
    std::cerr << " (shard " << shard.index << "/" << shard.count << " of " << all.items.size()
              << ")";
  std::cerr << " on " << jobs << " thread" << (jobs == 1 ? "" : "s") << "\n";
  std::vector<EpisodeRow> rows(mine.size());
  run_parallel(
      mine.size(), jobs,
      [&](std::size_t k) {
        const std::size_t item = mine[k];
        const SweepSettings& s = cells[static_cast<std::size_t>(all.cell_of[item])].settings;
        rows[k] = play_item(e.envs, all.items[item], s.seeker, s.design);
      },
      progress_printer("sweep"));
  std::vector<std::vector<EpisodeRow>> by_cell(cells.size());
  for (std::size_t k = 0; k < mine.size(); ++k) {
    by_cell[static_cast<std::size_t>(all.cell_of[mine[k]])].push_back(std::move(rows[k]));
  }
  return by_cell;
}

// A merge must hold every episode of every cell: two methods x every strategy of every map x
// the episodes. A shard left out would silently thin every cell.
void check_complete(const std::vector<std::vector<EpisodeRow>>& rows, const std::vector<Map>& maps,
                    int episodes) {
  std::size_t strategies = 0;
  for (const Map& m : maps) strategies += m.hiding_spots.size();
  const std::size_t expected = 2 * strategies * static_cast<std::size_t>(episodes);
  for (std::size_t c = 0; c < rows.size(); ++c) {
    if (rows[c].size() != expected) {
      throw std::runtime_error("sweep --merge: cell " + std::to_string(c) + " has " +
                               std::to_string(rows[c].size()) + " of its " +
                               std::to_string(expected) + " episodes; is a shard missing?");
    }
  }
}

void print_report(const std::vector<SweepCell>& cells, const std::vector<SweepResult>& results,
                  const std::filesystem::path& out) {
  std::map<std::string, std::array<int, 3>> counts;  // per map: CDP faster, no difference, slower
  for (const SweepResult& r : results) {
    auto& c = counts[r.map];
    const Interval& ci = r.paired.ci;
    ++c[ci.high < 0 ? 0 : ci.low > 0 ? 2 : 1];  // an unknown interval (NaN) counts as covering 0
  }
  std::cout << "cells where the 95% interval of CDP minus Baseline 2 lies below 0 / covers 0 / "
               "lies above 0:\n";
  for (const auto& [map, c] : counts) {
    std::cout << "  " << map << ": " << c[0] << " / " << c[1] << " / " << c[2] << " of "
              << (c[0] + c[1] + c[2]) << "\n";
  }
  std::cout << "wrote " << (out / "sweep.md").string()
            << ", sweep.csv, sweep.png, cells.json, cells/ (" << cells.size() << " cells)\n";
}

}  // namespace

int sweep(const std::filesystem::path& maps_dir, const SweepOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  // Everything the command line can get wrong is checked before the slow part.
  SweepSpec spec = spec_from(o);
  SweepSettings base;
  base.rules = study_rules(o.study);
  base.seeker = o.method_options.seeker;
  base.theta = o.method_options.theta;
  base.design = episode_design(o.study, o.step_limit);
  const std::vector<SweepCell> cells = make_sweep_cells(spec, base);
  parse_shard(o.shard);
  BootstrapOptions bootstrap;
  bootstrap.resamples = o.resamples;
  const int jobs =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  spec.seed = o.seed;
  spec.episodes = o.episodes;
  std::vector<Map> maps;
  for (const auto& file : chosen_map_files(o.maps, maps_dir)) {
    maps.push_back(load_map_file(file));
    spec.maps.push_back(maps.back().name);
  }
  std::vector<std::vector<EpisodeRow>> rows;
  if (!o.merge.empty()) {
    std::vector<std::filesystem::path> dirs(o.merge.begin(), o.merge.end());
    rows = report::merge_sweep_shards(dirs, report::sweep_cells_json(spec, cells), cells.size());
    check_complete(rows, maps, o.episodes);
    std::cerr << "sweep: merged " << dirs.size() << " folder" << (dirs.size() == 1 ? "" : "s")
              << "\n";
  } else {
    rows = run_cells(maps, cells, o, jobs);
  }
  const auto results = report::write_sweep_outputs(o.out, spec, cells, std::move(rows), bootstrap);
  print_report(cells, results, o.out);
  std::cerr << "sweep: done in " << elapsed_seconds(t0) << " s\n";
  return 0;
}

}  // namespace cdp::sim
