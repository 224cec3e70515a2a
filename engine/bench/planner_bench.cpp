// cdp-bench: how long the seeker takes to decide, and to get a map ready.
//
//   build/bin/cdp-bench                          every benchmark
//   build/bin/cdp-bench --benchmark_filter=Plan/crossroad/D5
//   build/bin/cdp-bench --map FILE.yaml          the same on another map too (any number of them)
//
// Plan/<map>/D<horizon>/<search>: one planning decision (RhpPlanner::search_merged or the literal
// tree of Alg. 1, search_tree; `watch` is cdp-watch's search, search_merged with the watch terms)
// in situations where the seeker sees the hider, the only ones in
// which the seeker plans. 64 situations per map, drawn once from a fixed seed, with random
// beliefs; the benchmark cycles through them. The literal tree at D = 8 is left out: 9^8 = 43
// million leaves per strategy take seconds per decision (see docs/performance.md).
// Environment/<map>: loading a map with its distances, visibility, policy bank and CDP map;
// its counters: the playable cells, the tables' bytes and the process's peak resident memory.
// Plan's counters: the states expanded per decision, and whether the map keeps all pairs of
// distances (else each decision searches its own, world/distances.hpp).

#include <benchmark/benchmark.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "cdp/inference/environment.hpp"
#include "cdp/io/map_file.hpp"
#include "cdp/planning/rhp_planner.hpp"
#include "planning_situations.hpp"

namespace {

using namespace cdp;

using bench::planning_situations;
using bench::Situation;

// The process's peak resident memory so far (VmHWM), in MB.
double peak_resident_mb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0;
}

void register_map(const std::filesystem::path& file) {
  const std::string name = file.stem().string();
  benchmark::RegisterBenchmark(("Environment/" + name).c_str(), [file](benchmark::State& state) {
    const Map map = load_map_file(file);
    std::shared_ptr<const Environment> env;
    for (auto _ : state) {
      env = Environment::build(map);
      benchmark::DoNotOptimize(env);
    }
    const World& w = *env->world;
    state.counters["cells"] = w.node_count();
    state.counters["table_MB"] =
        static_cast<double>(w.distances().bytes() + w.visibility().bytes()) / 1e6;
    state.counters["peak_MB"] = peak_resident_mb();
  })->Unit(benchmark::kMillisecond);

  // Shared by this map's planning benchmarks, built on first use.
  auto env = std::make_shared<std::shared_ptr<const Environment>>();
  for (int horizon : {3, 5, 8}) {
    for (const char* search : {"merged", "tree", "watch"}) {
      const bool tree = std::string(search) == "tree";
      const bool watch = std::string(search) == "watch";
      if ((tree || watch) && horizon > 5) continue;
      const std::string bench = "Plan/" + name + "/D" + std::to_string(horizon) + "/" + search;
      benchmark::RegisterBenchmark(bench.c_str(), [file, env, horizon, tree,
                                                   watch](benchmark::State& state) {
        if (!*env) *env = Environment::build(load_map_file(file));
        const Environment& e = **env;
        RhpConfig config;
        config.horizon = horizon;
        config.watch = watch;
        const RhpPlanner planner(*e.bank, *e.cdp, config);
        const auto situations = planning_situations(e, 64, 7);
        std::size_t k = 0;
        long expanded = 0;
        for (auto _ : state) {
          const Situation& s = situations[k++ % situations.size()];
          const Plan plan = tree ? planner.search_tree(s.seeker, s.hider, s.belief)
                                 : planner.search_merged(s.seeker, s.hider, s.belief);
          expanded += plan.expanded;
          benchmark::DoNotOptimize(plan.action);
        }
        state.counters["nodes"] = benchmark::Counter(static_cast<double>(expanded) /
                                                     static_cast<double>(state.iterations()));
        state.counters["all_pairs"] = e.world->distances().all_pairs() ? 1 : 0;
      })->Unit(benchmark::kMillisecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (const auto& f : list_map_files(CDP_MAPS_DIR)) register_map(f);
  // --map FILE (our flag, taken out before Google Benchmark reads the rest).
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--map" && i + 1 < argc) {
      const std::filesystem::path file = argv[++i];
      try {
        load_map_file(file);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "cdp-bench: --map %s: %s\n", file.c_str(), e.what());
        return 2;
      }
      register_map(file);
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
