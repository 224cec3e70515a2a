#include "cdp/session/study_plan.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>

#include "cdp/util/rng.hpp"
#include "cdp/util/text.hpp"

namespace cdp::session {

namespace {

using json = nlohmann::json;

// A mapping of the file with its place in it ("conditions[1].seeker"), for messages that say
// where a mistake is. Every field read is ticked off, so that a misspelt one is refused instead
// of silently falling back to its default.
class Fields {
 public:
  Fields(const YAML::Node& node, std::string where, const std::string& source)
      : node_(node), where_(std::move(where)), source_(source) {
    if (!node_.IsMap())
      fail(where_.empty() ? "the file must be a mapping of fields" : "must be a mapping");
  }

  [[noreturn]] void fail(const std::string& what) const { fail_at(where_, what); }
  [[noreturn]] void fail_at(const std::string& where, const std::string& what) const {
    throw StudyFileError(source_ + ": " + (where.empty() ? "" : where + ": ") + what);
  }
  std::string at(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }

  YAML::Node get(const std::string& key, bool required) {
    seen_.insert(key);
    const YAML::Node n = node_[key];
    if (!n && required) fail_at(at(key), "missing; it is required");
    return n;
  }
  std::string text(const std::string& key, bool required, std::string fallback = "") {
    const YAML::Node n = get(key, required);
    if (!n) return fallback;
    if (!n.IsScalar()) fail_at(at(key), "must be text");
    return n.as<std::string>();
  }
  long long integer(const std::string& key, bool required, long long fallback, long long lo,
                    long long hi) {
    const YAML::Node n = get(key, required);
    if (!n) return fallback;
    long long v = 0;
    if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v))
      fail_at(at(key), "must be an integer");
    if (v < lo || v > hi)
      fail_at(at(key), "must be between " + std::to_string(lo) + " and " + std::to_string(hi) +
                           ", not " + std::to_string(v));
    return v;
  }
  bool flag(const std::string& key, bool fallback) {
    const YAML::Node n = get(key, false);
    if (!n) return fallback;
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v))
      fail_at(at(key), "must be true or false");
    return v;
  }
  std::vector<std::string> texts(const std::string& key, bool required, std::size_t min_size) {
    const YAML::Node n = get(key, required);
    std::vector<std::string> out;
    if (!n) return out;
    if (!n.IsSequence()) fail_at(at(key), "must be a list");
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (!n[i].IsScalar()) fail_at(at(key) + "[" + std::to_string(i) + "]", "must be text");
      out.push_back(n[i].as<std::string>());
    }
    if (out.size() < min_size)
      fail_at(at(key), "needs at least " + std::to_string(min_size) + " entries");
    return out;
  }
  // Refuses the fields nobody read.
  void done() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (!seen_.count(key)) fail_at(at(key), "unknown field");
    }
  }

  const std::string& source() const { return source_; }

 private:
  YAML::Node node_;
  std::string where_;
  const std::string& source_;
  std::set<std::string> seen_;
};

// A YAML scalar as the JSON value a room request would hold: true/false, an integer, a number,
// else text. (YAML scalars carry no type of their own in yaml-cpp.)
json scalar_json(const YAML::Node& n) {
  const std::string s = n.as<std::string>();
  if (n.Tag() != "!") {  // not quoted
    long long i = 0;
    double d = 0;
    if (s == "true" || s == "false") return s == "true";
    if (YAML::convert<long long>::decode(n, i)) return i;
    if (YAML::convert<double>::decode(n, d)) return d;
  }
  return s;
}

// The method and seeker settings of a condition (or of the practice), checked by the rules of a
// room request: the study cannot hold a seeker a lobby could not make.
RoomRequest read_seeker(Fields& f, const std::string& fallback_method) {
  json request = {{"map", "-"}};
  request["method"] = f.text("method", fallback_method.empty(), fallback_method);
  if (const YAML::Node s = f.get("seeker", false)) {
    if (!s.IsMap()) f.fail_at(f.at("seeker"), "must be a mapping of settings");
    json settings = json::object();
    for (const auto& kv : s) {
      if (!kv.second.IsScalar())
        f.fail_at(f.at("seeker." + kv.first.as<std::string>()), "must be a value");
      settings[kv.first.as<std::string>()] = scalar_json(kv.second);
    }
    request["seeker"] = settings;
  }
  const auto parsed = parse_room_request(request.dump());
  if (!parsed) f.fail(parsed.error().message);
  return parsed.value();
}

void read_conditions(Fields& top, StudyPlan& plan) {
  const YAML::Node list = top.get("conditions", true);
  if (!list.IsSequence() || list.size() == 0)
    top.fail_at("conditions", "must be a list of at least one condition");
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    Fields f(list[i], "conditions[" + std::to_string(i) + "]", top.source());
    StudyCondition c;
    c.name = f.text("name", true);
    if (c.name.empty() || c.name == "practice")
      f.fail_at(f.at("name"), "must be a name other than \"practice\"");
    if (!names.insert(c.name).second) f.fail_at(f.at("name"), "\"" + c.name + "\" is given twice");
    c.seeker = read_seeker(f, "");
    f.done();
    plan.conditions.push_back(std::move(c));
  }
  // 8 conditions have 40 320 orders: the most balanced_random enumerates.
  if (plan.conditions.size() > 8) top.fail_at("conditions", "at most 8 conditions");
}

void read_practice(Fields& top, StudyPlan& plan) {
  const YAML::Node n = top.get("practice", false);
  if (!n) return;
  Fields f(n, "practice", top.source());
  PracticePlan p;
  p.map = f.text("map", true);
  p.strategy = f.text("strategy", false);
  p.trials = static_cast<int>(f.integer("trials", false, 1, 1, 10));
  p.seeker = read_seeker(f, "random");
  f.done();
  plan.practice = std::move(p);
}

void read_texts(Fields& top, StudyPlan& plan) {
  Fields f(top.get("texts", true), "texts", top.source());
  plan.consent = f.text("consent", true);
  plan.instructions = f.text("instructions", true);
  plan.debrief = f.text("debrief", true);
  f.done();
}

void read_comprehension(Fields& top, StudyPlan& plan) {
  const YAML::Node list = top.get("comprehension", false);
  if (!list) return;
  if (!list.IsSequence()) top.fail_at("comprehension", "must be a list of questions");
  for (std::size_t i = 0; i < list.size(); ++i) {
    Fields f(list[i], "comprehension[" + std::to_string(i) + "]", top.source());
    CheckQuestion q;
    q.question = f.text("question", true);
    q.choices = f.texts("choices", true, 2);
    q.answer = static_cast<int>(
        f.integer("answer", true, 0, 0, static_cast<long long>(q.choices.size()) - 1));
    f.done();
    plan.comprehension.push_back(std::move(q));
  }
}

QuestionnaireItem read_item(Fields& f) {
  QuestionnaireItem item;
  item.id = f.text("id", true);
  item.text = f.text("text", true);
  item.required = f.flag("required", true);
  const std::string kind = f.text("kind", true);
  if (kind == "likert") {
    item.kind = ItemKind::Likert;
    item.scale = static_cast<int>(f.integer("scale", false, 7, 2, 11));
    item.labels = f.texts("labels", false, 0);
    if (!item.labels.empty() && item.labels.size() != 2)
      f.fail_at(f.at("labels"), "must be two labels, the low end's and the high end's");
  } else if (kind == "choice") {
    item.kind = ItemKind::Choice;
    item.choices = f.texts("choices", true, 2);
  } else if (kind == "text") {
    item.kind = ItemKind::Text;
  } else {
    f.fail_at(f.at("kind"), "must be likert, choice or text, not \"" + kind + "\"");
  }
  return item;
}

void read_questionnaire(Fields& top, StudyPlan& plan) {
  const YAML::Node list = top.get("questionnaire", false);
  if (!list) return;
  if (!list.IsSequence()) top.fail_at("questionnaire", "must be a list of items");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < list.size(); ++i) {
    Fields f(list[i], "questionnaire[" + std::to_string(i) + "]", top.source());
    QuestionnaireItem item = read_item(f);
    if (!ids.insert(item.id).second) f.fail_at(f.at("id"), "\"" + item.id + "\" is given twice");
    f.done();
    plan.questionnaire.push_back(std::move(item));
  }
}

void read_completion(Fields& top, StudyPlan& plan) {
  Fields f(top.get("completion", true), "completion", top.source());
  plan.completion_code = f.text("code", false);
  plan.redirect = f.text("redirect", false);
  if (plan.completion_code.empty() && plan.redirect.empty())
    f.fail("needs a code, a redirect, or both");
  if (!plan.redirect.empty() && plan.redirect.rfind("https://", 0) != 0 &&
      plan.redirect.rfind("http://", 0) != 0)
    f.fail_at(f.at("redirect"), "must be an http:// or https:// address");
  f.done();
}

bool is_name(const std::string& s) {
  return !s.empty() && s.size() <= 64 && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
  });
}

void read_plan(Fields& f, StudyPlan& plan) {
  plan.name = f.text("name", true);
  if (!is_name(plan.name)) f.fail_at("name", "must be 1 to 64 letters, digits, - or _");
  plan.title = f.text("title", false, plan.name);
  plan.seed = static_cast<std::uint64_t>(
      f.integer("seed", false, 0, 0, std::numeric_limits<long long>::max()));
  plan.participant_param = f.text("participant_param", false, "participant");
  if (!is_name(plan.participant_param))
    f.fail_at("participant_param", "must be 1 to 64 letters, digits, - or _");
  read_conditions(f, plan);
  plan.maps = f.texts("maps", true, 1);
  plan.strategies = f.texts("strategies", false, 0);
  plan.trials_per_condition = static_cast<int>(f.integer("trials_per_condition", true, 1, 1, 100));
  const std::string cb = f.text("counterbalance", false, "latin_square");
  if (cb == "latin_square")
    plan.counterbalance = Counterbalance::LatinSquare;
  else if (cb == "balanced_random")
    plan.counterbalance = Counterbalance::BalancedRandom;
  else
    f.fail_at("counterbalance", "must be latin_square or balanced_random, not \"" + cb + "\"");
  plan.blocked = f.flag("blocked", true);
  read_practice(f, plan);
  plan.step_limit =
      static_cast<int>(f.integer("step_limit", false, kPaperStepLimit, 1, kMaxStepLimit));
  plan.step_period_ms =
      static_cast<int>(f.integer("step_period_ms", false, 0, 0, kMaxStepPeriodMs));
  plan.show_map = f.flag("show_map", true);
  read_texts(f, plan);
  read_comprehension(f, plan);
  read_questionnaire(f, plan);
  read_completion(f, plan);
}

// A participant's sub-generator for one purpose, independent of the others.
Rng rng_for(const StudyPlan& plan, int number, std::uint64_t purpose) {
  Rng base(plan.seed ^ (0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(number) + 1)));
  for (std::uint64_t i = 0; i < purpose; ++i) base.split();
  return Rng(base.split());
}

template <typename T>
void shuffle(std::vector<T>& v, Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i)
    std::swap(v[i - 1],
              v[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(i) - 1))]);
}

}  // namespace

std::string_view item_kind_name(ItemKind kind) {
  switch (kind) {
    case ItemKind::Likert:
      return "likert";
    case ItemKind::Choice:
      return "choice";
    case ItemKind::Text:
      return "text";
  }
  return "text";
}

const StudyCondition* StudyPlan::condition(std::string_view n) const {
  for (const auto& c : conditions)
    if (c.name == n) return &c;
  return nullptr;
}

StudyPlan parse_study_plan(std::string_view yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    throw StudyFileError(source + ": not valid YAML: " + e.what());
  }
  StudyPlan plan;
  Fields f(root, "", source);
  try {
    read_plan(f, plan);
  } catch (const YAML::Exception& e) {
    throw StudyFileError(source + ": " + e.what());
  }
  f.done();
  return plan;
}

StudyPlan load_study_plan(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw StudyFileError(file.string() + ": cannot read the study file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_study_plan(text.str(), file.string());
}

void check_study_maps(const StudyPlan& plan, const MapStrategies& strategies_of,
                      const std::string& source) {
  const auto fail = [&](const std::string& what) { throw StudyFileError(source + ": " + what); };
  const auto spots = [&](const std::string& where, const std::string& map) {
    const auto s = strategies_of(map);
    if (!s) fail(where + ": no map named \"" + map + "\" in the maps folder");
    if (s->empty()) fail(where + ": the map \"" + map + "\" has no hiding spots");
    return *s;
  };
  for (std::size_t i = 0; i < plan.maps.size(); ++i) {
    const std::string where = "maps[" + std::to_string(i) + "]";
    const auto s = spots(where, plan.maps[i]);
    for (const auto& strategy : plan.strategies)
      if (std::find(s.begin(), s.end(), strategy) == s.end())
        fail("strategies: \"" + strategy + "\" is not a hiding spot of the map \"" + plan.maps[i] +
             "\" (it has " + join(s, ", ") + ")");
  }
  if (plan.practice) {
    const auto s = spots("practice.map", plan.practice->map);
    if (!plan.practice->strategy.empty() &&
        std::find(s.begin(), s.end(), plan.practice->strategy) == s.end())
      fail("practice.strategy: \"" + plan.practice->strategy + "\" is not a hiding spot of \"" +
           plan.practice->map + "\" (it has " + join(s, ", ") + ")");
  }
}

int latin_square_rows(int n) { return n % 2 == 0 ? n : 2 * n; }

std::vector<int> latin_square_row(int n, int row) {
  if (n <= 0) return {};
  row %= latin_square_rows(n);
  // Odd n: the second n rows are the first n mirrored.
  if (row >= n) {
    std::vector<int> first = latin_square_row(n, row - n);
    std::reverse(first.begin(), first.end());
    return first;
  }
  // Williams' first row: 0, 1, n-1, 2, n-2, ...; row r adds r to each (mod n).
  std::vector<int> out(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    const int base = j == 0 ? 0 : (j % 2 == 1 ? (j + 1) / 2 : n - j / 2);
    out[static_cast<std::size_t>(j)] = (base + row) % n;
  }
  return out;
}

std::vector<int> condition_order(const StudyPlan& plan, int number,
                                 const std::vector<std::vector<int>>& earlier) {
  const int n = static_cast<int>(plan.conditions.size());
  if (plan.counterbalance == Counterbalance::LatinSquare) return latin_square_row(n, number);
  // Balanced random: every order of the n conditions, those given least often so far, one of
  // them drawn with the participant's seed.
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::map<std::vector<int>, int> given;
  do given[order] = 0;
  while (std::next_permutation(order.begin(), order.end()));
  for (const auto& o : earlier)
    if (auto it = given.find(o); it != given.end()) ++it->second;
  int least = std::numeric_limits<int>::max();
  for (const auto& [o, count] : given) least = std::min(least, count);
  std::vector<std::vector<int>> candidates;
  for (const auto& [o, count] : given)
    if (count == least) candidates.push_back(o);
  Rng rng = rng_for(plan, number, 0);
  return rng.pick(std::span<const std::vector<int>>(candidates));
}

std::vector<PlannedTrial> plan_trials(const StudyPlan& plan, const MapStrategies& strategies_of,
                                      const std::string& participant, int number,
                                      const std::vector<int>& order) {
  const auto room_for = [&](const RoomRequest& seeker, const std::string& map,
                            const std::string& strategy) {
    RoomRequest r = seeker;
    r.map = map;
    r.strategy = strategy;
    r.hider = HiderKind::Person;
    r.participant = participant;
    r.step_limit = plan.step_limit;
    r.step_period_ms = plan.step_period_ms;
    r.show_map = plan.show_map;
    return r;
  };
  std::vector<PlannedTrial> trials;
  if (plan.practice) {
    const auto spots = strategies_of(plan.practice->map).value_or(std::vector<std::string>{});
    const std::string strategy =
        plan.practice->strategy.empty() && !spots.empty() ? spots.front() : plan.practice->strategy;
    for (int k = 0; k < plan.practice->trials; ++k)
      trials.push_back(
          {0, true, "practice", room_for(plan.practice->seeker, plan.practice->map, strategy)});
  }
  // The (map, strategy) of each of a condition's trials: the same list for every condition, the
  // strategies of each map in one shuffled order per participant.
  std::map<std::string, std::vector<std::string>> shuffled;
  Rng strategy_rng = rng_for(plan, number, 1);
  for (const auto& map : plan.maps) {
    if (shuffled.count(map)) continue;
    auto s = plan.strategies.empty() ? strategies_of(map).value_or(std::vector<std::string>{})
                                     : plan.strategies;
    shuffle(s, strategy_rng);
    shuffled[map] = std::move(s);
  }
  const auto m = plan.maps.size();
  const auto item = [&](int k) {
    const std::string& map = plan.maps[static_cast<std::size_t>(k) % m];
    const auto& s = shuffled[map];
    return std::pair{map, s[(static_cast<std::size_t>(k) / m) % s.size()]};
  };
  // Each condition plays the list in its own shuffled order, so that no two blocks repeat one
  // sequence.
  std::vector<std::vector<int>> sequence;
  Rng order_rng = rng_for(plan, number, 2);
  for (std::size_t c = 0; c < order.size(); ++c) {
    std::vector<int> ks(static_cast<std::size_t>(plan.trials_per_condition));
    std::iota(ks.begin(), ks.end(), 0);
    shuffle(ks, order_rng);
    sequence.push_back(std::move(ks));
  }
  const auto add = [&](std::size_t position, int k) {
    const StudyCondition& c = plan.conditions[static_cast<std::size_t>(order[position])];
    const auto [map, strategy] = item(sequence[position][static_cast<std::size_t>(k)]);
    trials.push_back({0, false, c.name, room_for(c.seeker, map, strategy)});
  };
  if (plan.blocked) {
    for (std::size_t p = 0; p < order.size(); ++p)
      for (int k = 0; k < plan.trials_per_condition; ++k) add(p, k);
  } else {
    for (int k = 0; k < plan.trials_per_condition; ++k)
      for (std::size_t p = 0; p < order.size(); ++p) add(p, k);
  }
  // Every room's seed from the study's seed, the participant's number and the trial's.
  Rng seeds = rng_for(plan, number, 3);
  for (std::size_t i = 0; i < trials.size(); ++i) {
    trials[i].number = static_cast<int>(i);
    trials[i].room.seed = seeds.split();
  }
  return trials;
}

}  // namespace cdp::session
