#include "cdp/study/mechanism.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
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

std::string fixed(const std::optional<double>& v, int decimals, const char* none = "-") {
  if (!v) return none;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, *v);
  return buf;
}

// The changed share's cell: n/a where the method has no CDP term to change anything.
std::string changed_cell(const MechanismRow& m) {
  return plans_with_cdp_term(m.method) ? fixed(m.changed_share, 3) : "n/a";
}

std::string drop_cell(const std::optional<double>& drop, int count) {
  return fixed(drop, 3) + " (" + std::to_string(count) + ")";
}

const char* kIntroduction =
    "One row per map and seeker method, pooled over every hider strategy and episode. "
    "*plans*: planning decisions (steps on which the seeker saw the hider and planned). "
    "*changed*: the share of those plans whose first action differs from the one Baseline 2's "
    "planner (the same settings without the CDP term) chooses on the same state (the seeker's "
    "pose, the observed hider pose, the belief after the update); n/a for the methods without "
    "the CDP term. *sightings / episode*: steps on which the seeker saw the hider, per episode. "
    "*unseen*: the share of sightings made while the hider could not see the seeker. *entropy "
    "drop at CDPs* and *elsewhere*: the mean, per sighting whose observed hider cell is a "
    "Critical Decision Point or not, of the belief's entropy before the seeker's step minus "
    "after it, in nats (the number of such sightings in brackets; the step includes the "
    "belief's transition, which raises the entropy a little when the belief allows switching). "
    "*identified*: the share of episodes whose belief settled on the hider's strategy, and the "
    "mean and median step from which it did, over those episodes.\n";

}  // namespace

std::vector<MechanismRow> mechanism_rows(const std::vector<EpisodeRow>& rows) {
  std::map<std::pair<std::string, std::string>, std::vector<const EpisodeRow*>> groups;
  for (const auto& r : rows) groups[{r.map, r.method}].push_back(&r);
  std::vector<MechanismRow> out;
  for (const auto& [key, group] : groups) out.push_back(pool(group));
  return out;
}

std::string mechanism_markdown(const std::vector<MechanismRow>& rows) {
  std::ostringstream md;
  md << "# The mechanism: what the CDP term changes and what the seeker learns\n\n"
     << kIntroduction << "\n"
     << "| map | method | episodes | plans | changed | sightings / episode | unseen | "
        "entropy drop at CDPs | entropy drop elsewhere | identified | mean identified step | "
        "median identified step |\n"
     << "|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n";
  for (const auto& m : rows) {
    md << "| " << m.map << " | " << m.method << " | " << m.episodes << " | " << m.plans << " | "
       << changed_cell(m) << " | " << fixed(m.sightings_per_episode, 2) << " | "
       << fixed(m.unseen_share, 3) << " | " << drop_cell(m.cdp_entropy_drop, m.cdp_sightings)
       << " | " << drop_cell(m.other_entropy_drop, m.other_sightings) << " | "
       << fixed(m.identified_rate, 3) << " | " << fixed(m.mean_identified_step, 2) << " | "
       << fixed(m.median_identified_step, 1) << " |\n";
  }
  return md.str();
}

std::string mechanism_json(const std::vector<MechanismRow>& rows) {
  const auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  nlohmann::json list = nlohmann::json::array();
  for (const auto& m : rows) {
    list.push_back({{"map", m.map},
                    {"method", m.method},
                    {"episodes", m.episodes},
                    {"plans", m.plans},
                    {"changed_plans", m.changed_plans},
                    {"changed_share", opt(m.changed_share)},
                    {"sightings", m.sightings},
                    {"sightings_per_episode", m.sightings_per_episode},
                    {"unseen_share", opt(m.unseen_share)},
                    {"cdp_sightings", m.cdp_sightings},
                    {"cdp_entropy_drop", opt(m.cdp_entropy_drop)},
                    {"other_sightings", m.other_sightings},
                    {"other_entropy_drop", opt(m.other_entropy_drop)},
                    {"identified_rate", m.identified_rate},
                    {"mean_identified_step", opt(m.mean_identified_step)},
                    {"median_identified_step", opt(m.median_identified_step)}});
  }
  return list.dump(2);
}

}  // namespace cdp
