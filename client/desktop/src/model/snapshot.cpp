#include "model/snapshot.hpp"

#include <algorithm>
#include <type_traits>

namespace cdp::client {

int Snapshot::step() const {
  if (inspect) return inspect->step;
  if (state) return state->step;
  return 0;
}

bool Snapshot::on_map(Cell c) const {
  return map && c.row >= 0 && c.col >= 0 && c.row < map->rows && c.col < map->cols;
}

std::optional<Cell> Snapshot::target_spot() const {
  if (!map || !your_strategy) return std::nullopt;
  for (const auto& spot : map->hiding_spots)
    if (spot.name == *your_strategy) return spot.cell;
  return std::nullopt;
}

char Snapshot::symbol_at(Cell c) const {
  if (!on_map(c)) return '#';  // outside the map counts as blocked, as in the engine
  const auto r = static_cast<std::size_t>(c.row);
  const auto col = static_cast<std::size_t>(c.col);
  if (map->has_layout()) return map->grid[r][col];
  if (r < seen_blocked.size()) return seen_blocked[r][col];
  return ' ';
}

void note_error(Snapshot& snapshot, std::string text) {
  snapshot.errors.push_back(std::move(text));
  if (snapshot.errors.size() > kMaxErrorsKept)
    snapshot.errors.erase(snapshot.errors.begin(),
                          snapshot.errors.end() - static_cast<std::ptrdiff_t>(kMaxErrorsKept));
  ++snapshot.version;
}

namespace {

std::string cell_text(const Cell& c) {
  return "[" + std::to_string(c.row) + "," + std::to_string(c.col) + "]";
}

std::optional<std::string> check_cell(const Snapshot& s, const Cell& c, const std::string& what) {
  if (!s.map) return what + " arrived before the welcome";
  if (!s.on_map(c))
    return what + " " + cell_text(c) + " is off the " + std::to_string(s.map->rows) + " x " +
           std::to_string(s.map->cols) + " map";
  return std::nullopt;
}

// The debugger's state to change: a copy, which the snapshot shares from now on (snapshot.hpp).
DebuggerState& changed_debugger(Snapshot& s) {
  auto next =
      s.debugger ? std::make_shared<DebuggerState>(*s.debugger) : std::make_shared<DebuggerState>();
  DebuggerState& state = *next;
  s.debugger = std::move(next);
  return state;
}

void record_history(Snapshot& s, StepHistory h) {
  // A client that joins late, or rejoins, may get a step it has; the latest word wins.
  while (!s.history.empty() && s.history.back().step >= h.step) s.history.pop_back();
  s.history.push_back(std::move(h));
}

std::optional<std::string> apply_one(Snapshot& s, const session::WelcomeMessage& w) {
  s.role = w.role;
  s.room = w.room;
  s.map = w.map;
  s.your_strategy = w.your_strategy;
  s.hider_strategy = w.hider_strategy;
  s.method = w.method;
  s.strategies = w.strategies;
  s.step_limit = w.step_limit;
  s.step_period_ms = w.step_period_ms;
  s.status = w.status;
  s.seen_blocked.clear();
  if (!s.map->has_layout())
    s.seen_blocked.assign(static_cast<std::size_t>(s.map->rows),
                          std::string(static_cast<std::size_t>(s.map->cols), ' '));
  return std::nullopt;
}

std::optional<std::string> apply_one(Snapshot& s, const StateMessage& m) {
  if (auto e = check_cell(s, m.hider.cell, "state: the hider's cell")) return e;
  for (const Cell& c : m.view)
    if (auto e = check_cell(s, c, "state: the view's cell")) return e;
  if (m.seeker)
    if (auto e = check_cell(s, m.seeker->cell, "state: the seeker's cell")) return e;
  if (m.blocked_in_view) {
    for (const auto& [c, symbol] : *m.blocked_in_view) {
      if (auto e = check_cell(s, c, "state: the blocked cell")) return e;
    }
    for (const auto& [c, symbol] : *m.blocked_in_view) {
      if (!s.seen_blocked.empty())
        s.seen_blocked[static_cast<std::size_t>(c.row)][static_cast<std::size_t>(c.col)] = symbol;
    }
  }
  s.state = m;
  s.status = m.status;
  s.step_limit = m.step_limit;
  return std::nullopt;
}

std::optional<std::string> apply_one(Snapshot& s, const InspectMessage& m) {
  if (auto e = check_cell(s, m.hider.cell, "inspect: the hider's cell")) return e;
  if (auto e = check_cell(s, m.seeker.cell, "inspect: the seeker's cell")) return e;
  if (!s.strategies.empty() && !m.belief.empty() && m.belief.size() != s.strategies.size())
    return "inspect: the belief has " + std::to_string(m.belief.size()) +
           " strategies, the welcome named " + std::to_string(s.strategies.size());
  if (m.plan && !m.plan->tree.empty() && m.plan->tree.front().hider.size() != s.strategies.size())
    return "inspect: the plan predicts " + std::to_string(m.plan->tree.front().hider.size()) +
           " strategies, the welcome named " + std::to_string(s.strategies.size());
  StepHistory h;
  h.step = m.step;
  for (const auto& [name, p] : m.belief) h.belief.push_back(p);
  h.planning_ms = m.planning_ms;
  h.mode = m.mode;
  h.overrun = m.overrun;
  record_history(s, std::move(h));
  if (m.plan) {
    s.plan = m.plan;
    s.plan_step = m.step;
  }
  s.inspect = m;
  s.status = m.status;
  s.step_limit = m.step_limit;
  return std::nullopt;
}

std::optional<std::string> apply_one(Snapshot& s, const CdpMapMessage& m) {
  for (const auto& [c, div] : m.divergence)
    if (auto e = check_cell(s, c, "cdp_map: the cell")) return e;
  for (const Cell& c : m.critical)
    if (auto e = check_cell(s, c, "cdp_map: the critical cell")) return e;
  s.cdp = m;
  return std::nullopt;
}

std::optional<std::string> apply_one(Snapshot& s, const EndMessage& m) {
  s.end = m;
  s.status = "ended";
  return std::nullopt;
}

std::optional<std::string> apply_one(Snapshot& s, const session::ErrorNotice& m) {
  // The answer to one of the debugger's questions: said where it was asked, too.
  if (m.id) apply_question_error(changed_debugger(s), m);
  s.errors.push_back(std::string(session::error_code_name(m.error.code)) + ": " + m.error.message);
  if (s.errors.size() > kMaxErrorsKept) s.errors.erase(s.errors.begin());
  return std::nullopt;
}

std::optional<std::string> apply_one(Snapshot&, const session::Pong&) { return std::nullopt; }

template <typename Reply>
std::optional<std::string> apply_debugger(Snapshot& s, const Reply& m) {
  apply_reply(changed_debugger(s), m);
  return std::nullopt;
}

std::optional<std::string> apply_one(Snapshot& s, const DecisionReply& m) {
  if (!s.strategies.empty() && m.belief.size() != s.strategies.size())
    return "decision: the belief has " + std::to_string(m.belief.size()) +
           " strategies, the welcome named " + std::to_string(s.strategies.size());
  return apply_debugger(s, m);
}

std::optional<std::string> apply_one(Snapshot& s, const SubtreeReply& m) {
  for (const SubtreeNode& n : m.tree.nodes) {
    if (!s.strategies.empty() && n.strategies.size() != s.strategies.size())
      return "subtree: a node predicts " + std::to_string(n.strategies.size()) +
             " strategies, the welcome named " + std::to_string(s.strategies.size());
    if (auto e = check_cell(s, n.seeker.cell, "subtree: the seeker's cell")) return e;
  }
  return apply_debugger(s, m);
}

std::optional<std::string> apply_one(Snapshot& s, const WhatIfReply& m) {
  return apply_debugger(s, m);
}
std::optional<std::string> apply_one(Snapshot& s, const CaseReply& m) {
  return apply_debugger(s, m);
}
std::optional<std::string> apply_one(Snapshot& s, const session::Breakpoints& m) {
  return apply_debugger(s, m);
}
std::optional<std::string> apply_one(Snapshot& s, const BreakNotice& m) {
  return apply_debugger(s, m);
}

}  // namespace

std::optional<std::string> apply_message(Snapshot& snapshot, const ServerMessage& message) {
  auto error = std::visit([&](const auto& m) { return apply_one(snapshot, m); }, message);
  if (error) {
    note_error(snapshot, *error);
    return error;
  }
  ++snapshot.version;
  return std::nullopt;
}

}  // namespace cdp::client
