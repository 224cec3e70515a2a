// The planner debugger's side of a room (docs/protocol.md, "The planner debugger"): every
// decision's inputs are kept, and an inspector's question about one is answered by planning it
// again on the planners' pool (a decision is deterministic given its inputs and the settings),
// so the game never waits for it; the room's breakpoints pause it after the step on which one
// holds.

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "cdp/io/decision_case.hpp"
#include "room.hpp"
#include "websocket_session.hpp"

namespace cdp::server {

namespace net = boost::asio;
using nlohmann::json;

namespace {

std::shared_ptr<const std::string> shared_text(const json& j) {
  return std::make_shared<const std::string>(j.dump());
}

Eigen::VectorXd belief_vector(const std::vector<double>& b) {
  Eigen::VectorXd v(static_cast<int>(b.size()));
  for (std::size_t i = 0; i < b.size(); ++i) v(static_cast<int>(i)) = b[i];
  return v;
}

double entropy(const std::vector<double>& belief) {
  double h = 0;
  for (double p : belief) {
    if (p > 0) h -= p * std::log(p);
  }
  return h;
}

}  // namespace

void Room::record_decision() {
  DecisionInputs d;
  d.step = game_.match().state().step;
  d.mode = last_.seeker.mode;
  d.seeker = last_.seeker.seeker;
  d.hider = last_.seeker.hider;
  d.belief = last_.seeker.belief;
  d.planning_ms = last_.seeker.planning_ms;
  if (!decisions_.empty()) d.previous_hider = decisions_.back().hider;
  decisions_.push_back(std::move(d));
}

Action Room::baseline_action(const SeekerObservation& obs,
                             const std::vector<double>& belief) const {
  if (!setup_.seeker.rhp.influence) return Action::Stay;  // unused: Baseline 2 changes nothing
  SeekerConfig b2 = setup_.seeker;
  apply_method("distance", b2);
  return RhpPlanner(*env_->bank, *env_->cdp, b2.rhp)
      .search_merged(obs.self, *obs.hider, belief_vector(belief))
      .action;
}

void Room::ask(const std::shared_ptr<WebsocketSession>& session, const Question& q) {
  const auto it = std::find_if(decisions_.begin(), decisions_.end(),
                               [&](const DecisionInputs& d) { return d.step == q.step; });
  if (it == decisions_.end() || it->mode != "plan" || !it->hider) {
    const std::string why = it == decisions_.end()
                                ? "step " + std::to_string(q.step) + " has not been played"
                                : "the seeker did not plan at step " + std::to_string(q.step) +
                                      " (it decided by " + it->mode + ")";
    json e = error_message(ErrorCode::NoDecision, why);
    e["id"] = q.id;  // so that the inspector knows which question it answers
    session->send(shared_text(e));
    return;
  }
  if (questions_.size() >= kMaxQueuedQuestions) {
    json e = error_message(ErrorCode::RateLimited, "the room is still answering " +
                                                       std::to_string(questions_.size()) +
                                                       " questions: this one was dropped");
    e["id"] = q.id;
    session->send(shared_text(e));
    return;
  }
  questions_.push_back({session, q, *it});
  answer_next();
}

// One question of the room at a time on the planners' pool, which the games' seekers share: a
// deep what-if or subtree at a large horizon takes tens of milliseconds, and a flood of them must
// not hold every worker while other rooms wait for their decisions. Answers go out in the order
// asked.
void Room::answer_next() {
  if (answering_ || questions_.empty()) return;
  answering_ = true;
  PendingQuestion next = std::move(questions_.front());
  questions_.pop_front();
  net::post(planners_, [self = shared_from_this(), next = std::move(next)] {
    next.session->send(shared_text(self->answer(next.question, next.decision)));
    net::post(self->strand_, [self] {
      self->answering_ = false;
      self->answer_next();
    });
  });
}

Plan Room::replan(const SeekerConfig& config, const DecisionInputs& d) const {
  const RhpPlanner planner(*env_->bank, *env_->cdp, config.rhp);
  const Eigen::VectorXd belief = belief_vector(d.belief);
  return config.search == SearchKind::Tree ? planner.search_tree(d.seeker, *d.hider, belief)
                                           : planner.search_merged(d.seeker, *d.hider, belief);
}

json Room::answer(const Question& q, const DecisionInputs& d) const {
  try {
    switch (q.kind) {
      case QuestionKind::Decision:
        return decision_message(q, d.seeker, *d.hider, d.belief, d.planning_ms,
                                plan_view(replan(setup_.seeker, d), *env_->bank));
      case QuestionKind::Open: {
        const auto start = std::chrono::steady_clock::now();
        const RhpPlanner planner(*env_->bank, *env_->cdp, setup_.seeker.rhp);
        const Subtree tree = planner.subtree(d.seeker, *d.hider, belief_vector(d.belief), q.open);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        return subtree_message(q, tree, ms);
      }
      case QuestionKind::WhatIf:
        return what_if(q, d);
      case QuestionKind::Case:
        return case_message(q, decision_case(q, d));
    }
  } catch (const std::invalid_argument& e) {
    // A path into a wall, a depth past the horizon, a setting the planner refuses: the question's
    // fault, named, with its id.
    json error = error_message(ErrorCode::BadField, e.what());
    error["id"] = q.id;
    return error;
  }
  return error_message(ErrorCode::Internal, "an unknown question");
}

// The two first actions (the room's and the what-if's), each scored under both settings: its
// best branch under the strategy each one's plan chose.
json Room::what_if(const Question& q, const DecisionInputs& d) const {
  SeekerConfig other = setup_.seeker;
  apply_seeker_settings(SeekerSettings{q.seeker}, other);
  const std::string method = q.method.value_or(setup_.request.method);
  apply_method(method, other);
  const Plan room_plan = replan(setup_.seeker, d);
  const Plan other_plan = replan(other, d);
  const Eigen::VectorXd belief = belief_vector(d.belief);
  const auto side = [&](const SeekerConfig& config, const Plan& plan, Action a) {
    const Subtree t = RhpPlanner(*env_->bank, *env_->cdp, config.rhp)
                          .subtree(d.seeker, *d.hider, belief, {{a}, 0, 1});
    const SubtreeBranch& b = t.nodes.front().strategies[static_cast<std::size_t>(plan.strategy)];
    return session::WhatIfSide{env_->bank->strategy(plan.strategy).name(), b.cost, b.best};
  };
  std::vector<session::WhatIfRow> rows;
  for (Action a : {room_plan.action, other_plan.action}) {
    if (!rows.empty() && rows.front().action == a) continue;
    rows.push_back({a, side(setup_.seeker, room_plan, a), side(other, other_plan, a)});
  }
  return what_if_message(q, method, seeker_config_json(other), plan_view(other_plan, *env_->bank),
                         rows);
}

json Room::decision_case(const Question& q, const DecisionInputs& d) const {
  const Plan plan = replan(setup_.seeker, d);
  DecisionCase c;
  c.map = env_->world->map().name;
  c.rules = env_->rules();
  c.theta = env_->cdp->theta();
  c.method = setup_.request.method;
  c.config = setup_.seeker;
  c.room = code();
  c.step = q.step;
  c.seeker = d.seeker;
  c.hider = *d.hider;
  for (int i = 0; i < env_->bank->size(); ++i)
    c.strategies.push_back(env_->bank->strategy(i).name());
  c.belief = d.belief;
  c.previous_hider = d.previous_hider;
  c.action = plan.action;
  c.strategy = env_->bank->strategy(plan.strategy).name();
  c.cost = plan.cost;
  return decision_case_json(c);
}

void Room::apply_breakpoints(const Breakpoints& b) {
  breakpoints_ = b;
  entropy_was_below_ = false;
  members_.send_inspectors(shared_text(session::breakpoints_message(b)));
  spdlog::info("room {}: {} breakpoint(s) set", code(), b.set.size());
}

std::optional<std::pair<BreakWhen, std::string>> Room::breakpoint_hit() {
  const Match& m = game_.match();
  const int step = m.state().step;
  const Decision& d = last_.seeker;
  const double h = entropy(d.belief);
  std::optional<std::pair<BreakWhen, std::string>> hit;
  const auto hold = [&](BreakWhen w, std::string why) {
    if (!hit) hit.emplace(w, std::move(why));
  };
  // Every prediction falling due is checked, so that none is left to fire later.
  const bool caught = m.over() && m.state().outcome == Outcome::Caught;
  int missed = 0;
  std::erase_if(catches_due_, [&](int due) {
    if (due > step) return false;
    missed += !caught;
    return true;
  });
  for (const Breakpoint& b : breakpoints_.set) {
    switch (b.when) {
      case BreakWhen::CdpChangedAction:
        if (d.mode == "plan" && setup_.seeker.rhp.influence && d.baseline &&
            *d.baseline != d.action)
          hold(b.when, "the CDP term changed the action: " + std::string(action_name(d.action)) +
                           ", where Baseline 2 would have gone " +
                           std::string(action_name(*d.baseline)));
        break;
      case BreakWhen::EntropyBelow:
        if (h < b.value && !entropy_was_below_)
          hold(b.when,
               fmt::format("the belief's entropy fell to {:.3f} nats, below {}", h, b.value));
        break;
      case BreakWhen::SeesHiderOnCdp:
        if (m.seeker_sees_hider() &&
            env_->cdp->critical(env_->world->node_of(m.state().hider.cell)))
          hold(b.when, "the seeker sees the hider on a Critical Decision Point");
        break;
      case BreakWhen::OverBudget:
        if (d.planning_ms > b.value)
          hold(b.when,
               fmt::format("the decision took {:.1f} ms, over {} ms", d.planning_ms, b.value));
        break;
      case BreakWhen::CatchMissed:
        if (missed > 0)
          hold(b.when, "a plan predicted a catch by now, and the hider was not caught");
        break;
    }
  }
  for (const Breakpoint& b : breakpoints_.set) {
    if (b.when == BreakWhen::EntropyBelow) entropy_was_below_ = h < b.value;
  }
  return hit;
}

void Room::check_breakpoints() {
  const Decision& d = last_.seeker;
  const int step = game_.match().state().step;
  // The decision that led to this step was made at step - 1: a catch it predicted `depth` steps
  // ahead falls due at step - 1 + depth.
  if (d.predicted_catch) catches_due_.push_back(step - 1 + d.catch_depth);
  if (breakpoints_.set.empty()) return;
  const auto hit = breakpoint_hit();
  if (!hit) return;
  if (status_ == RoomStatus::Running && !game_.match().over()) {
    status_ = RoomStatus::Paused;
    log_event("paused", json{{"break", std::string(session::break_when_name(hit->first))}});
  }
  spdlog::info("room {}: break at step {}: {}", code(), step, hit->second);
  members_.send_inspectors(shared_text(session::break_message(step, hit->first, hit->second)));
}

}  // namespace cdp::server
