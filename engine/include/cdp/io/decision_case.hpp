#pragma once
// A decision of the seeker as a file (the planner debugger's "case", docs/method.md): everything
// a planning decision is made from (the map, the rules, the seeker's method and settings, the
// two poses, the belief) and the plan that was made, so that `cdp-sim plan --case FILE` makes it
// again and a surprising decision becomes a test. A decision is deterministic given these.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cdp/game/rules.hpp"
#include "cdp/inference/environment.hpp"
#include "cdp/planning/seekers.hpp"

namespace cdp {

struct DecisionCase {
  std::string map;  // the map's name: the file <map>.yaml of a maps folder
  Rules rules;
  int theta = kPaperTheta;
  std::string method = "cdp";  // a planning method: cdp, distance, cdp-watch
  SeekerConfig config;         // every setting, the method's applied
  std::string room;            // where it was taken, for the reader ("" when made by hand)
  int step = 0;                // the step whose state it planned from
  Pose seeker;
  Pose hider;                           // as the seeker observed it
  std::vector<std::string> strategies;  // the bank's names, in the belief's order
  std::vector<double> belief;           // after the step's update: what the plan used
  // The seeker's memory besides the belief: the hider's pose it saw the step before (what the
  // belief's update moved from), none when it did not see it. Not an input of the plan.
  std::optional<Pose> previous_hider;
  // The plan that was made.
  Action action = Action::Stay;
  std::string strategy;
  double cost = 0;
};

nlohmann::json decision_case_json(const DecisionCase& c);
// Throws std::invalid_argument naming the field and what was wrong: "belief: 6 numbers for 7
// strategies", "seeker.heading: \"up\" is not a heading".
DecisionCase decision_case_from_json(const nlohmann::json& j);

// The case's plan made again on `env` (built from the case's map, rules and theta). Throws
// std::invalid_argument when the environment is not the case's: another map, or another bank.
Plan replan(const Environment& env, const DecisionCase& c);

}  // namespace cdp
