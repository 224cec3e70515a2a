#pragma once
// The planner debugger as the desktop client knows it (docs/protocol.md, "The planner
// debugger"): the answers to its questions about one decision at a time (the decision, the part
// of its literal tree opened so far, the latest what-if, the latest case), the room's breakpoints
// and the breaks they made. Built by the snapshot from the server's answers (live) or from the
// replay's own (replay.hpp); the panels only read it.

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "cdp/session/protocol.hpp"

namespace cdp::client {

using session::BreakNotice;
using session::CaseReply;
using session::DecisionReply;
using session::SubtreeReply;
using session::WhatIfReply;

// The opened part of one decision's literal tree (Alg. 1): every node received, by its path.
struct ExploredTree {
  int step = -1;  // the decision's (the step of the inspect that carried it)
  int horizon = 0;
  std::map<std::vector<Action>, SubtreeNode> nodes;
  // The latest answer's cost: search states solved, the server's time, the nodes sent.
  long expanded = 0;
  double ms = 0;
  std::size_t sent = 0;
  bool truncated = false;

  const SubtreeNode* node(const std::vector<Action>& path) const;
  // The children of a node received so far, in action order.
  std::vector<const SubtreeNode*> children(const std::vector<Action>& path) const;
  // Every child of the node has been received (true for a leaf).
  bool opened(const std::vector<Action>& path) const;
  // The chosen branch, root first, as far as it has been received.
  std::vector<Action> chosen_path() const;
};

struct DebuggerState {
  ExploredTree tree;
  std::optional<DecisionReply> decision;            // of tree.step
  std::optional<WhatIfReply> what_if;               // the latest
  std::optional<CaseReply> last_case;               // the latest
  std::optional<session::Breakpoints> breakpoints;  // the room's set, as the server last sent it
  std::vector<BreakNotice> breaks;                  // newest last, at most kMaxBreaksKept
  std::optional<std::string> error;                 // the latest question that was refused, and why
};

inline constexpr std::size_t kMaxBreaksKept = 8;

// Each answer applied. A decision or subtree of another step than the explored tree's starts a
// new tree (the user moved to another decision); a what-if or case replaces the last.
void apply_reply(DebuggerState& s, const DecisionReply& m);
void apply_reply(DebuggerState& s, const SubtreeReply& m);
void apply_reply(DebuggerState& s, const WhatIfReply& m);
void apply_reply(DebuggerState& s, const CaseReply& m);
void apply_reply(DebuggerState& s, const session::Breakpoints& m);
void apply_reply(DebuggerState& s, const BreakNotice& m);
// An error that answers a question (it carries the question's id).
void apply_question_error(DebuggerState& s, const session::ErrorNotice& m);

// A path typed in the search box: actions by their names, separated by commas or spaces
// ("N, NW W"; "" or "root" is the root). The error names the word that is not an action.
std::variant<std::vector<Action>, std::string> parse_action_path(std::string_view text);
// "root", or the actions joined by commas: "N,NW".
std::string path_text(const std::vector<Action>& path);

// The names of the cost parts (Eq. 2's, and cdp-watch's) in which a and b differ, in the order
// the plan lists them.
std::vector<std::string> parts_that_differ(const CostParts& a, const CostParts& b);
// One part as text: "task 4", "caught", "entropy 0.41 nats"; and its value alone, for a table's
// cell: "4", "yes", "0.41 nats".
std::string part_text(std::string_view name, const CostParts& p);
std::string part_value_text(std::string_view name, const CostParts& p);

// Why the two seekers part, in the what-if seeker's terms: its best branch under the room's first
// action against its best under its own ("Baseline 2 would have gone NW: its best branch under N
// costs 4.1 (task 4), under NW 3.2 (task 3)"). `label` names the what-if's seeker.
std::string what_if_sentence(const WhatIfReply& reply, const std::string& label);
// The seekers by the paper's names: distance is Baseline 2, random Baseline 1.
std::string method_label(const std::string& method);

}  // namespace cdp::client
