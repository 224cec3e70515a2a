// A decision as a file (io/decision_case.hpp): a planning seeker's decision written as a case
// reads back to the same inputs and plans again to the same plan; a bad case names its field;
// the rules read back from their JSON.

#include "cdp/io/decision_case.hpp"

#include <gtest/gtest.h>

#include "cdp/io/map_file.hpp"
#include "cdp/study/episode.hpp"

namespace cdp {
namespace {

std::shared_ptr<const Environment> env() {
  static const auto e =
      Environment::build(load_map_file(std::string(CDP_MAPS_DIR) + "/small-dense-room.yaml"));
  return e;
}

// Every planning decision of a game, as a case.
std::vector<DecisionCase> cases_of_a_game(const std::string& method) {
  std::vector<DecisionCase> out;
  SeekerConfig config;
  apply_method(method, config);
  run_episode(*env(), method, 1, 3, config, kPaperStepLimit,
              [&](const Match& m, const SimulatedHider&, const SeekerController& s) {
                if (s.last_mode() != "plan" || !s.last_plan()) return;
                const Plan& p = *s.last_plan();
                DecisionCase c;
                c.map = env()->world->map().name;
                c.rules = env()->rules();
                c.method = method;
                c.config = config;
                c.step = m.state().step;
                c.seeker = p.tree.front().seeker;
                c.hider = p.tree.front().hider.front();
                for (int i = 0; i < env()->bank->size(); ++i)
                  c.strategies.push_back(env()->bank->strategy(i).name());
                const Eigen::VectorXd b = s.belief()->probabilities();
                c.belief.assign(b.data(), b.data() + b.size());
                c.action = p.action;
                c.strategy = env()->bank->strategy(p.strategy).name();
                c.cost = p.cost;
                out.push_back(c);
              });
  return out;
}

TEST(DecisionCase, AGamesDecisionsReadBackAndPlanAgainToThemselves) {
  for (const std::string method : {"cdp", "distance", "cdp-watch"}) {
    const auto cases = cases_of_a_game(method);
    ASSERT_FALSE(cases.empty()) << method;
    for (const DecisionCase& c : cases) {
      const DecisionCase back =
          decision_case_from_json(nlohmann::json::parse(decision_case_json(c).dump()));
      EXPECT_EQ(decision_case_json(back), decision_case_json(c));
      const Plan p = replan(*env(), back);
      EXPECT_EQ(p.action, c.action) << method << " step " << c.step;
      EXPECT_DOUBLE_EQ(p.cost, c.cost) << method << " step " << c.step;
    }
  }
}

TEST(DecisionCase, ABadCaseNamesItsField) {
  const nlohmann::json good = decision_case_json(cases_of_a_game("cdp").front());
  const auto message = [](nlohmann::json j) {
    try {
      decision_case_from_json(j);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  nlohmann::json j = good;
  j["belief"].erase(0);
  EXPECT_NE(
      message(j).find("belief: " + std::to_string(good["belief"].size() - 1) + " numbers for"),
      std::string::npos);
  j = good;
  j["hider"]["heading"] = "up";
  EXPECT_EQ(message(j), "hider.heading: \"up\" is not a heading");
  j = good;
  j["method"] = "random";
  EXPECT_NE(message(j).find("method: random does not plan"), std::string::npos);
  j = good;
  j["config"]["rhp"]["horizon"] = 40;
  EXPECT_NE(message(j).find("config: "), std::string::npos) << message(j);
  j = good;
  j.erase("plan");
  EXPECT_EQ(message(j), "plan: missing");
  j = good;
  j["format"] = "something-else";
  EXPECT_NE(message(j).find("format: must be"), std::string::npos);
  // On another map, or with the seeker in a wall, the replay says so.
  DecisionCase c = decision_case_from_json(good);
  c.map = "crossroad";
  EXPECT_THROW(replan(*env(), c), std::invalid_argument);
  c = decision_case_from_json(good);
  c.seeker.cell = {0, 0};
  EXPECT_THROW(replan(*env(), c), std::invalid_argument);
}

TEST(DecisionCase, TheRulesReadBackFromTheirJson) {
  for (const Rules& r : {project_rules(), paper_rules()})
    EXPECT_EQ(rules_from_json(rules_json(r)), r);
  Rules r;
  r.view_angle_degrees = 120;
  r.view_range_cells = 6;
  EXPECT_EQ(rules_from_json(rules_json(r)), r);
  EXPECT_THROW(rules_from_json(R"({"catch": "never"})"), std::invalid_argument);
  EXPECT_THROW(rules_from_json(R"({"colour": "red"})"), std::invalid_argument);
  EXPECT_THROW(rules_from_json(R"({"view_range": -1})"), std::invalid_argument);
}

}  // namespace
}  // namespace cdp
