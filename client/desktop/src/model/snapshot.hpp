#pragma once
// What the render loop draws: one self-contained copy of everything a client knows at one moment,
// built from the server's messages (live) or from a session log (replay). The network thread
// owns the live one and hands copies to the render loop at its sync point (connection.hpp); the
// panels only ever read a Snapshot, so live play and replay draw through the same code.
//
// A hider's snapshot holds only what the server sent the hider: its own pose, its cone, the
// seeker while in view, and the static layout if the room shows it. The inspector's adds the
// true poses, the belief, the plan and the CDP map.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cdp/session/protocol.hpp"
#include "model/debugger_state.hpp"

namespace cdp::client {

using session::CdpMapMessage;
using session::EndMessage;
using session::InspectMessage;
using session::MapLayout;
using session::PlanNodeView;
using session::PlanView;
using session::Role;
using session::ServerMessage;
using session::StateMessage;

// One step of the inspector's history: enough for the belief chart and the timings panel.
struct StepHistory {
  int step = 0;
  std::vector<double> belief;  // in the bank's order (Snapshot::strategies)
  double planning_ms = 0;
  std::string mode;
  bool overrun = false;
};

struct Snapshot {
  std::uint64_t version = 0;  // grows with every change the network thread applies
  Role role = Role::Spectator;
  std::string connection;  // "connecting", "connected", "closed: <why>", "replay"
  std::string room;

  std::optional<MapLayout> map;
  std::optional<std::string> your_strategy;   // the hider's
  std::optional<std::string> hider_strategy;  // the inspector's
  std::optional<std::string> method;
  std::vector<std::string> strategies;
  int step_limit = 0;
  int step_period_ms = 0;
  std::string status;  // the room's latest status

  std::optional<StateMessage> state;      // hider, spectator
  std::optional<InspectMessage> inspect;  // inspector
  std::optional<PlanView> plan;           // the latest plan the seeker made
  int plan_step = -1;                     // the step of the inspect message that carried it
  std::optional<CdpMapMessage> cdp;
  std::optional<EndMessage> end;
  std::vector<StepHistory> history;  // one entry per step seen, in step order
  // The hider's memory of the walls and objects it has seen when the room hides the layout:
  // rows x cols symbols, ' ' for a cell it has not seen. Empty when the layout is known.
  std::vector<std::string> seen_blocked;
  // The planner debugger's answers to this client's questions (inspector). Shared and never
  // changed in place (a new answer makes a new one), so that a frame's copy stays cheap.
  std::shared_ptr<const DebuggerState> debugger;
  std::vector<std::string> errors;  // the latest server errors and bad messages, newest last
  int action_sent_for_step = -1;    // the hider's: the step its last action answered

  // The step shown: the latest state's or inspect's.
  int step() const;
  // The symbol at a cell as this client knows it: the layout's, else the hider's memory, else ' '.
  char symbol_at(Cell c) const;
  bool on_map(Cell c) const;
  // The hiding spot the hider's task names (its cell on the map), if the role has one.
  std::optional<Cell> target_spot() const;
};

inline constexpr std::size_t kMaxErrorsKept = 8;

// Applies one server message. A message that contradicts what the client knows (a cell off the
// map, a belief of the wrong size, a step going backwards) is not applied: the returned text
// says what was wrong, and it is also kept in snapshot.errors.
std::optional<std::string> apply_message(Snapshot& snapshot, const ServerMessage& message);
// Records a message that could not be parsed at all.
void note_error(Snapshot& snapshot, std::string text);

}  // namespace cdp::client
