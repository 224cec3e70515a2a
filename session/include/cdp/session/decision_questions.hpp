#pragma once
// The planner debugger's answers (docs/protocol.md, "The planner debugger"), made from a
// decision's inputs. A decision is deterministic given its inputs and the seeker's settings, so
// planning it again gives the decision that was made: the server's rooms answer their inspectors
// so, and the desktop client's replay answers its own questions about a logged game the same way.

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "cdp/inference/environment.hpp"
#include "cdp/planning/seekers.hpp"
#include "cdp/session/protocol.hpp"

namespace cdp::session {

// What one step's decision was made from.
struct DecisionInputs {
  int step = 0;      // the step of the inspect that carried it (made from step - 1's state)
  std::string mode;  // how the seeker decided: only "plan" has a tree to ask about
  Pose seeker;
  std::optional<Pose> hider;   // as the seeker observed it
  std::vector<double> belief;  // after the step's update: what the plan used
  double planning_ms = 0;
  std::optional<Pose> previous_hider;  // the hider as seen the step before, if it was
};

// Whose decisions they are: the game's environment and its seeker.
struct DecisionMaker {
  std::shared_ptr<const Environment> env;
  std::string method;   // cdp, distance, cdp-watch, random
  SeekerConfig config;  // every setting, the method's applied
  std::string room;     // where a case is taken from, for its reader
};

// Every decision of a game, in step order.
class DecisionTimeline {
 public:
  // Appends the decision of the next step; its previous_hider is the hider as the step before saw
  // it.
  void record(DecisionInputs d);
  // The decision a question asks about (a copy, for a worker), or the no_decision error with the
  // question's id: a step not played, or one on which the seeker did not plan.
  std::variant<DecisionInputs, nlohmann::json> find(const Question& q) const;
  const std::vector<DecisionInputs>& decisions() const { return decisions_; }

 private:
  std::vector<DecisionInputs> decisions_;
};

// The answer to q about d: a decision, subtree, what_if or case message; a question the planner
// refuses (a path into a wall, a depth past the horizon, a setting out of range) is bad_field with
// the question's id.
nlohmann::json answer_question(const DecisionMaker& maker, const Question& q,
                               const DecisionInputs& d);

// Baseline 2's first action from the same state and belief (the cdp_changed_action breakpoint).
Action baseline_action(const DecisionMaker& maker, const Pose& seeker, const Pose& hider,
                       const std::vector<double>& belief);

}  // namespace cdp::session
