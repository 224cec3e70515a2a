#include "logic/debugger_logic.hpp"

#include <cctype>
#include <charconv>

namespace cdp::client {

namespace {

// A setting's text read as the room request reads it: a whole number for an integer setting.
std::optional<SettingValue> read_number(const std::string& text, bool integer) {
  const char* end = text.data() + text.size();
  if (integer) {
    int v = 0;
    const auto r = std::from_chars(text.data(), end, v);
    if (r.ec != std::errc{} || r.ptr != end) return std::nullopt;
    return SettingValue(v);
  }
  double v = 0;
  const auto r = std::from_chars(text.data(), end, v);
  if (r.ec != std::errc{} || r.ptr != end) return std::nullopt;
  return SettingValue(v);
}

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

std::string value_text(const SettingValue& v) {
  if (const int* i = std::get_if<int>(&v)) return std::to_string(*i);
  if (const double* d = std::get_if<double>(&v)) {
    std::string s = std::to_string(*d);
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    return s;
  }
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "on" : "off";
  return std::get<std::string>(v);
}

}  // namespace

std::vector<int> decision_steps(const Snapshot& s) {
  std::vector<int> steps;
  for (const StepHistory& h : s.history)
    if (h.mode == "plan") steps.push_back(h.step);
  return steps;
}

std::optional<int> latest_decision(const Snapshot& s) {
  const std::vector<int> steps = decision_steps(s);
  for (auto it = steps.rbegin(); it != steps.rend(); ++it)
    if (*it <= s.step()) return *it;
  return std::nullopt;
}

session::Question QuestionMaker::next(session::QuestionKind kind, int step) {
  session::Question q;
  q.kind = kind;
  q.id = next_id_++;
  q.step = step;
  return q;
}

session::Question QuestionMaker::decision(int step) {
  return next(session::QuestionKind::Decision, step);
}

session::Question QuestionMaker::open(int step, std::vector<Action> path, int depth) {
  session::Question q = next(session::QuestionKind::Open, step);
  q.open.path = std::move(path);
  q.open.depth = depth;
  return q;
}

session::Question QuestionMaker::what_if(int step, std::optional<std::string> method,
                                         std::map<std::string, SettingValue> seeker) {
  session::Question q = next(session::QuestionKind::WhatIf, step);
  q.method = std::move(method);
  q.seeker = std::move(seeker);
  return q;
}

session::Question QuestionMaker::decision_case(int step) {
  return next(session::QuestionKind::Case, step);
}

std::vector<session::Question> reveal_path(QuestionMaker& questions, const ExploredTree& tree,
                                           int step, const std::vector<Action>& path,
                                           std::set<std::vector<Action>>& asked) {
  std::vector<session::Question> out;
  std::vector<Action> prefix;
  for (std::size_t i = 0; i <= path.size(); ++i) {
    if (i > 0) prefix.push_back(path[i - 1]);
    if (i == path.size() && prefix.size() >= static_cast<std::size_t>(tree.horizon) &&
        tree.horizon > 0)
      break;  // a node at the horizon has no children to ask for
    const bool known = tree.step == step && tree.opened(prefix);
    if (known || asked.contains(prefix)) continue;
    asked.insert(prefix);
    out.push_back(questions.open(step, prefix));
  }
  return out;
}

std::variant<WhatIfAsk, std::string> read_what_if(const WhatIfForm& form) {
  WhatIfAsk ask;
  const std::string method = trimmed(form.method);
  if (!method.empty()) ask.method = method;
  const struct {
    const char* name;
    const std::string& text;
    bool integer;
  } fields[] = {{"horizon", form.horizon, true},
                {"lambda_cdp", form.lambda_cdp, false},
                {"lambda_task", form.lambda_task, false},
                {"cone_penalty", form.cone_penalty, true},
                {"lambda_watch", form.lambda_watch, false},
                {"intercept_belief", form.intercept_belief, false}};
  for (const auto& f : fields) {
    const std::string text = trimmed(f.text);
    if (text.empty()) continue;
    const auto v = read_number(text, f.integer);
    if (!v)
      return std::string(f.name) + " must be " + (f.integer ? "a whole number" : "a number") +
             ", not \"" + text.substr(0, 24) + "\"";
    ask.seeker[f.name] = *v;
  }
  return ask;
}

std::string what_if_label(const WhatIfAsk& ask, const std::string& room_method) {
  std::string label = method_label(ask.method.value_or(room_method));
  if (!ask.method && ask.seeker.empty()) label += " (the room's)";
  std::string changes;
  for (const auto& [name, v] : ask.seeker)
    changes += (changes.empty() ? "" : ", ") + name + " " + value_text(v);
  return changes.empty() ? label : label + " with " + changes;
}

std::string case_file_name(const std::string& room, int step) {
  std::string safe;
  for (char c : room) safe += std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
  return "decision-" + (safe.empty() ? std::string("replay") : safe) + "-step" +
         std::to_string(step) + ".json";
}

}  // namespace cdp::client
