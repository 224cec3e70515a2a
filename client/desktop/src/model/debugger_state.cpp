#include "model/debugger_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cdp::client {

namespace {

// A tree of another decision than the one explored so far: start again.
void explore_step(DebuggerState& s, int step, int horizon) {
  if (s.tree.step == step) return;
  s.tree = ExploredTree{};
  s.tree.step = step;
  s.tree.horizon = horizon;
  s.decision.reset();
}

// The parts in the plan's order, each read as a number (flags as 0 or 1).
struct PartField {
  const char* name;
  double (*get)(const CostParts&);
};
constexpr PartField kParts[] = {
    {"cdp_distance", [](const CostParts& p) { return double(p.cdp_distance); }},
    {"task", [](const CostParts& p) { return double(p.task); }},
    {"cone_steps", [](const CostParts& p) { return double(p.cone_steps); }},
    {"end_depth", [](const CostParts& p) { return double(p.end_depth); }},
    {"caught", [](const CostParts& p) { return p.caught ? 1.0 : 0.0; }},
    {"value", [](const CostParts& p) { return p.value; }},
    {"watch_steps", [](const CostParts& p) { return double(p.watch_steps); }},
    {"entropy", [](const CostParts& p) { return double(p.entropy); }},
    {"intercept", [](const CostParts& p) { return p.intercept ? 1.0 : 0.0; }},
};

// A number as short as it reads: 4.1, 3.25, 6.
std::string short_number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", x);
  std::string s = text;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

// The parts worth naming: those that differ, without `value`, which is made of them (unless
// nothing else differs).
std::vector<std::string> named_parts(const CostParts& a, const CostParts& b) {
  std::vector<std::string> differ = parts_that_differ(a, b);
  std::vector<std::string> named;
  for (const auto& n : differ)
    if (n != "value") named.push_back(n);
  return named.empty() ? differ : named;
}

std::string with_parts(const std::vector<std::string>& names, const CostParts& p) {
  if (names.empty()) return "";
  std::string s = " (";
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + part_text(names[i], p);
  return s + ")";
}

}  // namespace

const SubtreeNode* ExploredTree::node(const std::vector<Action>& path) const {
  const auto it = nodes.find(path);
  return it == nodes.end() ? nullptr : &it->second;
}

std::vector<const SubtreeNode*> ExploredTree::children(const std::vector<Action>& path) const {
  std::vector<const SubtreeNode*> out;
  std::vector<Action> child = path;
  child.push_back(Action::Stay);
  for (const Action a : kAllActions) {
    child.back() = a;
    if (const SubtreeNode* n = node(child)) out.push_back(n);
  }
  return out;
}

bool ExploredTree::opened(const std::vector<Action>& path) const {
  const SubtreeNode* n = node(path);
  return n && static_cast<int>(children(path).size()) >= n->children;
}

std::vector<Action> ExploredTree::chosen_path() const {
  std::vector<Action> path;
  for (;;) {
    const auto next = children(path);
    const auto it =
        std::find_if(next.begin(), next.end(), [](const SubtreeNode* n) { return n->chosen; });
    if (it == next.end()) return path;
    path = (*it)->path;
  }
}

void apply_reply(DebuggerState& s, const DecisionReply& m) {
  explore_step(s, m.step, 0);  // the subtrees say the horizon
  s.decision = m;
  s.error.reset();
}

void apply_reply(DebuggerState& s, const SubtreeReply& m) {
  explore_step(s, m.step, m.tree.horizon);
  s.tree.horizon = m.tree.horizon;
  for (const SubtreeNode& n : m.tree.nodes) s.tree.nodes[n.path] = n;
  s.tree.expanded = m.tree.expanded;
  s.tree.ms = m.ms;
  s.tree.sent = m.tree.nodes.size();
  s.tree.truncated = m.tree.truncated;
  s.error.reset();
}

void apply_reply(DebuggerState& s, const WhatIfReply& m) {
  s.what_if = m;
  s.error.reset();
}

void apply_reply(DebuggerState& s, const CaseReply& m) {
  s.last_case = m;
  s.error.reset();
}

void apply_reply(DebuggerState& s, const session::Breakpoints& m) { s.breakpoints = m; }

void apply_reply(DebuggerState& s, const BreakNotice& m) {
  s.breaks.push_back(m);
  if (s.breaks.size() > kMaxBreaksKept) s.breaks.erase(s.breaks.begin());
}

void apply_question_error(DebuggerState& s, const session::ErrorNotice& m) {
  s.error = "question " + std::to_string(m.id.value_or(-1)) + ": " +
            std::string(session::error_code_name(m.error.code)) + ": " + m.error.message;
}

std::variant<std::vector<Action>, std::string> parse_action_path(std::string_view text) {
  std::vector<Action> path;
  std::size_t i = 0;
  const auto separator = [](char c) { return c == ',' || c == ' ' || c == '\t'; };
  while (i < text.size()) {
    while (i < text.size() && separator(text[i])) ++i;
    std::size_t j = i;
    while (j < text.size() && !separator(text[j])) ++j;
    if (j == i) break;
    const std::string_view word = text.substr(i, j - i);
    i = j;
    if (word == "root" && path.empty()) continue;
    const auto a = parse_action(word);
    if (!a)
      return "\"" + std::string(word.substr(0, 16)) +
             "\" is not an action (stay, E, NE, N, NW, W, SW, S, SE)";
    path.push_back(*a);
  }
  return path;
}

std::string path_text(const std::vector<Action>& path) {
  if (path.empty()) return "root";
  std::string s;
  for (const Action a : path) s += (s.empty() ? "" : ",") + std::string(action_name(a));
  return s;
}

std::vector<std::string> parts_that_differ(const CostParts& a, const CostParts& b) {
  std::vector<std::string> out;
  for (const PartField& f : kParts)
    if (f.get(a) != f.get(b)) out.emplace_back(f.name);
  return out;
}

std::string part_value_text(std::string_view name, const CostParts& p) {
  if (name == "caught") return p.caught ? "yes" : "no";
  if (name == "intercept") return p.intercept ? "yes" : "no";
  if (name == "entropy") return short_number(p.entropy / 1000.0) + " nats";
  for (const PartField& f : kParts)
    if (name == f.name) return short_number(f.get(p));
  return "";
}

std::string part_text(std::string_view name, const CostParts& p) {
  if (name == "caught") return p.caught ? "caught" : "not caught";
  if (name == "intercept") return p.intercept ? "intercept" : "no intercept";
  return std::string(name) + " " + part_value_text(name, p);
}

std::string method_label(const std::string& method) {
  if (method == "distance") return "Baseline 2";
  if (method == "random") return "Baseline 1";
  return method;
}

std::string what_if_sentence(const WhatIfReply& reply, const std::string& label) {
  if (reply.compare.empty())
    return label + " planned " + std::string(action_name(reply.plan.action));
  const Action a = reply.plan.action;
  const auto own = std::find_if(reply.compare.begin(), reply.compare.end(),
                                [&](const session::WhatIfRow& r) { return r.action == a; });
  const auto other = std::find_if(reply.compare.begin(), reply.compare.end(),
                                  [&](const session::WhatIfRow& r) { return r.action != a; });
  const session::WhatIfRow& w = own != reply.compare.end() ? *own : reply.compare.front();
  const std::string an(action_name(a));
  if (other == reply.compare.end()) {
    const auto names = named_parts(w.room.parts, w.what_if.parts);
    return label + " would also have gone " + an + ": its best branch under " + an + " costs " +
           short_number(w.what_if.cost) + with_parts(names, w.what_if.parts) + ", the room's " +
           short_number(w.room.cost) + with_parts(names, w.room.parts);
  }
  const session::WhatIfRow& r = *other;
  const auto names = named_parts(r.what_if.parts, w.what_if.parts);
  return label + " would have gone " + an + ": its best branch under " +
         std::string(action_name(r.action)) + " costs " + short_number(r.what_if.cost) +
         with_parts(names, r.what_if.parts) + ", under " + an + " " + short_number(w.what_if.cost) +
         with_parts(names, w.what_if.parts);
}

}  // namespace cdp::client
