#include "replay/replay.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "cdp/game/match.hpp"
#include "cdp/inference/environment.hpp"
#include "cdp/io/map_file.hpp"
#include "cdp/play/match_runner.hpp"
#include "cdp/session/role_views.hpp"
#include "cdp/session/session_log.hpp"

namespace cdp::client {

using nlohmann::json;

namespace {

Pose logged_pose(int row, int col, int heading, const std::string& what, int step) {
  if (heading < 0 || heading >= kHeadingCount)
    throw ReplayError("step " + std::to_string(step) + ": the " + what + "'s heading " +
                      std::to_string(heading) + " is not 0..7");
  return {{row, col}, static_cast<Heading>(heading)};
}

std::optional<Action> logged_action(const std::string& name, const std::string& what, int step) {
  if (name.empty()) return std::nullopt;
  const auto a = parse_action(name);
  if (!a)
    throw ReplayError("step " + std::to_string(step) + ": the " + what + " \"" + name +
                      "\" is not an action");
  return a;
}

// What the server sent the hider at that step, by the one rule (role_views.hpp). The log does
// not say whether the room hid the layout; the replay shows it (the researcher may see it).
StateMessage hider_view(const World& world, const InspectMessage& step, int step_limit) {
  return session::hider_state(world, step.hider, step.seeker, step.step, step_limit, true,
                              step.status);
}

}  // namespace

SeekerConfig parse_seeker_config(const std::string& config_json) {
  try {
    return seeker_config_from_json(config_json);
  } catch (const std::invalid_argument& e) {
    throw ReplayError(std::string("config_json: ") + e.what());
  }
}

int Replay::clamp_frame(int frame, int frame_count) {
  if (frame_count <= 0) return 0;
  return frame < 0 ? 0 : (frame >= frame_count ? frame_count - 1 : frame);
}

Replay::Replay(const std::filesystem::path& db, std::int64_t session,
               const std::filesystem::path& maps_dir)
    : session_(session) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(db, ec))
    throw ReplayError("the session log " + db.string() + " does not exist");
  std::optional<session::SessionLog> log;
  try {
    log.emplace(db);
  } catch (const std::exception& e) {
    throw ReplayError(e.what());
  }
  std::optional<session::SessionLog::Session> found;
  std::vector<session::SessionLog::Session> sessions = log->sessions();
  for (auto& s : sessions)
    if (s.id == session) found = s;
  if (!found) {
    std::string ids;
    for (const auto& s : sessions) ids += (ids.empty() ? "" : ", ") + std::to_string(s.id);
    throw ReplayError("the session log " + db.string() + " has no session " +
                      std::to_string(session) +
                      (ids.empty() ? " (it has none)" : " (it has " + ids + ")"));
  }
  const std::vector<session::StepRecord> records = log->steps(session);
  const session::SessionInfo& info = found->info;
  outcome_ = found->outcome.value_or("not ended");
  title_ = "session " + std::to_string(session) + ": " + info.map + ", " + info.method + ", " +
           info.hider_kind + " hider" +
           (info.strategy_asked.empty() ? "" : " (" + info.strategy_asked + ")") +
           (info.participant.empty() ? "" : ", participant " + info.participant) + ", seed " +
           std::to_string(info.seed) + ", " + outcome_;

  std::shared_ptr<const Environment> env;
  try {
    env = Environment::build(load_map_file(resolve_map(info.map, maps_dir)));
  } catch (const std::exception& e) {
    throw ReplayError("session " + std::to_string(session) + " was played on the map \"" +
                      info.map + "\", which cannot be loaded: " + e.what());
  }
  bool known_method = false;
  for (const auto& m : seeker_methods()) known_method = known_method || m == info.method;
  if (!known_method)
    throw ReplayError("session " + std::to_string(session) + " has the unknown method \"" +
                      info.method + "\"");
  const SeekerConfig config = parse_seeker_config(info.config_json);
  if (info.step_limit < 1)
    throw ReplayError("session " + std::to_string(session) + " has the step limit " +
                      std::to_string(info.step_limit));

  // The base snapshot: what the inspector's welcome and cdp_map carried.
  base_.role = Role::Inspector;
  base_.connection = "replay of " + db.filename().string();
  base_.room = info.room;
  base_.map = session::map_layout(env->world->map());
  base_.method = info.method;
  if (!info.strategy_asked.empty()) base_.hider_strategy = info.strategy_asked;
  for (const auto& s : env->bank->strategies()) base_.strategies.push_back(s.name());
  base_.step_limit = info.step_limit;
  base_.step_period_ms = info.step_period_ms;
  const auto cdp = session::parse_server_message(
      session::cdp_map_message(*env->cdp, *env->world, config.rhp.cdp_radius).dump());
  if (cdp) base_.cdp = std::get<CdpMapMessage>(cdp.value());
  if (found->outcome) base_.end = EndMessage{*found->outcome, found->steps};

  // The seeker as make_seeker builds it: the method's settings applied (a log keeps them so
  // since the room applies them too, but one from by hand may not).
  SeekerConfig applied = config;
  apply_method(info.method, applied);
  maker_ = {env, info.method, applied, info.room};

  // The game again, as the room played it: the same runner, so the same draws (the start, then
  // the seeker's choices).
  MatchRunner game(*env, info.method, config, info.seed, info.step_limit);
  const Match& match = game.match();
  const SeekerController* seeker = &game.seeker();
  const std::size_t n = base_.strategies.size();
  auto belief_of = [&]() {
    std::vector<std::pair<std::string, double>> b;
    if (const Belief* bel = seeker->belief()) {
      const Eigen::VectorXd p = bel->probabilities();
      for (std::size_t i = 0; i < n; ++i)
        b.emplace_back(base_.strategies[i], p(static_cast<Eigen::Index>(i)));
    }
    return b;
  };
  auto diverge = [&](int step, std::string why) {
    if (!diverged_at_) {
      diverged_at_ = step;
      divergence_ = "step " + std::to_string(step) + ": " + std::move(why);
    }
  };

  ReplayStep start;
  start.inspect.step = 0;
  start.inspect.step_limit = info.step_limit;
  start.inspect.hider = match.state().hider;
  start.inspect.seeker = match.state().seeker;
  start.inspect.hider_sees_seeker = match.hider_sees_seeker();
  start.inspect.seeker_sees_hider = match.seeker_sees_hider();
  start.inspect.belief = belief_of();
  start.inspect.mode = "start";
  start.inspect.status = records.empty() ? "waiting" : "running";
  start.state = hider_view(*env->world, start.inspect, info.step_limit);
  steps_.push_back(std::move(start));

  int expected = 1;
  for (const session::StepRecord& r : records) {
    if (r.step != expected)
      throw ReplayError("session " + std::to_string(session) + ": step " + std::to_string(r.step) +
                        " follows step " + std::to_string(expected - 1));
    ++expected;
    const Pose hider = logged_pose(r.hider_row, r.hider_col, r.hider_heading, "hider", r.step);
    const Pose seeker_pose =
        logged_pose(r.seeker_row, r.seeker_col, r.seeker_heading, "seeker", r.step);
    for (const Pose& p : {hider, seeker_pose}) {
      if (!env->world->playable(p.cell))
        throw ReplayError("step " + std::to_string(r.step) + ": the cell [" +
                          std::to_string(p.cell.row) + "," + std::to_string(p.cell.col) +
                          "] is not playable on " + info.map);
    }
    const auto hider_action = logged_action(r.hider_action, "hider action", r.step);
    const auto seeker_action = logged_action(r.seeker_action, "seeker action", r.step);
    if (r.belief.size() != n)
      throw ReplayError("step " + std::to_string(r.step) + ": the belief has " +
                        std::to_string(r.belief.size()) + " entries, the map's bank " +
                        std::to_string(n));

    ReplayStep s;
    s.inspect.step = r.step;
    s.inspect.step_limit = info.step_limit;
    s.inspect.hider = hider;
    s.inspect.seeker = seeker_pose;
    s.inspect.hider_sees_seeker = r.hider_sees_seeker;
    s.inspect.seeker_sees_hider = r.seeker_sees_hider;
    s.inspect.hider_action = hider_action;
    s.inspect.seeker_action = seeker_action;
    if (!r.hider_input.empty()) s.inspect.hider_input = r.hider_input;
    for (std::size_t i = 0; i < n; ++i)
      s.inspect.belief.emplace_back(base_.strategies[i], r.belief[i]);
    s.inspect.mode = r.seeker_mode;
    s.inspect.planning_ms = r.planning_ms;
    s.inspect.overrun = info.step_period_ms > 0 && r.planning_ms > info.step_period_ms;
    s.inspect.status = (found->outcome && r.step == found->steps) ? "ended" : "running";
    s.state = hider_view(*env->world, s.inspect, info.step_limit);
    if (s.state.seeker.has_value() != r.hider_sees_seeker)
      diverge(r.step, "the log says the hider " +
                          std::string(r.hider_sees_seeker ? "saw" : "did not see") +
                          " the seeker, the map says otherwise");

    if (!diverged_at_ && !match.over()) {
      const SeekerObservation seen = match.seeker_observation();
      const SeekerDecision d = game.decide(seen);
      const Action a = d.action;
      const std::string mode(d.mode);
      if (seeker_action && a != *seeker_action) {
        diverge(r.step, "the replayed seeker chose " + std::string(action_name(a)) + ", the log " +
                            r.seeker_action);
      } else if (mode != r.seeker_mode) {
        diverge(r.step, "the replayed seeker decided by " + mode + ", the log by " + r.seeker_mode);
      } else if (!hider_action ||
                 !env->world->grid().is_legal(match.state().hider.cell, *hider_action)) {
        diverge(r.step, "the logged hider action \"" + r.hider_action + "\" is not legal there");
      } else {
        game.step(*hider_action, a);
        const auto replayed = belief_of();
        double worst = 0;
        for (std::size_t i = 0; i < n && i < replayed.size(); ++i)
          worst = std::max(worst, std::abs(replayed[i].second - r.belief[i]));
        if (match.state().hider != hider || match.state().seeker != seeker_pose) {
          diverge(r.step, "the replayed poses differ from the logged ones");
        } else if (worst > 1e-9) {
          diverge(r.step,
                  "the replayed belief differs from the logged one by " + std::to_string(worst));
        } else {
          decisions_.record({r.step, mode, seen.self, seen.hider, r.belief, r.planning_ms, {}});
          if (d.plan && mode == "plan") {
            s.plan = session::plan_view(*d.plan, *env->bank);
            s.inspect.plan = s.plan;
          }
        }
      }
    }
    steps_.push_back(std::move(s));
  }
}

std::string Replay::answer(const session::Question& asked) const {
  // Read as the server reads a question, so that the replay refuses what a room would (a
  // setting out of its range, a depth past the limit) with the same message.
  const auto read = session::parse_client_message(session::to_json(asked).dump());
  if (!read) {
    json e = session::error_message(read.error());
    e["id"] = asked.id;
    return e.dump();
  }
  const auto& q = std::get<session::Question>(read.value());
  if (diverged_at_ && q.step >= *diverged_at_) {
    json e = session::error_message(
        session::ErrorCode::NoDecision,
        "the replay diverged from the log at " + divergence_ + ": no decisions from there");
    e["id"] = q.id;
    return e.dump();
  }
  auto found = decisions_.find(q);
  if (const json* error = std::get_if<json>(&found)) return error->dump();
  return session::answer_question(maker_, q, std::get<session::DecisionInputs>(found)).dump();
}

const ReplayStep& Replay::step(int frame) const {
  return steps_[static_cast<std::size_t>(clamp_frame(frame, frame_count()))];
}

Snapshot Replay::snapshot(int frame, Role role) const {
  const int f = clamp_frame(frame, frame_count());
  if (role != Role::Inspector) {
    // Only what the hider was sent: no belief, no plan, no CDP map, no true seeker pose.
    Snapshot h;
    h.role = role;
    h.connection = base_.connection;
    h.room = base_.room;
    h.map = base_.map;
    h.your_strategy = base_.hider_strategy;
    h.step_limit = base_.step_limit;
    h.step_period_ms = base_.step_period_ms;
    h.state = steps_[static_cast<std::size_t>(f)].state;
    h.status = h.state->status;
    if (f == frame_count() - 1) h.end = base_.end;
    h.version = static_cast<std::uint64_t>(f) + 1;
    return h;
  }
  Snapshot s = base_;
  for (int i = 0; i <= f; ++i) {
    const ReplayStep& st = steps_[static_cast<std::size_t>(i)];
    StepHistory h;
    h.step = st.inspect.step;
    for (const auto& [name, p] : st.inspect.belief) h.belief.push_back(p);
    h.planning_ms = st.inspect.planning_ms;
    h.mode = st.inspect.mode;
    h.overrun = st.inspect.overrun;
    s.history.push_back(std::move(h));
    if (st.plan) {
      s.plan = st.plan;
      s.plan_step = st.inspect.step;
    }
  }
  s.inspect = steps_[static_cast<std::size_t>(f)].inspect;
  s.status = s.inspect->status;
  if (f != frame_count() - 1) s.end.reset();  // the end is shown at the last step only
  s.version = static_cast<std::uint64_t>(f) + 1;
  return s;
}

}  // namespace cdp::client
