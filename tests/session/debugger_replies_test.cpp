// The planner debugger's answers as a client reads them back (parse_server_message): each
// writer's output gives the same fields again, each golden file of an answer parses and writes
// back to itself, and a field of the wrong shape is bad_field naming it.

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "cdp/io/decision_case.hpp"
#include "cdp/planning/rhp_planner.hpp"
#include "cdp/planning/seekers.hpp"
#include "cdp/session/protocol.hpp"
#include "test_environment.hpp"

namespace cdp::session {
namespace {

using nlohmann::json;

template <typename T>
T parse_as(const json& j) {
  const auto p = parse_server_message(j.dump());
  EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().message) << "\n" << j.dump().substr(0, 400);
  if (!p.ok()) return T{};
  EXPECT_TRUE(std::holds_alternative<T>(p.value())) << j.dump().substr(0, 400);
  return std::holds_alternative<T>(p.value()) ? std::get<T>(p.value()) : T{};
}

// The error `spoil` makes of `good`: it must be bad_field, and its message is returned.
std::string bad_field_of(const json& good, const std::function<void(json&)>& spoil) {
  json bad = good;
  spoil(bad);
  const auto p = parse_server_message(bad.dump());
  EXPECT_FALSE(p.ok()) << bad.dump().substr(0, 400);
  if (p.ok()) return "";
  EXPECT_EQ(p.error().code, ErrorCode::BadField) << p.error().message;
  return p.error().message;
}

// A decision of small-dense-room, as the wire golden test plans it.
struct Decision {
  std::shared_ptr<const Environment> env = test::environment("small-dense-room");
  Pose seeker{{12, 12}, Heading::N};
  Pose hider{{9, 9}, Heading::S};
  Eigen::VectorXd belief;
  RhpPlanner planner{*env->bank, *env->cdp, RhpConfig{}};
  Plan plan;
  Decision() {
    belief = Eigen::VectorXd::Constant(env->bank->size(), 1.0 / env->bank->size());
    belief(0) *= 3;
    belief /= belief.sum();
    plan = planner.search_merged(seeker, hider, belief);
  }
  std::vector<double> belief_values() const {
    return {belief.data(), belief.data() + belief.size()};
  }
  PlanView view() const { return plan_view(plan, *env->bank); }
};

Question question(QuestionKind kind, int id, int step) {
  Question q;
  q.kind = kind;
  q.id = id;
  q.step = step;
  return q;
}

// ---- each writer's output read back ----

TEST(DebuggerReplies, DecisionRoundTrips) {
  const Decision d;
  const auto r =
      parse_as<DecisionReply>(decision_message(question(QuestionKind::Decision, 3, 12), d.seeker,
                                               d.hider, d.belief_values(), 1.75, d.view()));
  EXPECT_EQ(r.id, 3);
  EXPECT_EQ(r.step, 12);
  EXPECT_EQ(r.seeker, d.seeker);
  EXPECT_EQ(r.hider, d.hider);
  EXPECT_EQ(r.belief, d.belief_values());
  EXPECT_DOUBLE_EQ(r.planning_ms, 1.75);
  EXPECT_EQ(r.plan, d.view());
  EXPECT_FALSE(r.plan.tree.empty());
}

void expect_same_branch(const SubtreeBranch& got, const SubtreeBranch& want,
                        const std::string& at) {
  SCOPED_TRACE(at);
  EXPECT_EQ(got.ended, want.ended);
  if (want.ended) return;  // {"ended": true} carries nothing else
  EXPECT_EQ(got.hider, want.hider);
  EXPECT_EQ(got.caught, want.caught);
  EXPECT_EQ(got.best, want.best);
  EXPECT_DOUBLE_EQ(got.cost, want.cost);
  EXPECT_EQ(got.next, want.next);
}

void expect_same_subtree(const Subtree& got, const Subtree& want) {
  EXPECT_EQ(got.horizon, want.horizon);
  EXPECT_EQ(got.truncated, want.truncated);
  EXPECT_EQ(got.expanded, want.expanded);
  ASSERT_EQ(got.nodes.size(), want.nodes.size());
  for (std::size_t i = 0; i < want.nodes.size(); ++i) {
    const SubtreeNode& g = got.nodes[i];
    const SubtreeNode& w = want.nodes[i];
    SCOPED_TRACE("node " + std::to_string(i));
    EXPECT_EQ(g.path, w.path);
    EXPECT_EQ(g.parent, w.parent);
    EXPECT_EQ(g.depth, w.depth);
    EXPECT_EQ(g.action, w.action);
    EXPECT_EQ(g.seeker, w.seeker);
    EXPECT_EQ(g.chosen, w.chosen);
    EXPECT_EQ(g.children, w.children);
    ASSERT_EQ(g.strategies.size(), w.strategies.size());
    for (std::size_t k = 0; k < w.strategies.size(); ++k)
      expect_same_branch(g.strategies[k], w.strategies[k], "strategy " + std::to_string(k));
  }
}

// The subtree below the plan's first action, two levels deep, with what the planner may not
// produce here set by hand: an ended branch, a leaf's missing next action, cdp-watch's parts.
struct OpenedSubtree {
  Decision d;
  Question q = question(QuestionKind::Open, 4, 12);
  Subtree tree;
  OpenedSubtree() {
    q.open = {{d.plan.action}, 2, 12};
    tree = d.planner.subtree(d.seeker, d.hider, d.belief, q.open);
    SubtreeNode& last = tree.nodes.back();
    last.strategies.front() = SubtreeBranch{};
    last.strategies.front().ended = true;
    last.strategies.back().next.reset();
    CostParts& best = tree.nodes.front().strategies.front().best;
    best.watch_steps = 2;
    best.entropy = 1386;
    best.intercept = true;
  }
  json message() const { return subtree_message(q, tree, 3.5); }
};

TEST(DebuggerReplies, SubtreeRoundTrips) {
  const OpenedSubtree s;
  ASSERT_GE(s.tree.nodes.size(), 3u);
  ASSERT_GE(s.tree.nodes.front().strategies.size(), 2u);
  const auto r = parse_as<SubtreeReply>(s.message());
  EXPECT_EQ(r.id, 4);
  EXPECT_EQ(r.step, 12);
  EXPECT_EQ(r.path, s.q.open.path);
  EXPECT_DOUBLE_EQ(r.ms, 3.5);
  expect_same_subtree(r.tree, s.tree);
  EXPECT_TRUE(r.tree.nodes.back().strategies.front().ended);
  EXPECT_FALSE(r.tree.nodes.back().strategies.back().next);
  EXPECT_EQ(r.tree.nodes.front().strategies.front().best.entropy, 1386);
}

TEST(DebuggerReplies, SubtreeOfTheRootRoundTrips) {
  const Decision d;
  Question q = question(QuestionKind::Open, 0, 1);
  q.open = {{}, 1, 500};
  const Subtree tree = d.planner.subtree(d.seeker, d.hider, d.belief, q.open);
  const auto r = parse_as<SubtreeReply>(subtree_message(q, tree, 0));
  EXPECT_TRUE(r.path.empty());
  expect_same_subtree(r.tree, tree);
  ASSERT_FALSE(r.tree.nodes.empty());
  EXPECT_EQ(r.tree.nodes.front().action, Action::Stay);
  EXPECT_EQ(r.tree.nodes.front().depth, 0);
}

TEST(DebuggerReplies, WhatIfRoundTrips) {
  const Decision d;
  SeekerConfig config;
  apply_method("distance", config);
  config.rhp.horizon = 4;
  const Plan other =
      RhpPlanner(*d.env->bank, *d.env->cdp, config.rhp).search_merged(d.seeker, d.hider, d.belief);
  const Action room_action = other.action == Action::N ? Action::S : Action::N;
  CostParts parts;
  parts.cdp_distance = -2;
  parts.task = 5;
  parts.caught = true;
  parts.value = 3.5;
  parts.intercept = true;
  const std::vector<WhatIfRow> rows{
      {room_action, {"behind-desk", 8, parts}, {"behind-sofa", 9.5, {}}},
      {other.action, {"behind-sofa", 6.25, {}}, {"behind-desk", 2, parts}}};
  const auto r = parse_as<WhatIfReply>(what_if_message(question(QuestionKind::WhatIf, 5, 12),
                                                       "distance", seeker_config_json(config),
                                                       plan_view(other, *d.env->bank), rows));
  EXPECT_EQ(r.id, 5);
  EXPECT_EQ(r.step, 12);
  EXPECT_EQ(r.method, "distance");
  EXPECT_EQ(r.config_json, seeker_config_json(config));
  EXPECT_EQ(seeker_config_from_json(r.config_json).rhp.horizon, 4);
  EXPECT_EQ(r.plan, plan_view(other, *d.env->bank));
  ASSERT_EQ(r.compare.size(), 2u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_EQ(r.compare[i].action, rows[i].action);
    for (const auto side : {&WhatIfRow::room, &WhatIfRow::what_if}) {
      EXPECT_EQ((r.compare[i].*side).strategy, (rows[i].*side).strategy);
      EXPECT_DOUBLE_EQ((r.compare[i].*side).cost, (rows[i].*side).cost);
      EXPECT_EQ((r.compare[i].*side).parts, (rows[i].*side).parts);
    }
  }
}

TEST(DebuggerReplies, CaseRoundTrips) {
  const Decision d;
  DecisionCase c;
  c.map = "small-dense-room";
  c.room = "KQWZB";
  c.step = 12;
  c.seeker = d.seeker;
  c.hider = d.hider;
  for (const auto& s : d.env->bank->strategies()) c.strategies.push_back(s.name());
  c.belief = d.belief_values();
  c.action = d.plan.action;
  c.strategy = d.env->bank->strategy(d.plan.strategy).name();
  c.cost = d.plan.cost;
  const json file = decision_case_json(c);
  const auto r = parse_as<CaseReply>(case_message(question(QuestionKind::Case, 6, 12), file));
  EXPECT_EQ(r.id, 6);
  EXPECT_EQ(r.step, 12);
  EXPECT_EQ(r.decision_case, file);
  EXPECT_EQ(decision_case_from_json(r.decision_case).belief, c.belief);
}

TEST(DebuggerReplies, BreakpointsRoundTrip) {
  const Breakpoints every{{{BreakWhen::CdpChangedAction, 0},
                           {BreakWhen::EntropyBelow, 0.5},
                           {BreakWhen::SeesHiderOnCdp, 0},
                           {BreakWhen::OverBudget, 20},
                           {BreakWhen::CatchMissed, 0}}};
  EXPECT_EQ(parse_as<Breakpoints>(to_json(every)), every);
  const auto cleared = parse_as<Breakpoints>(to_json(Breakpoints{}));
  EXPECT_TRUE(cleared.set.empty());
}

TEST(DebuggerReplies, BreakRoundTripsForEachCondition) {
  for (BreakWhen w : {BreakWhen::CdpChangedAction, BreakWhen::EntropyBelow,
                      BreakWhen::SeesHiderOnCdp, BreakWhen::OverBudget, BreakWhen::CatchMissed}) {
    const auto b = parse_as<BreakNotice>(break_message(14, w, "why it held"));
    EXPECT_EQ(b.step, 14);
    EXPECT_EQ(b.when, w) << break_when_name(w);
    EXPECT_EQ(b.message, "why it held");
  }
}

TEST(DebuggerReplies, AnErrorCarriesTheIdOfTheQuestionItAnswers) {
  json e = error_message(ErrorCode::NoDecision, "step 40 has not been played");
  const auto plain = parse_as<ErrorNotice>(e);
  EXPECT_EQ(plain.error.code, ErrorCode::NoDecision);
  EXPECT_EQ(plain.error.message, "step 40 has not been played");
  EXPECT_FALSE(plain.id);
  e["id"] = 7;
  const auto answered = parse_as<ErrorNotice>(e);
  EXPECT_EQ(answered.error.code, ErrorCode::NoDecision);
  EXPECT_EQ(answered.id, 7);
  e["id"] = 0;
  EXPECT_EQ(parse_as<ErrorNotice>(e).id, 0);
}

// ---- the golden files of tests/session/golden, read back ----

json golden(const std::string& name) {
  const std::string file = std::string(CDP_GOLDEN_DIR) + "/" + name + ".json";
  std::ifstream in(file);
  EXPECT_TRUE(in) << file << " is missing";
  std::stringstream text;
  text << in.rdbuf();
  return json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
}

// Each file parses, and its fields, written again by the writer, give the file back: no field of
// it goes unread or is read as another value.
TEST(DebuggerReplies, TheGoldenAnswersParseAndWriteBackToThemselves) {
  const json decision = golden("answer-decision");
  const auto d = parse_as<DecisionReply>(decision);
  EXPECT_EQ(d.id, 3);
  EXPECT_EQ(d.step, 7);
  EXPECT_EQ(decision_message(question(QuestionKind::Decision, d.id, d.step), d.seeker, d.hider,
                             d.belief, d.planning_ms, d.plan),
            decision);

  const json subtree = golden("answer-subtree");
  const auto s = parse_as<SubtreeReply>(subtree);
  EXPECT_FALSE(s.tree.nodes.empty());
  Question open = question(QuestionKind::Open, s.id, s.step);
  open.open.path = s.path;
  EXPECT_EQ(subtree_message(open, s.tree, s.ms), subtree);

  const json what_if = golden("answer-what-if");
  const auto w = parse_as<WhatIfReply>(what_if);
  EXPECT_EQ(w.method, "distance");
  EXPECT_EQ(what_if_message(question(QuestionKind::WhatIf, w.id, w.step), w.method, w.config_json,
                            w.plan, w.compare),
            what_if);

  const json decision_case = golden("answer-case");
  const auto c = parse_as<CaseReply>(decision_case);
  EXPECT_EQ(c.decision_case.at("map"), "small-dense-room");
  EXPECT_EQ(case_message(question(QuestionKind::Case, c.id, c.step), c.decision_case),
            decision_case);

  const json breakpoints = golden("answer-breakpoints");
  const auto b = parse_as<Breakpoints>(breakpoints);
  EXPECT_EQ(b, (Breakpoints{{{BreakWhen::SeesHiderOnCdp, 0}}}));
  EXPECT_EQ(to_json(b), breakpoints);

  const json held = golden("break-entropy");
  const auto h = parse_as<BreakNotice>(held);
  EXPECT_EQ(h.when, BreakWhen::EntropyBelow);
  EXPECT_EQ(break_message(h.step, h.when, h.message), held);
}

// ---- fields of the wrong shape ----

TEST(DebuggerReplies, AMalformedSubtreeIsRefusedNamingTheField) {
  const json good = OpenedSubtree().message();
  ASSERT_GE(good.at("nodes").size(), 3u);
  EXPECT_EQ(bad_field_of(good, [](json& j) { j["nodes"][1]["parent"] = "0"; }),
            "field \"nodes[1].parent\" must be an integer");
  EXPECT_EQ(bad_field_of(good, [](json& j) { j["nodes"][1]["parent"] = 2; }),
            "field \"nodes[1].parent\" must name an earlier node, not 2");
  EXPECT_EQ(bad_field_of(good, [](json& j) { j["nodes"][0]["parent"] = 0; }),
            "field \"nodes[0]\" must be the opened node: parent -1, at \"path\"");
  EXPECT_EQ(bad_field_of(good, [](json& j) { j["path"] = json::array(); }),
            "field \"nodes[0]\" must be the opened node: parent -1, at \"path\"");
  EXPECT_NE(bad_field_of(good, [](json& j) { j["nodes"][2]["depth"] = 5; })
                .find("field \"nodes[2].depth\" must be its path's length"),
            std::string::npos);
  EXPECT_EQ(bad_field_of(good,
                         [](json& j) {
                           json& first = j["nodes"][1]["path"][0];
                           first = first == "stay" ? "E" : "stay";
                         }),
            "field \"nodes[1].path\" must be one action below its parent's");
  // A positive integer past the top is "out of range", as the readers' integer() words it.
  EXPECT_EQ(bad_field_of(good, [](json& j) { j["nodes"][1]["children"] = 10; }),
            "field \"nodes[1].children\" is out of range");
  EXPECT_EQ(bad_field_of(good, [](json& j) { j["nodes"][0]["strategies"][0]["next"] = "up"; }),
            "field \"nodes[0].strategies[0].next\" must be one of stay, E, NE, N, NW, W, SW, S, "
            "SE, not \"up\"");
  EXPECT_EQ(
      bad_field_of(good, [](json& j) { j["nodes"][0]["strategies"][0]["best"].erase("task"); }),
      "missing field \"nodes[0].strategies[0].best.task\"");
  EXPECT_EQ(bad_field_of(good,
                         [](json& j) {
                           j["nodes"][0]["strategies"][1] = {{"ended", false}};
                         }),
            "field \"nodes[0].strategies[1].ended\" must be true when given");
  EXPECT_EQ(bad_field_of(good, [](json& j) { j["nodes"][1]["strategies"].erase(0); }),
            "field \"nodes[1].strategies\" must have as many entries as nodes[0]'s");
  EXPECT_EQ(bad_field_of(good, [](json& j) { j["nodes"] = json::array(); }),
            "field \"nodes\" must hold the opened node at least");
  EXPECT_EQ(bad_field_of(good, [](json& j) { j["expanded"] = -1; }),
            "field \"expanded\" must be between 0 and 9223372036854775807, not -1");
}

TEST(DebuggerReplies, MalformedAnswersAreRefusedNamingTheField) {
  const Decision d;
  const json decision = decision_message(question(QuestionKind::Decision, 3, 12), d.seeker, d.hider,
                                         d.belief_values(), 1, d.view());
  EXPECT_EQ(bad_field_of(decision, [](json& j) { j["id"] = 1.5; }),
            "field \"id\" must be an integer");
  EXPECT_EQ(bad_field_of(decision, [](json& j) { j["belief"][2] = "0.1"; }),
            "field \"belief[2]\" must be a number");
  EXPECT_NE(bad_field_of(decision, [](json& j) { j["belief"].erase(0); })
                .find("field \"belief\" must hold one number per strategy"),
            std::string::npos);
  EXPECT_NE(
      bad_field_of(decision, [](json& j) { j["plan"]["tree"][0]["seeker"]["heading"] = "up"; })
          .find("plan.tree[0].seeker.heading"),
      std::string::npos);
  EXPECT_EQ(bad_field_of(decision, [](json& j) { j.erase("hider"); }), "missing field \"hider\"");

  const json what_if = what_if_message(question(QuestionKind::WhatIf, 5, 12), "cdp",
                                       seeker_config_json(SeekerConfig{}), d.view(),
                                       {{d.plan.action, {"a", 1, {}}, {"b", 2, {}}}});
  EXPECT_EQ(
      bad_field_of(what_if, [](json& j) { j["method"] = "random"; }),
      "field \"method\" must be a planning method (cdp, distance, cdp-watch), not \"random\"");
  EXPECT_EQ(bad_field_of(what_if, [](json& j) { j["config"] = "{}"; }),
            "field \"config\" must be an object of the seeker's settings");
  EXPECT_EQ(bad_field_of(what_if, [](json& j) { j["compare"][0]["room"].erase("parts"); }),
            "missing field \"compare[0].room.parts\"");
  EXPECT_EQ(bad_field_of(what_if, [](json& j) { j["compare"] = json::array(); }),
            "field \"compare\" must hold one or two first actions, not 0");
  EXPECT_NE(bad_field_of(what_if,
                         [&](json& j) {
                           j["compare"][0]["action"] = d.plan.action == Action::N ? "S" : "N";
                         })
                .find("field \"compare\" must score the what-if's action"),
            std::string::npos);

  const json decision_case =
      case_message(question(QuestionKind::Case, 6, 12), json{{"format", "cdp-decision-case"}});
  EXPECT_EQ(bad_field_of(decision_case, [](json& j) { j["case"] = json::array(); }),
            "field \"case\" must be an object: a decision case");
  EXPECT_EQ(bad_field_of(decision_case, [](json& j) { j["case"]["format"] = "a-case"; }),
            "field \"case.format\" must be \"cdp-decision-case\"");
  EXPECT_EQ(bad_field_of(decision_case, [](json& j) { j["step"] = -1; }),
            "field \"step\" must be between 0 and 2147483647, not -1");
}

TEST(DebuggerReplies, MalformedBreaksBreakpointsAndErrorsAreRefusedNamingTheField) {
  const json held = break_message(14, BreakWhen::EntropyBelow, "fell");
  EXPECT_EQ(bad_field_of(held, [](json& j) { j["when"] = "entropy_above"; }),
            "field \"when\" must be cdp_changed_action, entropy_below, sees_hider_on_cdp, "
            "over_budget or catch_missed, not \"entropy_above\"");
  EXPECT_EQ(bad_field_of(held, [](json& j) { j["message"] = 3; }),
            "field \"message\" must be a string");

  const json set = to_json(Breakpoints{{{BreakWhen::OverBudget, 20}}});
  EXPECT_EQ(bad_field_of(set, [](json& j) { j["set"][0].erase("ms"); }),
            "field \"set[0].ms\" must be a number from 0 to 1e6");
  EXPECT_EQ(bad_field_of(set, [](json& j) { j["set"][0]["when"] = "never"; }),
            "field \"set[0].when\" must be cdp_changed_action, entropy_below, sees_hider_on_cdp, "
            "over_budget or catch_missed");
  EXPECT_EQ(bad_field_of(set,
                         [](json& j) {
                           j["set"] = {{"when", "catch_missed"}};
                         }),
            "field \"set\" must be a list of at most 16 breakpoints");

  json error = error_message(ErrorCode::RateLimited, "dropped");
  EXPECT_EQ(bad_field_of(error, [](json& j) { j["id"] = 1.5; }), "field \"id\" must be an integer");
  EXPECT_EQ(bad_field_of(error, [](json& j) { j["id"] = "7"; }), "field \"id\" must be an integer");
  EXPECT_EQ(bad_field_of(error, [](json& j) { j["id"] = -1; }),
            "field \"id\" must be between 0 and 2147483647, not -1");
}

TEST(DebuggerReplies, AnUnknownTypeNamesTheAnswersAmongTheExpected) {
  const auto p = parse_server_message(R"({"type":"subtrees"})");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().code, ErrorCode::UnknownType);
  for (const char* type : {"decision", "subtree", "what_if", "case", "breakpoints", "break"})
    EXPECT_NE(p.error().message.find(type), std::string::npos) << type;
}

}  // namespace
}  // namespace cdp::session
