// The method's settings on the command line, shared by play and experiment.

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

#include "cdp/planning/seeker_settings.hpp"
#include "commands.hpp"

namespace cdp::sim {

// Every seeker setting with a flag (cdp/planning/seeker_settings.hpp), read by its codec so that
// the command line takes what a room request and a log take, and theta, which is the CDP map's.
void add_method_options(CLI::App& c, MethodOptions& o) {
  for (const SeekerSetting& s : seeker_settings()) {
    if (s.flag.empty()) continue;
    const std::string flag(s.flag);
    std::string help(s.help);
    help += " (" + setting_expects(s) + ")";
    c.add_option_function<std::string>(
         flag,
         [&s, &o, flag](const std::string& text) {
           SettingValue v;
           if (auto e = setting_from_text(s, text, v)) throw CLI::ValidationError(flag, *e);
           s.set(o.seeker, v);
         },
         help)
        ->type_name(s.kind == SettingKind::Integer  ? "INT"
                    : s.kind == SettingKind::Number ? "FLOAT"
                                                    : "TEXT")
        ->default_str(setting_text(s.get(o.seeker)));
  }
  c.add_option("--theta", o.theta, "Eq. 1's divergence threshold (the paper: 4)")
      ->check(CLI::Range(1, kActionCount))
      ->capture_default_str();
}

void add_study_options(CLI::App& c, StudyOptions& o) {
  c.add_option(
       "--rules", o.rules,
       "The rule set: paper (the paper's words, docs/game.md) or project (the game server's)")
      ->check(CLI::IsMember(rule_set_names()))
      ->capture_default_str();
  c.add_option("--catch", o.catch_rule,
               "Override the rule set's catch: same-cell or same-cell-or-swap")
      ->check(CLI::IsMember({"same-cell", "same-cell-or-swap"}));
  c.add_option("--evasion", o.evasion,
               "Override the rule set's evasion: anywhere or on-the-way (not at the spot)")
      ->check(CLI::IsMember({"anywhere", "on-the-way"}));
  c.add_option("--view-angle", o.view_angle,
               "Override the field of view's angle, degrees in (0, 360], or 'map'");
  c.add_option("--view-range", o.view_range,
               "Override the field of view's range: cells, 'unlimited' or 'map'");
  c.add_option(
       "--noise", o.noise,
       "Observation noise: the probability that an observed pose is one cell off (0: exact)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  c.add_option("--starts", o.starts,
               "Where starts are drawn: map (the whole playable area) or spawn (the map's areas)")
      ->check(CLI::IsMember({"map", "spawn"}))
      ->capture_default_str();
  c.add_option("--min-start-distance", o.min_start_distance,
               "The least path distance between the two starts, steps (default: 10 with --starts "
               "map, 0 with spawn)")
      ->check(CLI::Range(0, 100000));
  c.add_option(
       "--hider-switch", o.hider.switch_probability,
       "Probability per step that the simulated hider changes to another strategy (0: the paper's)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  c.add_option("--hider-random", o.hider.random_moves,
               "Share of the simulated hider's steps taken at random instead of by its strategy "
               "(0: the paper's)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
}

namespace {

double number_flag(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(v > 0))
    throw std::invalid_argument(flag + " '" + text + "': expected a positive number");
  return v;
}

}  // namespace

Rules study_rules(const StudyOptions& o) {
  Rules r = rules_named(o.rules);
  if (!o.catch_rule.empty()) r.catch_rule = parse_catch_rule(o.catch_rule);
  if (!o.evasion.empty()) r.evasion = parse_evasion_rule(o.evasion);
  if (o.view_angle == "map") {
    r.view_angle_degrees.reset();
  } else if (!o.view_angle.empty()) {
    const double a = number_flag("--view-angle", o.view_angle);
    if (a > 360)
      throw std::invalid_argument("--view-angle '" + o.view_angle + "': at most 360 degrees");
    r.view_angle_degrees = a;
  }
  if (o.view_range == "map") {
    r.view_range_cells.reset();
  } else if (o.view_range == "unlimited") {
    r.view_range_cells = kUnlimitedRange;
  } else if (!o.view_range.empty()) {
    r.view_range_cells = number_flag("--view-range", o.view_range);
    if (*r.view_range_cells < 1) {
      throw std::invalid_argument("--view-range '" + o.view_range +
                                  "': at least 1 cell (or 'unlimited')");
    }
  }
  return r;
}

EpisodeDesign episode_design(const StudyOptions& o, int step_limit) {
  EpisodeDesign d;
  d.step_limit = step_limit;
  d.start.whole_map = o.starts == "map";
  // Unless given, the study's distance for starts over the map; none for the spawn areas,
  // which are too small to keep one.
  d.start.min_distance = o.min_start_distance >= 0 ? o.min_start_distance
                         : d.start.whole_map       ? kStudyMinStartDistance
                                                   : 0;
  d.hider = o.hider;
  d.observation_noise = o.noise;
  return d;
}

}  // namespace cdp::sim
