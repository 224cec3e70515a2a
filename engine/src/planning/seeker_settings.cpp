#include "cdp/planning/seeker_settings.hpp"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cdp/planning/seekers.hpp"

namespace cdp {

namespace {

using nlohmann::json;

// A field of one part of SeekerConfig (rhp, belief) of a plain type: bool, int or double.
template <auto Part, auto Field>
SettingValue get_field(const SeekerConfig& c) {
  return SettingValue((c.*Part).*Field);
}
template <auto Part, auto Field>
void set_field(SeekerConfig& c, const SettingValue& v) {
  auto& field = (c.*Part).*Field;
  field = std::get<std::remove_reference_t<decltype(field)>>(v);
}

template <auto Part, auto Field>
SeekerSetting plain(std::string_view key, SettingKind kind, double lo, double hi) {
  SeekerSetting s;
  s.key = key;
  s.kind = kind;
  s.lo = lo;
  s.hi = hi;
  s.get = get_field<Part, Field>;
  s.set = set_field<Part, Field>;
  return s;
}

SeekerSetting with_flag(SeekerSetting s, std::string_view flag, std::string_view help) {
  s.flag = flag;
  s.help = help;
  return s;
}

SeekerSetting in_rooms(SeekerSetting s, std::string_view room_name) {
  s.room_name = room_name;
  return s;
}

SeekerSetting logged_later(SeekerSetting s, SettingValue before) {
  s.before_logged = std::move(before);
  return s;
}

SeekerSetting choice(std::string_view key, std::vector<std::string_view> choices,
                     SettingValue (*get)(const SeekerConfig&),
                     void (*set)(SeekerConfig&, const SettingValue&)) {
  SeekerSetting s;
  s.key = key;
  s.kind = SettingKind::Choice;
  s.choices = std::move(choices);
  s.get = get;
  s.set = set;
  return s;
}

constexpr auto kRhp = &SeekerConfig::rhp;
constexpr auto kBelief = &SeekerConfig::belief;
constexpr double kMaxWeight = 1e6;

std::vector<SeekerSetting> rhp_settings() {
  using K = SettingKind;
  const RhpConfig paper;
  return {
      in_rooms(with_flag(plain<kRhp, &RhpConfig::horizon>("rhp.horizon", K::Integer, 1, 12),
                         "--horizon", "RHP horizon D (the paper: 5)"),
               "horizon"),
      in_rooms(
          with_flag(plain<kRhp, &RhpConfig::lambda_cdp>("rhp.lambda_cdp", K::Number, 0, kMaxWeight),
                    "--lambda-cdp", "Eq. 2's lambda1, the weight of the hider's distance to a CDP"),
          "lambda_cdp"),
      in_rooms(with_flag(plain<kRhp, &RhpConfig::lambda_task>("rhp.lambda_task", K::Number, 0,
                                                              kMaxWeight),
                         "--lambda-task", "Eq. 2's lambda2, the weight of C_task"),
               "lambda_task"),
      in_rooms(with_flag(plain<kRhp, &RhpConfig::cdp_radius>("rhp.cdp_radius", K::Integer, 0, 1000),
                         "--cdp-radius", "CDPs count within this many steps of the hider"),
               "cdp_radius"),
      in_rooms(with_flag(plain<kRhp, &RhpConfig::approach_distance>("rhp.approach_distance",
                                                                    K::Integer, 0, 1000),
                         "--approach", "The hider approaches a CDP within this many steps of it"),
               "approach"),
      in_rooms(with_flag(plain<kRhp, &RhpConfig::cone_penalty>("rhp.cone_penalty", K::Integer, 0,
                                                               1'000'000),
                         "--cone-penalty",
                         "C_task's penalty per predicted step in the hider's cone near a CDP"),
               "cone_penalty"),
      plain<kRhp, &RhpConfig::cost_offset>("rhp.cost_offset", K::Number, 0, kMaxWeight),
      plain<kRhp, &RhpConfig::influence>("rhp.influence", K::Flag, 0, 1),
      plain<kRhp, &RhpConfig::alternatives>("rhp.alternatives", K::Integer, 0, kActionCount - 1),
      // The cdp-watch settings came after the first session logs: a seeker from before them had
      // none, which RhpConfig's defaults (watch off) replay.
      logged_later(plain<kRhp, &RhpConfig::watch>("rhp.watch", K::Flag, 0, 1), paper.watch),
      in_rooms(logged_later(with_flag(plain<kRhp, &RhpConfig::lambda_watch>(
                                          "rhp.lambda_watch", K::Number, 0, kMaxWeight),
                                      "--lambda-watch",
                                      "cdp-watch's lambda3, the weight per nat of the belief's "
                                      "entropy left after each predicted step"),
                            paper.lambda_watch),
               "lambda_watch"),
      in_rooms(logged_later(with_flag(plain<kRhp, &RhpConfig::intercept_belief>(
                                          "rhp.intercept_belief", K::Number, 0, 1),
                                      "--intercept-belief",
                                      "cdp-watch plans against a strategy at least this likely "
                                      "by intercepting its way to its spot"),
                            paper.intercept_belief),
               "intercept_belief"),
  };
}

std::vector<SeekerSetting> belief_settings() {
  using K = SettingKind;
  SeekerSetting likelihood = choice(
      "belief.likelihood", {"state", "action"},
      [](const SeekerConfig& c) {
        return SettingValue(std::string(likelihood_name(c.belief.likelihood)));
      },
      [](SeekerConfig& c, const SettingValue& v) {
        c.belief.likelihood = parse_likelihood(std::get<std::string>(v));
      });
  return {
      in_rooms(with_flag(likelihood, "--likelihood",
                         "The belief's likelihood: state (P(s|pi), the paper) or action "
                         "(P(a|s,pi))"),
               "likelihood"),
      in_rooms(
          with_flag(plain<kBelief, &BeliefConfig::switching>("belief.switching", K::Number, 0, 1),
                    "--switching",
                    "The belief's transition: the probability per step the seeker assumes "
                    "the hider changes strategy (0: the paper's identity transition; the "
                    "simulated hider switches only with --hider-switch)"),
          "switching"),
      in_rooms(
          with_flag(plain<kBelief, &BeliefConfig::floor>("belief.floor", K::Number, 0, 0.1),
                    "--belief-floor", "The least probability a strategy keeps after an update"),
          "belief_floor"),
  };
}

std::vector<SeekerSetting> search_settings() {
  SeekerSetting search = choice(
      "search", {"merged", "tree"},
      [](const SeekerConfig& c) { return SettingValue(std::string(search_kind_name(c.search))); },
      [](SeekerConfig& c, const SettingValue& v) {
        c.search = parse_search_kind(std::get<std::string>(v));
      });
  SeekerSetting ties = choice(
      "explore_ties", {"nearest", "random", "order"},
      [](const SeekerConfig& c) {
        return SettingValue(std::string(explore_ties_name(c.explore_ties)));
      },
      [](SeekerConfig& c, const SettingValue& v) {
        c.explore_ties = parse_explore_ties(std::get<std::string>(v));
      });
  // Logs written before the exploration had a tie-break setting were played with the map's
  // order, so that is what their replay must use.
  ties = logged_later(with_flag(ties, "--explore-ties",
                                "Exploration among equally likely spots: nearest (by path), "
                                "random (seeded), order (the map file's)"),
                      std::string("order"));
  return {search, ties};
}

// A bound as the messages write it: 12, 0.1, 1000000.
std::string bound_text(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  return json(v).dump();
}

// "rhp.horizon" -> /rhp/horizon
json::json_pointer pointer_of(const SeekerSetting& s) {
  std::string path = "/" + std::string(s.key);
  for (char& ch : path)
    if (ch == '.') ch = '/';
  return json::json_pointer(path);
}

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

// The range and choice checks shared by the text and the JSON readers; `shown` is the value as
// the user wrote it.
std::optional<std::string> check_value(const SeekerSetting& s, const SettingValue& v,
                                       const std::string& shown) {
  const std::string wrong = "must be " + setting_expects(s) + ", not " + shown;
  switch (s.kind) {
    case SettingKind::Integer: {
      const int i = std::get<int>(v);
      return i >= s.lo && i <= s.hi ? std::nullopt : std::optional(wrong);
    }
    case SettingKind::Number: {
      const double d = std::get<double>(v);
      return d >= s.lo && d <= s.hi ? std::nullopt : std::optional(wrong);  // refuses NaN
    }
    case SettingKind::Choice:
      for (std::string_view c : s.choices)
        if (c == std::get<std::string>(v)) return std::nullopt;
      return wrong;
    case SettingKind::Flag:
      return std::nullopt;
  }
  return wrong;
}

}  // namespace

const std::vector<SeekerSetting>& seeker_settings() {
  static const std::vector<SeekerSetting> table = [] {
    std::vector<SeekerSetting> t = rhp_settings();
    for (auto* part : {belief_settings, search_settings})
      for (SeekerSetting& s : part()) t.push_back(std::move(s));
    return t;
  }();
  return table;
}

const SeekerSetting* seeker_setting_by_flag(std::string_view flag) {
  for (const SeekerSetting& s : seeker_settings())
    if (!s.flag.empty() && s.flag == flag) return &s;
  return nullptr;
}

const SeekerSetting* seeker_setting_by_room_name(std::string_view name) {
  for (const SeekerSetting& s : seeker_settings())
    if (!s.room_name.empty() && s.room_name == name) return &s;
  return nullptr;
}

std::string setting_expects(const SeekerSetting& s) {
  switch (s.kind) {
    case SettingKind::Integer:
      return "an integer between " + bound_text(s.lo) + " and " + bound_text(s.hi);
    case SettingKind::Number:
      return "a number between " + bound_text(s.lo) + " and " + bound_text(s.hi);
    case SettingKind::Flag:
      return "true or false";
    case SettingKind::Choice: {
      std::string out;
      for (std::size_t i = 0; i < s.choices.size(); ++i) {
        out += i == 0 ? "" : (i + 1 == s.choices.size() ? " or " : ", ");
        out += s.choices[i];
      }
      return out;
    }
  }
  return "";
}

json setting_json(const SettingValue& v) {
  return std::visit([](const auto& x) { return json(x); }, v);
}

std::string setting_text(const SettingValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  return setting_json(v).dump();
}

std::optional<std::string> setting_from_text(const SeekerSetting& s, std::string_view text,
                                             SettingValue& out) {
  const std::string wrong = "must be " + setting_expects(s) + ", not " + quoted(text);
  const char* end = text.data() + text.size();
  SettingValue v;
  switch (s.kind) {
    case SettingKind::Integer: {
      int i = 0;
      const auto r = std::from_chars(text.data(), end, i);
      if (text.empty() || r.ec != std::errc() || r.ptr != end) return wrong;
      v = i;
      break;
    }
    case SettingKind::Number: {
      double d = 0;
      const auto r = std::from_chars(text.data(), end, d);
      if (text.empty() || r.ec != std::errc() || r.ptr != end) return wrong;
      v = d;
      break;
    }
    case SettingKind::Flag:
      if (text != "true" && text != "false") return wrong;
      v = text == "true";
      break;
    case SettingKind::Choice:
      v = std::string(text);
      break;
  }
  if (auto e = check_value(s, v, quoted(text))) return e;
  out = std::move(v);
  return std::nullopt;
}

std::optional<std::string> setting_from_json(const SeekerSetting& s, const json& j,
                                             SettingValue& out) {
  const std::string wrong = "must be " + setting_expects(s) + ", not " + j.dump();
  SettingValue v;
  switch (s.kind) {
    case SettingKind::Integer:
      if (!j.is_number_integer()) return wrong;
      if (j.is_number_unsigned() ? j.get<std::uint64_t>() > 1'000'000'000u
                                 : std::llabs(j.get<std::int64_t>()) > 1'000'000'000)
        return wrong;  // outside every range, and would not fit an int
      v = j.get<int>();
      break;
    case SettingKind::Number:
      if (!j.is_number()) return wrong;
      v = j.get<double>();
      break;
    case SettingKind::Flag:
      if (!j.is_boolean()) return wrong;
      v = j.get<bool>();
      break;
    case SettingKind::Choice:
      if (!j.is_string()) return wrong;
      v = j.get<std::string>();
      break;
  }
  if (auto e = check_value(s, v, j.dump())) return e;
  out = std::move(v);
  return std::nullopt;
}

std::string seeker_config_json(const SeekerConfig& c) {
  json j = json::object();
  for (const SeekerSetting& s : seeker_settings()) j[pointer_of(s)] = setting_json(s.get(c));
  return j.dump();
}

SeekerConfig seeker_config_from_json(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw std::invalid_argument("it is not a JSON object");
  SeekerConfig c;
  for (const SeekerSetting& s : seeker_settings()) {
    const std::string key(s.key);
    const std::size_t dot = key.find('.');
    const json* part = &j;
    if (dot != std::string::npos) {
      const auto it = j.find(key.substr(0, dot));
      if (it != j.end() && !it->is_object())
        throw std::invalid_argument("\"" + key.substr(0, dot) + "\" must be an object");
      part = it == j.end() ? nullptr : &*it;
    }
    const std::string field = dot == std::string::npos ? key : key.substr(dot + 1);
    const auto it = part ? part->find(field) : j.end();
    if (!part || it == part->end()) {
      if (!s.before_logged) throw std::invalid_argument("missing field \"" + key + "\"");
      s.set(c, *s.before_logged);
      continue;
    }
    SettingValue v;
    if (auto e = setting_from_json(s, *it, v)) throw std::invalid_argument("\"" + key + "\" " + *e);
    s.set(c, v);
  }
  return c;
}

}  // namespace cdp
