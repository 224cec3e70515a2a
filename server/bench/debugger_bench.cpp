// cdp-debugger-bench: what a planner debugger's question costs the server (docs/performance.md,
// "The planner debugger"): the answer's computation and its JSON, in time and in bytes on the
// wire.
//
//   build/bin/cdp-debugger-bench --benchmark_filter=Open/large-sparse-room
//
// Open/<map>/D<horizon>/<node>: an `open` at the root, one level (what the inspector asks on the
// first click), at the root three levels (the deepest its selector asks, at most 500 nodes), and
// two levels down the chosen branch, one level. 32 situations per map in which the seeker sees the
// hider (when it plans), random beliefs, from a fixed seed; the benchmark cycles through them.

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "cdp/inference/environment.hpp"
#include "cdp/io/map_file.hpp"
#include "cdp/planning/rhp_planner.hpp"
#include "cdp/planning/seekers.hpp"
#include "cdp/session/protocol.hpp"
#include "planning_situations.hpp"

namespace {

using namespace cdp;

using bench::Situation;

// The bench's 32 situations per map, drawn as cdp-bench draws its own.
std::vector<Situation> situations(const Environment& env) {
  return bench::planning_situations(env, 32, 11);
}

// The node a question opens: the root, or `down` levels along the plan's chosen branch.
std::vector<Action> chosen_prefix(const RhpPlanner& planner, const Situation& s, int down) {
  const Plan plan = planner.search_merged(s.seeker, s.hider, s.belief);
  std::vector<Action> path{plan.action};
  path.insert(path.end(), plan.queue.begin(), plan.queue.end());
  path.resize(std::min<std::size_t>(path.size(), static_cast<std::size_t>(down)));
  return path;
}

void register_open(const std::string& map, int horizon, const std::string& node, int down,
                   int depth) {
  const std::string name = "Open/" + map + "/D" + std::to_string(horizon) + "/" + node;
  benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& state) {
    const auto env =
        Environment::build(load_map_file(std::string(CDP_MAPS_DIR) + "/" + map + ".yaml"));
    RhpConfig config;
    config.horizon = horizon;
    const RhpPlanner planner(*env->bank, *env->cdp, config);
    const auto all = situations(*env);
    std::vector<std::vector<Action>> paths;
    for (const Situation& s : all) paths.push_back(chosen_prefix(planner, s, down));
    std::size_t k = 0;
    double bytes = 0, nodes = 0, expanded = 0;
    for (auto _ : state) {
      const std::size_t i = k++ % all.size();
      session::Question q;
      q.kind = session::QuestionKind::Open;
      q.open = {paths[i], std::min(depth, horizon - static_cast<int>(paths[i].size())), 500};
      const Subtree t = planner.subtree(all[i].seeker, all[i].hider, all[i].belief, q.open);
      const std::string text = session::subtree_message(q, t, 0).dump();
      bytes += static_cast<double>(text.size());
      nodes += static_cast<double>(t.nodes.size());
      expanded += static_cast<double>(t.expanded);
    }
    const auto per = [&](double v) {
      return benchmark::Counter(v / static_cast<double>(state.iterations()));
    };
    state.counters["bytes"] = per(bytes);
    state.counters["nodes"] = per(nodes);
    state.counters["states"] = per(expanded);
  })->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* map : {"small-dense-room", "large-sparse-room", "depot"}) {
    for (int horizon : {5, 8}) {
      register_open(map, horizon, "root", 0, 1);
      register_open(map, horizon, "root-3-levels", 0, 3);
      register_open(map, horizon, "chosen-2-down", 2, 1);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
