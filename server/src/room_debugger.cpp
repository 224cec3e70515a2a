// The planner debugger's side of a room (docs/protocol.md, "The planner debugger"): every
// decision's inputs are kept, and an inspector's question about one is answered by planning it
// again on the planners' pool (a decision is deterministic given its inputs and the settings),
// so the game never waits for it; the room's breakpoints pause it after the step on which one
// holds.

#include <spdlog/spdlog.h>

#include "room.hpp"
#include "websocket_session.hpp"

namespace cdp::server {

namespace net = boost::asio;
using nlohmann::json;

namespace {

std::shared_ptr<const std::string> shared_text(const json& j) {
  return std::make_shared<const std::string>(j.dump());
}

}  // namespace

void Room::record_decision() {
  session::DecisionInputs d;
  d.step = game_.match().state().step;
  d.mode = last_.seeker.mode;
  d.seeker = last_.seeker.seeker;
  d.hider = last_.seeker.hider;
  d.belief = last_.seeker.belief;
  d.planning_ms = last_.seeker.planning_ms;
  decisions_.record(std::move(d));
}

session::DecisionMaker Room::decision_maker() const {
  return {env_, setup_.request.method, setup_.seeker, code()};
}

Action Room::baseline_action(const SeekerObservation& obs,
                             const std::vector<double>& belief) const {
  if (!setup_.seeker.rhp.influence) return Action::Stay;  // unused: Baseline 2 changes nothing
  return session::baseline_action(decision_maker(), obs.self, *obs.hider, belief);
}

void Room::ask(const std::shared_ptr<WebsocketSession>& session, const Question& q) {
  auto found = decisions_.find(q);
  if (const json* error = std::get_if<json>(&found)) {
    session->send(shared_text(*error));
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
  questions_.push_back({session, q, std::get<session::DecisionInputs>(std::move(found))});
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
    next.session->send(shared_text(
        session::answer_question(self->decision_maker(), next.question, next.decision)));
    net::post(self->strand_, [self] {
      self->answering_ = false;
      self->answer_next();
    });
  });
}

void Room::apply_breakpoints(const Breakpoints& b) {
  breakpoints_ = b;
  entropy_was_below_ = false;
  members_.send_inspectors(shared_text(session::to_json(b)));
  spdlog::info("room {}: {} breakpoint(s) set", code(), b.set.size());
}

std::optional<std::pair<BreakWhen, std::string>> Room::breakpoint_hit() {
  const Match& m = game_.match();
  const int step = m.state().step;
  const Decision& d = last_.seeker;
  const double h = entropy(Eigen::Map<const Eigen::VectorXd>(
      d.belief.data(), static_cast<Eigen::Index>(d.belief.size())));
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
