#include "cdp/study/mechanism.hpp"

#include <algorithm>
#include <map>
#include <utility>

namespace cdp {

namespace {

std::optional<double> ratio(double part, int whole) {
  return whole > 0 ? std::optional<double>(part / whole) : std::nullopt;
}

std::optional<double> median(std::vector<int> v) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
}

MechanismRow pool(const std::vector<const EpisodeRow*>& group) {
  MechanismRow m;
  m.map = group.front()->map;
  m.method = group.front()->method;
  m.episodes = static_cast<int>(group.size());
  double cdp_drop = 0, other_drop = 0, identified_sum = 0;
  int unseen = 0;
  std::vector<int> identified;
  for (const EpisodeRow* r : group) {
    const EpisodeResult& x = r->result;
    m.plans += x.plans;
    m.changed_plans += x.changed_plans;
    m.sightings += x.sightings;
    unseen += x.unseen_sightings;
    m.cdp_sightings += x.cdp_sightings;
    m.other_sightings += x.other_sightings;
    cdp_drop += x.cdp_entropy_drop;
    other_drop += x.other_entropy_drop;
    if (x.identified_step >= 0) {
      identified.push_back(x.identified_step);
      identified_sum += x.identified_step;
    }
  }
  if (plans_with_cdp_term(m.method)) m.changed_share = ratio(m.changed_plans, m.plans);
  m.sightings_per_episode = static_cast<double>(m.sightings) / m.episodes;
  m.unseen_share = ratio(unseen, m.sightings);
  m.cdp_entropy_drop = ratio(cdp_drop, m.cdp_sightings);
  m.other_entropy_drop = ratio(other_drop, m.other_sightings);
  m.identified_rate = static_cast<double>(identified.size()) / m.episodes;
  m.mean_identified_step = ratio(identified_sum, static_cast<int>(identified.size()));
  m.median_identified_step = median(std::move(identified));
  return m;
}

}  // namespace

std::vector<MechanismRow> mechanism_rows(const std::vector<EpisodeRow>& rows) {
  std::map<std::pair<std::string, std::string>, std::vector<const EpisodeRow*>> groups;
  for (const auto& r : rows) groups[{r.map, r.method}].push_back(&r);
  std::vector<MechanismRow> out;
  for (const auto& [key, group] : groups) out.push_back(pool(group));
  return out;
}

}  // namespace cdp
