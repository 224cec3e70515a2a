#include "cdp/study/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "cdp/util/text.hpp"

namespace cdp {

// ---- Seeds ---------------------------------------------------------------------------------

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t episode_seed(std::uint64_t base_seed, std::string_view map, int strategy,
                           int episode) {
  // Each field goes through its own round, so that no two fields can cancel each other out
  // (as map ^ strategy could if they were XORed together first).
  std::uint64_t h = splitmix64(base_seed);
  h = splitmix64(h ^ fnv1a64(map));
  h = splitmix64(h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(strategy)));
  h = splitmix64(h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(episode)));
  return h;
}

// ---- The work list ---------------------------------------------------------------------------

namespace {

std::vector<std::string> split_commas(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    std::string_view part = text.substr(start, comma - start);
    while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
    while (!part.empty() && part.back() == ' ') part.remove_suffix(1);
    out.emplace_back(part);
    start = comma + 1;
  }
  return out;
}

bool parse_int(std::string_view s, int& out) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size() && !s.empty();
}

}  // namespace

Shard parse_shard(std::string_view text) {
  const std::size_t slash = text.find('/');
  Shard s;
  if (slash == std::string_view::npos || !parse_int(text.substr(0, slash), s.index) ||
      !parse_int(text.substr(slash + 1), s.count)) {
    throw std::invalid_argument("bad shard '" + std::string(text) + "': expected i/N, as in 2/4");
  }
  if (s.count < 1 || s.index < 1 || s.index > s.count) {
    throw std::invalid_argument("bad shard '" + std::string(text) + "': need 1 <= i <= N");
  }
  return s;
}

std::vector<std::string> parse_methods(std::string_view text) {
  const auto& choices = seeker_methods();
  const std::string choice_list = join(choices, ", ");
  std::vector<std::string> out;
  for (const auto& m : split_commas(text)) {
    if (m.empty()) {
      throw std::invalid_argument("empty method name in '" + std::string(text) +
                                  "' (choices: " + choice_list + ")");
    }
    if (std::find(choices.begin(), choices.end(), m) == choices.end()) {
      throw std::invalid_argument("unknown method '" + m + "' (choices: " + choice_list + ")");
    }
    if (std::find(out.begin(), out.end(), m) != out.end()) {
      throw std::invalid_argument("method '" + m + "' given twice");
    }
    out.push_back(m);
  }
  return out;
}

std::vector<WorkItem> make_work_list(const std::vector<StudyMap>& maps,
                                     const std::vector<std::string>& methods, int episodes,
                                     std::uint64_t base_seed) {
  std::vector<WorkItem> items;
  for (std::size_t m = 0; m < maps.size(); ++m) {
    const int strategies = maps[m].env->bank->size();
    for (const auto& method : methods) {
      for (int k = 0; k < strategies; ++k) {
        for (int e = 0; e < episodes; ++e) {
          items.push_back(WorkItem{m, method, k, e, episode_seed(base_seed, maps[m].name, k, e)});
        }
      }
    }
  }
  return items;
}

std::vector<WorkItem> select_shard(const std::vector<WorkItem>& all, const Shard& shard) {
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    throw std::invalid_argument("select_shard: need 1 <= index <= count");
  }
  std::vector<WorkItem> out;
  for (std::size_t k = static_cast<std::size_t>(shard.index - 1); k < all.size();
       k += static_cast<std::size_t>(shard.count)) {
    out.push_back(all[k]);
  }
  return out;
}

// ---- Running -----------------------------------------------------------------------------------

void sort_rows(std::vector<EpisodeRow>& rows) {
  std::sort(rows.begin(), rows.end(), [](const EpisodeRow& a, const EpisodeRow& b) {
    return std::tie(a.map, a.method, a.strategy, a.episode) <
           std::tie(b.map, b.method, b.strategy, b.episode);
  });
}

void run_parallel(std::size_t count, int jobs, const std::function<void(std::size_t)>& play,
                  const ProgressCallback& progress) {
  // Every call writes only its own slot, so the workers share nothing but the two counters and,
  // under a lock, the progress callback and the first error.
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::size_t done = 0;
  std::mutex mutex;
  std::exception_ptr error;
  const auto worker = [&] {
    while (!failed.load()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= count) return;
      try {
        play(k);
        const std::lock_guard lock(mutex);
        ++done;
        if (progress) progress(done, count);
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
        failed.store(true);
      }
    }
  };
  const int threads =
      std::max(1, std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(count, 1))));
  if (threads == 1) {
    worker();  // no thread for the common small case, and clean stacks in a debugger
  } else {
    std::vector<std::jthread> pool;
    for (int j = 0; j < threads; ++j) pool.emplace_back(worker);
  }  // the jthreads join here
  if (error) std::rethrow_exception(error);
}

EpisodeRow play_item(const std::vector<StudyMap>& maps, const WorkItem& it,
                     const SeekerConfig& config, const EpisodeDesign& design) {
  const Environment& env = *maps.at(it.map).env;
  EpisodeRow row;
  row.map = maps[it.map].name;
  row.method = it.method;
  row.strategy = it.strategy;
  row.strategy_name = env.bank->strategy(it.strategy).name();
  row.episode = it.episode;
  row.seed = it.seed;
  EpisodeDesign own = design;
  if (maps[it.map].step_limit) own.step_limit = *maps[it.map].step_limit;
  row.result = run_episode(env, it.method, it.strategy, it.seed, config, own);
  // Microseconds are all a wall-clock time here can tell, and the CSV stays readable.
  row.result.planning_ms = std::round(row.result.planning_ms * 1000.0) / 1000.0;
  return row;
}

std::vector<EpisodeRow> run_work(const std::vector<StudyMap>& maps,
                                 const std::vector<WorkItem>& items, const RunOptions& options,
                                 const ProgressCallback& progress) {
  std::vector<EpisodeRow> rows(items.size());
  run_parallel(
      items.size(), options.jobs,
      [&](std::size_t k) { rows[k] = play_item(maps, items[k], options.config, options.design); },
      progress);
  sort_rows(rows);
  return rows;
}

// ---- Aggregation ---------------------------------------------------------------------------

MeanSe mean_and_se(const std::vector<double>& values) {
  MeanSe r;
  const auto n = static_cast<double>(values.size());
  if (values.empty()) return r;
  double sum = 0;
  for (double v : values) sum += v;
  r.mean = sum / n;
  if (values.size() < 2) return r;
  double ss = 0;
  for (double v : values) ss += (v - r.mean) * (v - r.mean);
  r.se = std::sqrt(ss / (n - 1)) / std::sqrt(n);
  return r;
}

std::vector<SummaryRow> summarize(const std::vector<EpisodeRow>& rows) {
  std::map<std::pair<std::string, std::string>, std::vector<const EpisodeRow*>> groups;
  for (const auto& r : rows) groups[{r.map, r.method}].push_back(&r);
  std::vector<SummaryRow> out;
  for (const auto& [key, group] : groups) {
    SummaryRow s;
    s.map = key.first;
    s.method = key.second;
    s.episodes = static_cast<int>(group.size());
    std::vector<double> steps, identified;
    int caught = 0, plans = 0;
    double planning_ms = 0;
    for (const EpisodeRow* r : group) {
      steps.push_back(r->result.steps);
      caught += r->result.caught ? 1 : 0;
      if (r->result.identified_step >= 0) identified.push_back(r->result.identified_step);
      plans += r->result.plans;
      planning_ms += r->result.planning_ms;
    }
    const MeanSe ms = mean_and_se(steps);
    s.mean_steps = ms.mean;
    s.se_steps = ms.se;
    s.catch_rate = static_cast<double>(caught) / s.episodes;
    if (!identified.empty()) s.mean_identified_step = mean_and_se(identified).mean;
    s.identified_rate = static_cast<double>(identified.size()) / s.episodes;
    if (plans > 0) s.mean_planning_ms_per_plan = planning_ms / plans;
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<StrategySummaryRow> summarize_by_strategy(const std::vector<EpisodeRow>& rows) {
  std::map<std::tuple<std::string, int, std::string>, std::vector<const EpisodeRow*>> groups;
  for (const auto& r : rows) groups[{r.map, r.strategy, r.method}].push_back(&r);
  std::vector<StrategySummaryRow> out;
  for (const auto& [key, group] : groups) {
    StrategySummaryRow s;
    std::tie(s.map, s.strategy, s.method) = key;
    s.strategy_name = group.front()->strategy_name;
    s.episodes = static_cast<int>(group.size());
    std::vector<double> steps;
    for (const EpisodeRow* r : group) steps.push_back(r->result.steps);
    const MeanSe ms = mean_and_se(steps);
    s.mean_steps = ms.mean;
    s.se_steps = ms.se;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace cdp
