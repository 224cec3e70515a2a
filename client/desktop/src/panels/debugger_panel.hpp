#pragma once
// The planner debugger (docs/protocol.md, "The planner debugger"): the game's decisions as a
// timeline to scrub, and for the one chosen, its literal tree (Alg. 1) opened node by node with
// every strategy's predicted hider, cost and parts, a search box for a node by its actions, a
// what-if (the decision planned with another method or other settings, side by side with the
// room's and the sentence that says where their costs part), the room's breakpoints, and the
// decision saved as a case for `cdp-sim plan --case`. Live, the questions go to the server; in a
// replay, to the replay, which answers them with the same code.

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "logic/debugger_logic.hpp"
#include "panels/panel.hpp"

namespace cdp::client {

struct DebuggerPanel {
  // What to show at the start (the command line's --open and --what-if, for a screenshot): the
  // node opened once the first decision is known, the what-if asked then.
  std::optional<std::vector<Action>> open_at_start;
  std::optional<std::string> what_if_at_start;

  void draw(Frame& frame, const PanelPlace& place);

 private:
  void choose_decision(Frame& frame);
  void ask_decision(Frame& frame, int step);
  void draw_timeline(Frame& frame, const std::vector<int>& steps);
  void draw_explorer(Frame& frame, const DebuggerState& d);
  void draw_rows(Frame& frame, const DebuggerState& d, const std::vector<Action>& path,
                 int strategies);
  void draw_node(const Snapshot& s, const SubtreeNode& n);
  void draw_search(Frame& frame, const DebuggerState& d);
  void draw_what_if(Frame& frame, const DebuggerState& d);
  void draw_breakpoints(Frame& frame, const DebuggerState& d);
  void draw_case(Frame& frame, const DebuggerState& d);
  void open(Frame& frame, const DebuggerState& d, const std::vector<Action>& path);

  QuestionMaker questions_;
  bool follow_ = true;  // show the latest decision as the game goes on
  int step_ = -1;       // the decision shown
  std::set<std::vector<Action>> expanded_, asked_;
  std::vector<Action> selected_;
  std::string search_, search_error_;
  WhatIfForm form_;
  std::string what_if_error_;
  std::optional<WhatIfAsk> asked_what_if_;
  int select_tab_ = -1;  // a tab to bring to the front on the next frame
  bool started_ = false;
  // The breakpoints form.
  bool break_on_[5] = {};
  float entropy_nats_ = 0.5f;
  float budget_ms_ = 20.0f;
  std::string case_written_;  // the last case file, or why it could not be written
  int case_written_id_ = -1;
};

}  // namespace cdp::client
