#include "cdp/session/decision_questions.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "cdp/io/decision_case.hpp"

namespace cdp::session {

using nlohmann::json;

namespace {

Eigen::VectorXd belief_vector(const std::vector<double>& b) {
  return Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(b.size()));
}

RhpPlanner planner_of(const DecisionMaker& maker, const SeekerConfig& config) {
  return RhpPlanner(*maker.env->bank, *maker.env->cdp, config.rhp);
}

Plan replan(const DecisionMaker& maker, const SeekerConfig& config, const DecisionInputs& d) {
  return search(planner_of(maker, config), config.search, d.seeker, *d.hider,
                belief_vector(d.belief));
}

json open_node(const DecisionMaker& maker, const Question& q, const DecisionInputs& d) {
  const auto start = std::chrono::steady_clock::now();
  const Subtree tree =
      planner_of(maker, maker.config).subtree(d.seeker, *d.hider, belief_vector(d.belief), q.open);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return subtree_message(q, tree, ms);
}

// The two first actions (the maker's and the what-if's), each scored under both settings: its
// best branch under the strategy each one's plan chose.
json what_if(const DecisionMaker& maker, const Question& q, const DecisionInputs& d) {
  SeekerConfig other = maker.config;
  apply_seeker_settings(SeekerSettings{q.seeker}, other);
  const std::string method = q.method.value_or(maker.method);
  apply_method(method, other);
  const Plan own_plan = replan(maker, maker.config, d);
  const Plan other_plan = replan(maker, other, d);
  const PolicyBank& bank = *maker.env->bank;
  const auto side = [&](const SeekerConfig& config, const Plan& plan, Action a) {
    const Subtree t =
        planner_of(maker, config).subtree(d.seeker, *d.hider, belief_vector(d.belief), {{a}, 0, 1});
    const SubtreeBranch& b = t.nodes.front().strategies[static_cast<std::size_t>(plan.strategy)];
    return WhatIfSide{bank.strategy(plan.strategy).name(), b.cost, b.best};
  };
  std::vector<WhatIfRow> rows;
  for (Action a : {own_plan.action, other_plan.action}) {
    if (!rows.empty() && rows.front().action == a) continue;
    rows.push_back({a, side(maker.config, own_plan, a), side(other, other_plan, a)});
  }
  return what_if_message(q, method, seeker_config_json(other), plan_view(other_plan, bank), rows);
}

json decision_case(const DecisionMaker& maker, const Question& q, const DecisionInputs& d) {
  const Environment& env = *maker.env;
  const Plan plan = replan(maker, maker.config, d);
  DecisionCase c;
  c.map = env.world->map().name;
  c.rules = env.rules();
  c.theta = env.cdp->theta();
  c.method = maker.method;
  c.config = maker.config;
  c.room = maker.room;
  c.step = q.step;
  c.seeker = d.seeker;
  c.hider = *d.hider;
  for (int i = 0; i < env.bank->size(); ++i) c.strategies.push_back(env.bank->strategy(i).name());
  c.belief = d.belief;
  c.previous_hider = d.previous_hider;
  c.action = plan.action;
  c.strategy = env.bank->strategy(plan.strategy).name();
  c.cost = plan.cost;
  return case_message(q, decision_case_json(c));
}

json with_id(json error, int id) {
  error["id"] = id;  // so that the inspector knows which question it answers
  return error;
}

}  // namespace

void DecisionTimeline::record(DecisionInputs d) {
  if (!decisions_.empty()) d.previous_hider = decisions_.back().hider;
  decisions_.push_back(std::move(d));
}

std::variant<DecisionInputs, json> DecisionTimeline::find(const Question& q) const {
  const auto it = std::find_if(decisions_.begin(), decisions_.end(),
                               [&](const DecisionInputs& d) { return d.step == q.step; });
  if (it != decisions_.end() && it->mode == "plan" && it->hider) return *it;
  const std::string why = it == decisions_.end()
                              ? "step " + std::to_string(q.step) + " has not been played"
                              : "the seeker did not plan at step " + std::to_string(q.step) +
                                    " (it decided by " + it->mode + ")";
  return with_id(error_message(ErrorCode::NoDecision, why), q.id);
}

json answer_question(const DecisionMaker& maker, const Question& q, const DecisionInputs& d) {
  try {
    switch (q.kind) {
      case QuestionKind::Decision:
        return decision_message(q, d.seeker, *d.hider, d.belief, d.planning_ms,
                                plan_view(replan(maker, maker.config, d), *maker.env->bank));
      case QuestionKind::Open:
        return open_node(maker, q, d);
      case QuestionKind::WhatIf:
        return what_if(maker, q, d);
      case QuestionKind::Case:
        return decision_case(maker, q, d);
    }
  } catch (const std::invalid_argument& e) {
    // A path into a wall, a depth past the horizon, a setting the planner refuses: the question's
    // fault, named, with its id.
    return with_id(error_message(ErrorCode::BadField, e.what()), q.id);
  }
  return with_id(error_message(ErrorCode::Internal, "an unknown question"), q.id);
}

Action baseline_action(const DecisionMaker& maker, const Pose& seeker, const Pose& hider,
                       const std::vector<double>& belief) {
  SeekerConfig b2 = maker.config;
  apply_method("distance", b2);
  return planner_of(maker, b2).search_merged(seeker, hider, belief_vector(belief)).action;
}

}  // namespace cdp::session
