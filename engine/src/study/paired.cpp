// Paired differences between seeker methods and their stratified bootstrap intervals (see
// paired.hpp).

#include "cdp/study/paired.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "cdp/util/rng.hpp"

namespace cdp {

// ---- Bootstrap -------------------------------------------------------------------------------

namespace {

void check_options(const BootstrapOptions& o) {
  if (o.resamples < 1) throw std::invalid_argument("bootstrap: resamples must be at least 1");
  if (!(o.level > 0 && o.level < 1))
    throw std::invalid_argument("bootstrap: level must be in (0, 1)");
}

// One resample's mean: every stratum contributes as many draws as it holds. Summing per stratum
// first means a stratum of equal values adds the same sum whatever indices are drawn, so
// constant strata give exactly the same mean in every resample.
double resample_mean(const std::vector<std::vector<double>>& strata, std::size_t total, Rng& rng) {
  double sum = 0;
  for (const auto& s : strata) {
    if (s.empty()) continue;
    const auto last = static_cast<std::int64_t>(s.size()) - 1;
    double stratum_sum = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      stratum_sum += s[static_cast<std::size_t>(rng.uniform_int(0, last))];
    }
    sum += stratum_sum;
  }
  return sum / static_cast<double>(total);
}

}  // namespace

Interval percentile_interval(std::vector<double>& values, double level) {
  if (values.empty()) throw std::invalid_argument("percentile_interval: no values");
  if (!(level > 0 && level < 1))
    throw std::invalid_argument("percentile_interval: level must be in (0, 1)");
  const double b = static_cast<double>(values.size());
  // The slack absorbs rounding in the products: (1 - 0.9) / 2 * 100 is 4.999999999999999, and
  // a plain floor would take rank 4 instead of 5.
  constexpr double kSlack = 1e-9;
  const auto rank = [&](double r) { return static_cast<std::size_t>(std::clamp(r, 0.0, b - 1)); };
  const std::size_t lo = rank(std::floor((1 - level) / 2 * b + kSlack));
  const std::size_t hi = rank(std::ceil((1 + level) / 2 * b - kSlack) - 1);
  std::sort(values.begin(), values.end());
  return {values[lo], values[std::max(lo, hi)]};
}

Interval stratified_bootstrap_mean_ci(const std::vector<std::vector<double>>& strata,
                                      const BootstrapOptions& o) {
  check_options(o);
  std::size_t total = 0;
  const std::vector<double>* any = nullptr;
  for (const auto& s : strata) {
    total += s.size();
    if (!s.empty()) any = &s;
  }
  if (total == 0) throw std::invalid_argument("stratified_bootstrap_mean_ci: no values");
  if (total == 1) return {any->front(), any->front()};
  Rng rng(o.seed);
  std::vector<double> means(static_cast<std::size_t>(o.resamples));  // the one buffer
  for (double& m : means) m = resample_mean(strata, total, rng);
  return percentile_interval(means, o.level);
}

// ---- Pairing ---------------------------------------------------------------------------------

namespace {

// The steps of one start for the method and the baseline.
struct Pair {
  int method = 0;
  int baseline = 0;
};

// One strategy's pairs, in episode order.
struct StrategyPairs {
  std::string name;
  std::vector<Pair> pairs;
};

// (strategy, episode) -> row, for one method on one map.
using Starts = std::map<std::pair<int, int>, const EpisodeRow*>;
// map -> method -> its starts; std::map keeps maps and methods in name order.
using Index = std::map<std::string, std::map<std::string, Starts>>;

Index index_rows(const std::vector<EpisodeRow>& rows) {
  Index index;
  for (const auto& r : rows) {
    if (!index[r.map][r.method].try_emplace({r.strategy, r.episode}, &r).second) {
      throw std::invalid_argument("paired_differences: (map " + r.map + ", method " + r.method +
                                  ", strategy " + std::to_string(r.strategy) + ", episode " +
                                  std::to_string(r.episode) + ") appears twice");
    }
  }
  return index;
}

// The starts both methods played, grouped by strategy (in index order).
std::map<int, StrategyPairs> pair_up(const Starts& method, const Starts& baseline) {
  std::map<int, StrategyPairs> out;
  for (const auto& [key, row] : method) {
    const auto it = baseline.find(key);
    if (it == baseline.end()) continue;
    StrategyPairs& group = out[key.first];
    group.name = row->strategy_name;
    group.pairs.push_back({row->result.steps, it->second->result.steps});
  }
  return out;
}

// Counts, means and the interval of one row from its pairs, one stratum per strategy.
void describe(const std::vector<const std::vector<Pair>*>& strata, const BootstrapOptions& o,
              PairedDifference& d) {
  std::vector<std::vector<double>> differences;
  double sum_method = 0, sum_baseline = 0;
  for (const auto* stratum : strata) {
    auto& diff = differences.emplace_back();
    for (const Pair& p : *stratum) {
      diff.push_back(static_cast<double>(p.method) - p.baseline);
      sum_method += p.method;
      sum_baseline += p.baseline;
      d.faster += p.method < p.baseline ? 1 : 0;
      d.same += p.method == p.baseline ? 1 : 0;
      d.slower += p.method > p.baseline ? 1 : 0;
      ++d.pairs;
    }
  }
  d.mean_method = sum_method / d.pairs;
  d.mean_baseline = sum_baseline / d.pairs;
  // From the integer sums, so the mean difference is the difference of the means exactly.
  d.mean_difference = (sum_method - sum_baseline) / d.pairs;
  // Resampling a stratum of one start can only give that start back: a stratum too small to
  // vary makes the interval's width meaningless, so it is reported as unknown (NaN).
  bool resamplable = true;
  for (const auto& diff : differences) resamplable = resamplable && diff.size() >= 2;
  d.ci = resamplable ? stratified_bootstrap_mean_ci(differences, o)
                     : Interval{std::numeric_limits<double>::quiet_NaN(),
                                std::numeric_limits<double>::quiet_NaN()};
  d.level = o.level;
}

// The pooled row, then one row per strategy, for one (map, baseline).
void add_comparison(const std::string& map, const std::string& method, const std::string& baseline,
                    const std::map<int, StrategyPairs>& groups, const BootstrapOptions& o,
                    std::vector<PairedDifference>& out) {
  if (groups.empty()) return;
  PairedDifference blank;
  blank.map = map;
  blank.method = method;
  blank.baseline = baseline;
  std::vector<const std::vector<Pair>*> all;
  for (const auto& [strategy, group] : groups) all.push_back(&group.pairs);
  describe(all, o, out.emplace_back(blank));
  for (const auto& [strategy, group] : groups) {
    PairedDifference& d = out.emplace_back(blank);
    d.strategy = strategy;
    d.strategy_name = group.name;
    describe({&group.pairs}, o, d);
  }
}

}  // namespace

std::vector<PairedDifference> paired_differences(const std::vector<EpisodeRow>& rows,
                                                 const std::string& method,
                                                 const BootstrapOptions& o) {
  check_options(o);
  std::vector<PairedDifference> out;
  // Maps, baselines and strategies come out of std::maps in order, so `out` is sorted as promised.
  for (const auto& [map, methods] : index_rows(rows)) {
    const auto self = methods.find(method);
    if (self == methods.end()) continue;
    for (const auto& [baseline, starts] : methods) {
      if (baseline == method) continue;
      add_comparison(map, method, baseline, pair_up(self->second, starts), o, out);
    }
  }
  return out;
}

}  // namespace cdp
