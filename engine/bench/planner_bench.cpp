// cdp-bench: how long the seeker takes to decide, and to get a map ready.
//
//   build/bin/cdp-bench                          every benchmark
//   build/bin/cdp-bench --benchmark_filter=Plan/crossroad/D5
//
// Plan/<map>/D<horizon>/<search>: one planning decision (RhpPlanner::search_merged or the literal
// tree of Alg. 1, search_tree; `watch` is cdp-watch's search, search_merged with the watch terms)
// in situations where the seeker sees the hider, the only ones in
// which the seeker plans. 64 situations per map, drawn once from a fixed seed, with random
// beliefs; the benchmark cycles through them. The literal tree at D = 8 is left out: 9^8 = 43
// million leaves per strategy take seconds per decision (see docs/performance.md).
// Environment/<map>: loading a map with its distances, visibility, policy bank and CDP map.

#include <benchmark/benchmark.h>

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

void register_map(const std::filesystem::path& file) {
  const std::string name = file.stem().string();
  benchmark::RegisterBenchmark(("Environment/" + name).c_str(), [file](benchmark::State& state) {
    const Map map = load_map_file(file);
    for (auto _ : state) benchmark::DoNotOptimize(Environment::build(map));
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
      })->Unit(benchmark::kMillisecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (const auto& f : list_map_files(CDP_MAPS_DIR)) register_map(f);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
