// cdp-sim plan --case FILE: a decision the server exported (the inspector's "Export case") made
// again from its inputs, printed as the inspector shows it, with a subtree of the literal tree;
// the exit code says whether the decision is still the one the case holds, so that a case is a
// test (tests/sim/CMakeLists.txt runs the cases of tests/cases/).

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "cdp/io/decision_case.hpp"
#include "cdp/io/map_file.hpp"
#include "commands.hpp"

namespace cdp::sim {

namespace {

DecisionCase read_case(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(file + ": cannot be read");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) throw std::invalid_argument(file + ": not JSON");
  try {
    return decision_case_from_json(j);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file + ": " + e.what());
  }
}

std::vector<Action> parse_path(const std::string& text) {
  std::vector<Action> path;
  std::stringstream in(text);
  for (std::string name; std::getline(in, name, ',');) {
    const auto a = parse_action(name);
    if (!a) throw std::invalid_argument("--open: \"" + name + "\" is not an action");
    path.push_back(*a);
  }
  return path;
}

}  // namespace

int plan_case(const std::filesystem::path& maps_dir, const PlanCaseOptions& o) {
  const DecisionCase c = read_case(o.case_file);
  PolicyBankConfig bank;
  bank.rules = c.rules;
  const auto env = Environment::build(load_map_file(resolve_map(c.map, maps_dir)), bank, c.theta);
  const Plan plan = replan(*env, c);
  Eigen::VectorXd belief(static_cast<int>(c.belief.size()));
  for (std::size_t i = 0; i < c.belief.size(); ++i) belief(static_cast<int>(i)) = c.belief[i];
  std::printf("case: %s step %d on %s, seeker %s (D = %d)\n",
              c.room.empty() ? "a decision" : ("room " + c.room).c_str(), c.step, c.map.c_str(),
              c.method.c_str(), c.config.rhp.horizon);
  for (std::size_t i = 0; i < c.strategies.size(); ++i)
    std::printf("  belief %-22s %.4f\n", c.strategies[i].c_str(), c.belief[i]);
  print_plan(*env, plan, belief, c.config);
  std::printf("\nthe literal tree at %s:\n", o.open.empty() ? "the root" : o.open.c_str());
  const RhpPlanner planner(*env->bank, *env->cdp, c.config.rhp);
  print_subtree(*env, planner.subtree(c.seeker, c.hider, belief,
                                      SubtreeQuery{parse_path(o.open), o.depth, o.max_nodes}));
  const std::string strategy = env->bank->strategy(plan.strategy).name();
  const bool same =
      plan.action == c.action && strategy == c.strategy &&
      (plan.cost == c.cost || std::abs(plan.cost - c.cost) <= 1e-9 * std::abs(c.cost));
  std::printf("\n%s: %s, strategy %s, cost %.6g", same ? "the case's plan" : "the plan differs",
              std::string(action_name(plan.action)).c_str(), strategy.c_str(), plan.cost);
  if (!same) {
    std::printf(" (the case holds %s, strategy %s, cost %.6g)",
                std::string(action_name(c.action)).c_str(), c.strategy.c_str(), c.cost);
  }
  std::printf("\n");
  return same ? 0 : kPlanDiffers;
}

}  // namespace cdp::sim
