#include "report/mechanism.hpp"

#include <nlohmann/json.hpp>
#include <sstream>

#include "report/format.hpp"

namespace cdp::report {

namespace {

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
  nlohmann::json list = nlohmann::json::array();
  for (const auto& m : rows) {
    list.push_back({{"map", m.map},
                    {"method", m.method},
                    {"episodes", m.episodes},
                    {"plans", m.plans},
                    {"changed_plans", m.changed_plans},
                    {"changed_share", json_or_null(m.changed_share)},
                    {"sightings", m.sightings},
                    {"sightings_per_episode", m.sightings_per_episode},
                    {"unseen_share", json_or_null(m.unseen_share)},
                    {"cdp_sightings", m.cdp_sightings},
                    {"cdp_entropy_drop", json_or_null(m.cdp_entropy_drop)},
                    {"other_sightings", m.other_sightings},
                    {"other_entropy_drop", json_or_null(m.other_entropy_drop)},
                    {"identified_rate", m.identified_rate},
                    {"mean_identified_step", json_or_null(m.mean_identified_step)},
                    {"median_identified_step", json_or_null(m.median_identified_step)}});
  }
  return list.dump(2);
}

}  // namespace cdp::report
