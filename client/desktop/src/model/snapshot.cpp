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
  s.errors.push_back(std::string(session::error_code_name(m.error.code)) + ": " + m.error.message);
  if (s.errors.size() > kMaxErrorsKept) s.errors.erase(s.errors.begin());
  return std::nullopt;
}

std::optional<std::string> apply_one(Snapshot&, const session::Pong&) { return std::nullopt; }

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
