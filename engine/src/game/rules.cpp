#include "cdp/game/rules.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cdp/world/world.hpp"

namespace cdp {

Rules project_rules() { return Rules{}; }

Rules paper_rules() {
  Rules r;
  r.catch_rule = CatchRule::SameCell;
  r.evasion = EvasionRule::OnTheWay;
  r.view_range_cells = kUnlimitedRange;
  return r;
}

const std::vector<std::string>& rule_set_names() {
  static const std::vector<std::string> names{"project", "paper"};
  return names;
}

Rules rules_named(std::string_view name) {
  if (name == "project") return project_rules();
  if (name == "paper") return paper_rules();
  throw std::invalid_argument("no rule set '" + std::string(name) +
                              "' (the rule sets are: project, paper)");
}

std::string_view catch_rule_name(CatchRule r) {
  return r == CatchRule::SameCell ? "same-cell" : "same-cell-or-swap";
}

std::string_view evasion_rule_name(EvasionRule r) {
  return r == EvasionRule::OnTheWay ? "on-the-way" : "anywhere";
}

CatchRule parse_catch_rule(std::string_view name) {
  if (name == "same-cell") return CatchRule::SameCell;
  if (name == "same-cell-or-swap") return CatchRule::SameCellOrSwap;
  throw std::invalid_argument("no catch rule '" + std::string(name) +
                              "' (choices: same-cell, same-cell-or-swap)");
}

EvasionRule parse_evasion_rule(std::string_view name) {
  if (name == "on-the-way") return EvasionRule::OnTheWay;
  if (name == "anywhere") return EvasionRule::Anywhere;
  throw std::invalid_argument("no evasion rule '" + std::string(name) +
                              "' (choices: anywhere, on-the-way)");
}

FieldOfView view_under(const Rules& rules, const FieldOfView& map_view) {
  FieldOfView v = map_view;
  if (rules.view_angle_degrees) v.angle_degrees = *rules.view_angle_degrees;
  if (rules.view_range_cells) v.range_cells = *rules.view_range_cells;
  return v;
}

Pose observed_pose(const World& world, double noise, const Pose& truth, Cell observer, Rng& rng) {
  if (!(noise > 0) || rng.uniform01() >= noise) return truth;
  const int node = world.node_of(truth.cell);
  const int* next = world.neighbors(node);
  int moves[kActionCount];
  int count = 0;
  for (Action a : kAllActions) {
    const int to = next[static_cast<std::size_t>(a)];
    if (is_move(a) && to >= 0 && world.cell_of(to) != observer) moves[count++] = to;
  }
  if (count == 0) return truth;  // a cell with no way out: nowhere to be mistaken for
  return Pose{world.cell_of(moves[rng.uniform_int(0, count - 1)]), truth.heading};
}

std::string rules_json(const Rules& r) {
  nlohmann::json j = {{"catch", std::string(catch_rule_name(r.catch_rule))},
                      {"evasion", std::string(evasion_rule_name(r.evasion))}};
  j["view_angle"] =
      r.view_angle_degrees ? nlohmann::json(*r.view_angle_degrees) : nlohmann::json("map");
  if (!r.view_range_cells) {
    j["view_range"] = "map";
  } else if (*r.view_range_cells >= kUnlimitedRange) {
    j["view_range"] = "unlimited";
  } else {
    j["view_range"] = *r.view_range_cells;
  }
  return j.dump();
}

Rules rules_from_json(const std::string& json) {
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, false);
  if (!j.is_object()) throw std::invalid_argument("rules: not a JSON object");
  Rules r;
  for (const auto& item : j.items()) {
    // Copied, not bound: clang's C++20 does not let a lambda capture a structured binding.
    const std::string key = item.key();
    const nlohmann::json& value = item.value();
    const auto number_or = [&](std::string_view word) -> std::optional<double> {
      if (value.is_string() && value.get<std::string>() == "map") return std::nullopt;
      if (!word.empty() && value.is_string() && value.get<std::string>() == word)
        return kUnlimitedRange;
      if (value.is_number() && value.get<double>() > 0) return value.get<double>();
      throw std::invalid_argument("rules." + key + ": must be a number above 0 or \"map\"" +
                                  (word.empty() ? "" : " or \"" + std::string(word) + "\""));
    };
    const auto name = [&] {
      if (!value.is_string()) throw std::invalid_argument("rules." + key + ": must be a name");
      return value.get<std::string>();
    };
    if (key == "catch") {
      r.catch_rule = parse_catch_rule(name());
    } else if (key == "evasion") {
      r.evasion = parse_evasion_rule(name());
    } else if (key == "view_angle") {
      r.view_angle_degrees = number_or("");
    } else if (key == "view_range") {
      r.view_range_cells = number_or("unlimited");
    } else {
      throw std::invalid_argument("rules." + key + ": unknown field");
    }
  }
  return r;
}

}  // namespace cdp
