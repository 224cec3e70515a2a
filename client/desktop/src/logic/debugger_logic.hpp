#pragma once
// The planner debugger panel's logic, apart from drawing: which decisions there are to ask about,
// the questions that open a node (and the nodes above it), the what-if form read into a
// question, and the name a decision case is saved under. Questions go to the server (live) or to
// the replay (replay.hpp), and come back as the snapshot's DebuggerState.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "model/snapshot.hpp"

namespace cdp::client {

// The steps whose decision was planned (mode "plan"), in step order: the timeline's entries.
std::vector<int> decision_steps(const Snapshot& s);
// The decision to show when following the game: the latest planned at or before the step shown.
std::optional<int> latest_decision(const Snapshot& s);

// Makes the questions, each with an id of its own.
class QuestionMaker {
 public:
  session::Question decision(int step);
  session::Question open(int step, std::vector<Action> path, int depth = 1);
  session::Question what_if(int step, std::optional<std::string> method,
                            std::map<std::string, SettingValue> seeker);
  session::Question decision_case(int step);

 private:
  session::Question next(session::QuestionKind kind, int step);
  int next_id_ = 1;
};

// The opens that show `path` of the explored tree: each node along it, the root first, whose
// children have not been received nor asked for yet (`asked` records what is sent).
std::vector<session::Question> reveal_path(QuestionMaker& questions, const ExploredTree& tree,
                                           int step, const std::vector<Action>& path,
                                           std::set<std::vector<Action>>& asked);

// The what-if form as typed: a method ("" keeps the room's) and each setting's text ("" keeps
// the room's).
struct WhatIfForm {
  std::string method;
  std::string horizon, lambda_cdp, lambda_task, cone_penalty, lambda_watch, intercept_belief;
};
struct WhatIfAsk {
  std::optional<std::string> method;
  std::map<std::string, SettingValue> seeker;  // by room name
};
// The question's method and settings, or what is wrong with the form (a word that is not a
// number). The ranges are the server's to check: it names the setting that is out of range.
std::variant<WhatIfAsk, std::string> read_what_if(const WhatIfForm& form);
// The what-if's seeker in words: "Baseline 2", "cdp with horizon 8".
std::string what_if_label(const WhatIfAsk& ask, const std::string& room_method);

// Where a decision case is saved: decision-<room>-step<k>.json.
std::string case_file_name(const std::string& room, int step);

}  // namespace cdp::client
