#include "cdp/study/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "cdp/planning/seeker_settings.hpp"
#include "cdp/util/text.hpp"

namespace cdp {

namespace {

std::invalid_argument bad_value(const std::string& axis, const std::string& value,
                                const std::string& expected) {
  return std::invalid_argument("sweep axis " + axis + ": bad value '" + value + "' (expected " +
                               expected + ")");
}

double number(const std::string& axis, const std::string& value, double lo, double hi) {
  double v = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || end != value.data() + value.size() || value.empty() ||
      !(v >= lo && v <= hi)) {
    std::ostringstream range;
    range << "a number in [" << lo << ", " << hi << "]";
    throw bad_value(axis, value, range.str());
  }
  return v;
}

int integer(const std::string& axis, const std::string& value, int lo, int hi) {
  const double v = number(axis, value, lo, hi);
  if (v != std::floor(v)) throw bad_value(axis, value, "an integer");
  return static_cast<int>(v);
}

// A seeker setting, read by its codec (cdp/planning/seeker_settings.hpp), so that a sweep takes
// what the command line, a room and a log take; the axis is the flag's name without "--".
void set_seeker(SweepSettings& s, std::string_view flag, const std::string& value) {
  const SeekerSetting& setting = *seeker_setting_by_flag(flag);
  SettingValue v;
  if (setting_from_text(setting, value, v))
    throw bad_value(std::string(flag.substr(2)), value, setting_expects(setting));
  setting.set(s.seeker, v);
}

void apply_lambda(SweepSettings& s, const std::string& value) {
  const std::size_t colon = value.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    set_seeker(s, "--lambda-cdp", value.substr(0, colon));
    set_seeker(s, "--lambda-task", value.substr(colon + 1));
  } catch (const std::invalid_argument&) {
    throw bad_value("lambda", value, "lambda1:lambda2, two numbers in [0, 1e6], e.g. 1:0.5");
  }
}

// One setter per axis: the whole meaning of an axis's value is here.
using Setter = void (*)(SweepSettings&, const std::string&);
const std::vector<std::pair<std::string, Setter>>& setters() {
  static const std::vector<std::pair<std::string, Setter>> table{
      {"angle",
       [](SweepSettings& s, const std::string& v) {
         s.rules.view_angle_degrees = number("angle", v, 1, 360);
       }},
      {"range",
       [](SweepSettings& s, const std::string& v) {
         s.rules.view_range_cells =
             v == "unlimited" ? kUnlimitedRange : number("range", v, 1, kUnlimitedRange);
       }},
      {"catch",
       [](SweepSettings& s, const std::string& v) { s.rules.catch_rule = parse_catch_rule(v); }},
      {"evasion",
       [](SweepSettings& s, const std::string& v) { s.rules.evasion = parse_evasion_rule(v); }},
      {"noise",
       [](SweepSettings& s, const std::string& v) {
         s.design.observation_noise = number("noise", v, 0, 1);
       }},
      {"likelihood",
       [](SweepSettings& s, const std::string& v) { set_seeker(s, "--likelihood", v); }},
      {"lambda", apply_lambda},
      {"theta", [](SweepSettings& s,
                   const std::string& v) { s.theta = integer("theta", v, 1, kActionCount); }},
      {"cone-penalty",
       [](SweepSettings& s, const std::string& v) { set_seeker(s, "--cone-penalty", v); }},
      {"horizon", [](SweepSettings& s, const std::string& v) { set_seeker(s, "--horizon", v); }},
      {"explore-ties",
       [](SweepSettings& s, const std::string& v) { set_seeker(s, "--explore-ties", v); }},
      {"hider-switch",
       [](SweepSettings& s, const std::string& v) {
         s.design.hider.switch_probability = number("hider-switch", v, 0, 1);
       }},
      {"hider-random",
       [](SweepSettings& s, const std::string& v) {
         s.design.hider.random_moves = number("hider-random", v, 0, 1);
       }},
  };
  return table;
}

}  // namespace

std::string sweep_settings_json(const SweepSettings& s) {
  const nlohmann::json j = {{"rules", nlohmann::json::parse(rules_json(s.rules))},
                            {"seeker", nlohmann::json::parse(seeker_config_json(s.seeker))},
                            {"theta", s.theta},
                            {"design", nlohmann::json::parse(episode_design_json(s.design))}};
  return j.dump();
}

const std::vector<std::string>& sweep_axis_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [name, set] : setters()) out.push_back(name);
    return out;
  }();
  return names;
}

void apply_axis(SweepSettings& s, const std::string& name, const std::string& value) {
  for (const auto& [axis, set] : setters()) {
    if (axis != name) continue;
    try {
      set(s, value);
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      if (what.rfind("sweep axis", 0) == 0) throw;
      throw bad_value(name, value, what);
    }
    return;
  }
  throw std::invalid_argument("no sweep axis '" + name +
                              "' (the axes are: " + join(sweep_axis_names(), ", ") + ")");
}

SweepAxis parse_sweep_axis(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw std::invalid_argument("sweep axis '" + text +
                                "': expected name=value,value,... as in angle=90,120");
  }
  if (text.back() == ',')
    throw std::invalid_argument("sweep axis '" + text + "': an empty value (a trailing comma)");
  SweepAxis axis{text.substr(0, eq), {}};
  std::stringstream values(text.substr(eq + 1));
  for (std::string v; std::getline(values, v, ',');) {
    if (v.empty()) throw std::invalid_argument("sweep axis '" + text + "': an empty value");
    if (std::find(axis.values.begin(), axis.values.end(), v) != axis.values.end()) {
      throw std::invalid_argument("sweep axis '" + text + "': value '" + v + "' given twice");
    }
    SweepSettings check;
    apply_axis(check, axis.name, v);
    axis.values.push_back(v);
  }
  return axis;
}

SweepSpec default_sweep_spec() {
  SweepSpec spec;
  spec.grid = {{"angle", {"90", "120", "180"}}, {"range", {"8", "12", "unlimited"}}};
  spec.vary = {
      {"catch", {"same-cell-or-swap"}}, {"evasion", {"anywhere"}},    {"noise", {"0.1"}},
      {"likelihood", {"action"}},       {"lambda", {"0.5:1", "2:1"}}, {"theta", {"5"}},
      {"cone-penalty", {"0"}},          {"hider-switch", {"0.05"}},   {"hider-random", {"0.1"}}};
  return spec;
}

std::string SweepCell::column_label() const { return join(grid_values, "/"); }

std::vector<SweepCell> make_sweep_cells(const SweepSpec& spec, const SweepSettings& base) {
  // An axis given twice, or both crossed and varied, would set one choice twice and label the
  // cell with a value it does not run.
  std::set<std::string> named;
  for (const auto* list : {&spec.grid, &spec.vary}) {
    for (const SweepAxis& axis : *list) {
      if (!named.insert(axis.name).second) {
        throw std::invalid_argument("sweep axis " + axis.name +
                                    " given twice (in --grid and --vary together)");
      }
    }
  }
  // The grid's combinations, the first axis slowest.
  std::vector<std::vector<std::string>> combos{{}};
  for (const SweepAxis& axis : spec.grid) {
    std::vector<std::vector<std::string>> next;
    for (const auto& c : combos) {
      for (const auto& v : axis.values) {
        next.push_back(c);
        next.back().push_back(v);
      }
    }
    combos = std::move(next);
  }
  // The variants: base, then each vary value that changes the base.
  std::vector<std::pair<std::string, std::string>> variants{{"", ""}};
  for (const SweepAxis& axis : spec.vary) {
    for (const auto& v : axis.values) {
      SweepSettings s = base;
      apply_axis(s, axis.name, v);
      if (sweep_settings_json(s) != sweep_settings_json(base)) variants.emplace_back(axis.name, v);
    }
  }
  std::vector<SweepCell> cells;
  for (const auto& [axis, value] : variants) {
    for (const auto& combo : combos) {
      SweepCell c;
      c.id = static_cast<int>(cells.size());
      c.grid_values = combo;
      c.variant = axis.empty() ? "base" : axis + "=" + value;
      c.settings = base;
      for (std::size_t k = 0; k < combo.size(); ++k)
        apply_axis(c.settings, spec.grid[k].name, combo[k]);
      if (!axis.empty()) apply_axis(c.settings, axis, value);
      cells.push_back(std::move(c));
    }
  }
  return cells;
}

std::vector<SweepResult> summarize_sweep(const std::vector<SweepCell>& cells,
                                         const std::vector<std::vector<EpisodeRow>>& rows_by_cell,
                                         const BootstrapOptions& bootstrap) {
  std::vector<SweepResult> out;
  for (const SweepCell& cell : cells) {
    const auto& rows = rows_by_cell.at(static_cast<std::size_t>(cell.id));
    std::map<std::string, std::vector<const EpisodeRow*>> by_map;
    for (const auto& r : rows) by_map[r.map].push_back(&r);
    const std::vector<PairedDifference> paired = paired_differences(rows, "cdp", bootstrap);
    for (const auto& [map, group] : by_map) {
      SweepResult res;
      res.cell = cell.id;
      res.map = map;
      for (const auto& d : paired) {
        if (d.map == map && d.baseline == "distance" && d.strategy < 0) res.paired = d;
      }
      int cdp = 0, distance = 0, cdp_caught = 0, distance_caught = 0, sightings = 0;
      for (const EpisodeRow* r : group) {
        if (r->method == "cdp") {
          ++cdp;
          cdp_caught += r->result.caught;
          sightings += r->result.sightings;
        } else if (r->method == "distance") {
          ++distance;
          distance_caught += r->result.caught;
        }
      }
      res.cdp_sightings = cdp ? static_cast<double>(sightings) / cdp : 0;
      res.cdp_catch_rate = cdp ? static_cast<double>(cdp_caught) / cdp : 0;
      res.distance_catch_rate = distance ? static_cast<double>(distance_caught) / distance : 0;
      out.push_back(std::move(res));
    }
  }
  return out;
}

}  // namespace cdp
