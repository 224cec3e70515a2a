#pragma once
// Replay of a logged session: what the inspector showed at each step, rebuilt from the session
// log alone (no server).
//
// The log keeps, per step, the poses, both actions, what each side saw, the belief, the planning
// time and the seeker's mode, and per session the map, the method, the seed and the seeker's
// settings (config_json); it does not keep the plans. Since a room plays a seeded game
// (docs/protocol.md: "the log holds enough to replay a session exactly"), the replay plays it
// again: the same start poses from the seed, the same seeker (make_seeker with the logged
// settings, the same random stream), and the logged hider actions. That gives each step's plan
// tree again. Every replayed step is checked against the log (poses, the seeker's action, the
// mode, the belief); from the first step that differs (a map file changed since, say) the replay
// shows the logged values only, without plans, and says where it diverged.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cdp/planning/seekers.hpp"
#include "cdp/session/decision_questions.hpp"
#include "model/snapshot.hpp"

namespace cdp::client {

// Bad input from the log file: the message names the file, the session or the field.
class ReplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// seeker_config_json, read back; throws ReplayError naming the field.
SeekerConfig parse_seeker_config(const std::string& config_json);

struct ReplayStep {
  InspectMessage inspect;        // what the inspector was shown after this step (step 0: the start)
  std::optional<PlanView> plan;  // the plan behind this step's seeker action, replayed
  StateMessage state;  // what the hider was shown: its cone's cells, the seeker only in view
};

class Replay {
 public:
  // Reads session `session` of the log `db` and replays it on its map, found by name in
  // `maps_dir` (or the logged name as a path). Throws ReplayError: no such file or session, a
  // map that cannot be found or read, bad settings, a logged move that is illegal.
  Replay(const std::filesystem::path& db, std::int64_t session,
         const std::filesystem::path& maps_dir);

  // Steps 0 (the start) .. the last logged step.
  int frame_count() const { return static_cast<int>(steps_.size()); }
  // The step shown at a slider position, clamped into range.
  static int clamp_frame(int frame, int frame_count);
  // The inspector's snapshot at frame i (clamped): the poses, the belief and its history up to
  // that step, the latest plan made at or before it, the CDP map. With Role::Hider (or
  // Spectator), the hider's: its pose, its cone, the seeker only while in view, the layout (the
  // log does not say whether the room hid it; the researcher may see it) and nothing else.
  Snapshot snapshot(int frame, Role role = Role::Inspector) const;
  const ReplayStep& step(int frame) const;

  // The first step whose replay differed from the log, if any: from there on no plans.
  std::optional<int> diverged_at() const { return diverged_at_; }
  const std::string& divergence() const { return divergence_; }
  std::int64_t session() const { return session_; }

  // The planner debugger's answer to a question about a replayed decision, as the room would
  // have sent it (the same code: cdp/session/decision_questions.hpp), as the JSON text of the
  // message. A step past the divergence has no decision to ask about.
  std::string answer(const session::Question& q) const;
  const std::string& title() const { return title_; }
  const std::string& outcome() const { return outcome_; }

 private:
  std::int64_t session_;
  Snapshot base_;                        // map, strategies, cdp map, method, settings
  session::DecisionMaker maker_;         // the logged seeker on its map
  session::DecisionTimeline decisions_;  // every replayed step's, up to the divergence
  std::vector<ReplayStep> steps_;
  std::optional<int> diverged_at_;
  std::string divergence_;
  std::string title_;
  std::string outcome_;
};

}  // namespace cdp::client
