#include "cdp/io/decision_case.hpp"

#include <cmath>
#include <stdexcept>

#include "cdp/inference/environment.hpp"

namespace cdp {

namespace {

constexpr const char* kFormat = "cdp-decision-case";
constexpr int kVersion = 1;

nlohmann::json pose_json(const Pose& p) {
  return {
      {"row", p.cell.row}, {"col", p.cell.col}, {"heading", std::string(heading_name(p.heading))}};
}

[[noreturn]] void wrong(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field + ": " + what);
}

const nlohmann::json& field(const nlohmann::json& j, const std::string& name) {
  const auto it = j.find(name);
  if (it == j.end()) wrong(name, "missing");
  return *it;
}

int int_field(const nlohmann::json& j, const std::string& name, const std::string& path) {
  const nlohmann::json& v = field(j, name);
  if (!v.is_number_integer()) wrong(path + name, "must be an integer");
  return v.get<int>();
}

std::string string_field(const nlohmann::json& j, const std::string& name) {
  const nlohmann::json& v = field(j, name);
  if (!v.is_string()) wrong(name, "must be a string");
  return v.get<std::string>();
}

Pose pose_from(const nlohmann::json& j, const std::string& name) {
  if (!j.is_object()) wrong(name, "must be an object with row, col and heading");
  Pose p;
  p.cell.row = int_field(j, "row", name + ".");
  p.cell.col = int_field(j, "col", name + ".");
  const auto h = j.find("heading");
  if (h == j.end() || !h->is_string()) wrong(name + ".heading", "must be a heading name");
  const auto heading = parse_heading(h->get<std::string>());
  if (!heading) wrong(name + ".heading", "\"" + h->get<std::string>() + "\" is not a heading");
  p.heading = *heading;
  return p;
}

Action action_from(const nlohmann::json& j, const std::string& name) {
  const auto a = j.is_string() ? parse_action(j.get<std::string>()) : std::nullopt;
  if (!a) wrong(name, "must be an action (stay, E, NE, N, NW, W, SW, S, SE)");
  return *a;
}

}  // namespace

nlohmann::json decision_case_json(const DecisionCase& c) {
  nlohmann::json j = {{"format", kFormat},
                      {"version", kVersion},
                      {"map", c.map},
                      {"rules", nlohmann::json::parse(rules_json(c.rules))},
                      {"theta", c.theta},
                      {"method", c.method},
                      {"config", nlohmann::json::parse(seeker_config_json(c.config))},
                      {"room", c.room},
                      {"step", c.step},
                      {"seeker", pose_json(c.seeker)},
                      {"hider", pose_json(c.hider)},
                      {"strategies", c.strategies},
                      {"belief", c.belief}};
  j["previous_hider"] = c.previous_hider ? pose_json(*c.previous_hider) : nlohmann::json(nullptr);
  j["plan"] = {{"action", std::string(action_name(c.action))},
               {"strategy", c.strategy},
               {"cost", std::isfinite(c.cost) ? nlohmann::json(c.cost) : nlohmann::json(nullptr)}};
  return j;
}

DecisionCase decision_case_from_json(const nlohmann::json& j) {
  if (!j.is_object()) wrong("the case", "must be a JSON object");
  if (string_field(j, "format") != kFormat)
    wrong("format", std::string("must be \"") + kFormat + "\"");
  if (int_field(j, "version", "") != kVersion) wrong("version", "must be 1");
  DecisionCase c;
  c.map = string_field(j, "map");
  c.rules = rules_from_json(field(j, "rules").dump());
  c.theta = int_field(j, "theta", "");
  c.method = string_field(j, "method");
  if (c.method == "random") wrong("method", "random does not plan: cdp, distance or cdp-watch");
  try {
    c.config = seeker_config_from_json(field(j, "config").dump());
    apply_method(c.method, c.config);
  } catch (const std::invalid_argument& e) {
    wrong("config", e.what());
  }
  c.room = j.contains("room") && j["room"].is_string() ? j["room"].get<std::string>() : "";
  c.step = int_field(j, "step", "");
  c.seeker = pose_from(field(j, "seeker"), "seeker");
  c.hider = pose_from(field(j, "hider"), "hider");
  const nlohmann::json& names = field(j, "strategies");
  const nlohmann::json& belief = field(j, "belief");
  if (!names.is_array() || names.empty()) wrong("strategies", "must be a list of names");
  for (const auto& n : names) {
    if (!n.is_string()) wrong("strategies", "must be a list of names");
    c.strategies.push_back(n.get<std::string>());
  }
  if (!belief.is_array() || belief.size() != names.size()) {
    wrong("belief", std::to_string(belief.is_array() ? belief.size() : 0) + " numbers for " +
                        std::to_string(names.size()) + " strategies");
  }
  for (const auto& p : belief) {
    if (!p.is_number() || p.get<double>() < 0 || p.get<double>() > 1)
      wrong("belief", "must hold probabilities between 0 and 1");
    c.belief.push_back(p.get<double>());
  }
  if (j.contains("previous_hider") && !j["previous_hider"].is_null())
    c.previous_hider = pose_from(j["previous_hider"], "previous_hider");
  const nlohmann::json& plan = field(j, "plan");
  if (!plan.is_object()) wrong("plan", "must be an object with action, strategy and cost");
  c.action = action_from(field(plan, "action"), "plan.action");
  const nlohmann::json& strategy = field(plan, "strategy");
  if (!strategy.is_string()) wrong("plan.strategy", "must be a strategy's name");
  c.strategy = strategy.get<std::string>();
  const nlohmann::json& cost = field(plan, "cost");
  if (!cost.is_number() && !cost.is_null()) wrong("plan.cost", "must be a number or null");
  c.cost = cost.is_null() ? INFINITY : cost.get<double>();
  return c;
}

Plan replan(const Environment& env, const DecisionCase& c) {
  const World& w = *env.world;
  if (w.map().name != c.map)
    throw std::invalid_argument("the case is on the map " + c.map + ", not " + w.map().name);
  const PolicyBank& bank = *env.bank;
  if (bank.size() != static_cast<int>(c.strategies.size()))
    throw std::invalid_argument("the case has " + std::to_string(c.strategies.size()) +
                                " strategies, the map's bank " + std::to_string(bank.size()));
  for (int i = 0; i < bank.size(); ++i) {
    if (bank.strategy(i).name() != c.strategies[static_cast<std::size_t>(i)])
      throw std::invalid_argument("strategies: \"" + c.strategies[static_cast<std::size_t>(i)] +
                                  "\" is not the bank's strategy " + std::to_string(i) + " (" +
                                  bank.strategy(i).name() + ")");
  }
  for (const Pose* p : {&c.seeker, &c.hider}) {
    if (!w.playable(p->cell))
      throw std::invalid_argument("the " + std::string(p == &c.seeker ? "seeker" : "hider") +
                                  "'s cell is not playable on " + c.map);
  }
  Eigen::VectorXd belief(bank.size());
  for (int i = 0; i < bank.size(); ++i) belief(i) = c.belief[static_cast<std::size_t>(i)];
  return search(RhpPlanner(bank, *env.cdp, c.config.rhp), c.config.search, c.seeker, c.hider,
                belief);
}

}  // namespace cdp
