// The study file's reading and checks, the balanced Latin square, the balanced random order and
// the trials made for a participant.

#include "cdp/session/study_plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

namespace cdp::session {
namespace {

namespace fs = std::filesystem;

constexpr const char* kMinimal = R"(
name: s1
conditions:
  - {name: a, method: cdp}
  - {name: b, method: distance, seeker: {horizon: 4}}
  - {name: c, method: random}
maps: [m1, m2]
trials_per_condition: 4
texts: {consent: C, instructions: I, debrief: D}
completion: {code: X}
)";

// Two maps with their spots, as the server's maps folder would answer.
std::optional<std::vector<std::string>> spots(const std::string& map) {
  if (map == "m1") return std::vector<std::string>{"s1", "s2", "s3"};
  if (map == "m2") return std::vector<std::string>{"t1", "t2"};
  return std::nullopt;
}

std::string error_of(const std::string& yaml) {
  try {
    parse_study_plan(yaml, "study.yaml");
  } catch (const StudyFileError& e) {
    return e.what();
  }
  return "";
}

TEST(StudyPlan, TheShippedExampleReadsAndFitsTheShippedMaps) {
  const fs::path file = fs::path(CDP_MAPS_DIR) / ".." / "studies" / "example.yaml";
  const StudyPlan plan = load_study_plan(file);
  EXPECT_EQ(plan.conditions.size(), 3u);
  EXPECT_EQ(plan.conditions[0].seeker.method, "cdp");
  ASSERT_TRUE(plan.practice);
  EXPECT_EQ(plan.practice->seeker.method, "random");
  EXPECT_FALSE(plan.comprehension.empty());
  EXPECT_EQ(plan.questionnaire.back().required, false);
  EXPECT_NO_THROW(check_study_maps(
      plan,
      [](const std::string& m) -> std::optional<std::vector<std::string>> {
        if (!fs::exists(fs::path(CDP_MAPS_DIR) / (m + ".yaml"))) return std::nullopt;
        return std::vector<std::string>{"any"};
      },
      file.string()));
}

TEST(StudyPlan, ASeekerIsCheckedByTheRulesOfARoom) {
  const StudyPlan plan = parse_study_plan(kMinimal, "study.yaml");
  EXPECT_EQ(plan.conditions[1].seeker.seeker.given.at("horizon"), SettingValue(4));
  const std::string bad_method = error_of(std::string(kMinimal) + R"(
practice: {map: m1, method: teleport}
)");
  EXPECT_NE(bad_method.find("study.yaml: practice"), std::string::npos) << bad_method;
  EXPECT_NE(bad_method.find("cdp-watch"), std::string::npos) << bad_method;  // the methods listed
  std::string out_of_range = kMinimal;
  out_of_range.replace(out_of_range.find("horizon: 4"), 10, "horizon: 99");
  const std::string e = error_of(out_of_range);
  EXPECT_NE(e.find("conditions[1]"), std::string::npos) << e;
  EXPECT_NE(e.find("horizon"), std::string::npos) << e;
}

TEST(StudyPlan, EveryMistakeNamesTheFileAndTheField) {
  const std::map<std::string, std::pair<std::string, std::string>> cases{
      {"unknown top field", {std::string(kMinimal) + "colour: red\n", "colour: unknown field"}},
      {"not YAML", {"name: [", "not valid YAML"}},
      {"no conditions", {"name: s\nmaps: [m1]\n", "conditions: missing"}},
      {"bad counterbalance",
       {std::string(kMinimal) + "counterbalance: sometimes\n",
        "counterbalance: must be latin_square"}},
      {"trials out of range",
       {[] {
          std::string s = kMinimal;
          s.replace(s.find("trials_per_condition: 4"), 23, "trials_per_condition: 0");
          return s;
        }(),
        "trials_per_condition: must be between 1 and 100, not 0"}},
      {"a check answer past its choices",
       {std::string(kMinimal) + "comprehension:\n  - {question: Q, choices: [x, y], answer: 2}\n",
        "comprehension[0].answer: must be between 0 and 1"}},
      {"a likert with one label",
       {std::string(kMinimal) +
            "questionnaire:\n  - {id: q, kind: likert, text: T, labels: [low]}\n",
        "questionnaire[0].labels"}},
      {"an unknown item kind",
       {std::string(kMinimal) + "questionnaire:\n  - {id: q, kind: slider, text: T}\n",
        "questionnaire[0].kind: must be likert, choice or text, not \"slider\""}},
      {"an unknown condition field",
       {[] {
          std::string s = kMinimal;
          s.replace(s.find("{name: a, method: cdp}"), 22, "{name: a, method: cdp, colour: 1}");
          return s;
        }(),
        "conditions[0].colour: unknown field"}},
      {"a name given twice",
       {[] {
          std::string s = kMinimal;
          s.replace(s.find("{name: c"), 8, "{name: a");
          return s;
        }(),
        "conditions[2].name: \"a\" is given twice"}},
      {"no completion",
       {[] {
          std::string s = kMinimal;
          s.replace(s.find("completion: {code: X}"), 21, "completion: {}");
          return s;
        }(),
        "completion: needs a code, a redirect, or both"}},
  };
  for (const auto& [what, c] : cases) {
    const std::string e = error_of(c.first);
    EXPECT_EQ(e.rfind("study.yaml: ", 0), 0u) << what << ": " << e;
    EXPECT_NE(e.find(c.second), std::string::npos) << what << ": " << e;
  }
}

TEST(StudyPlan, MapsAndStrategiesAreCheckedAgainstTheMapsThereAre) {
  StudyPlan plan = parse_study_plan(kMinimal, "study.yaml");
  EXPECT_NO_THROW(check_study_maps(plan, spots, "study.yaml"));
  plan.maps.push_back("nowhere");
  EXPECT_THROW(
      {
        try {
          check_study_maps(plan, spots, "study.yaml");
        } catch (const StudyFileError& e) {
          EXPECT_NE(std::string(e.what()).find("maps[2]: no map named \"nowhere\""),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      StudyFileError);
  plan.maps = {"m1", "m2"};
  plan.strategies = {"s1"};  // not a spot of m2
  try {
    check_study_maps(plan, spots, "study.yaml");
    FAIL() << "accepted a strategy m2 does not have";
  } catch (const StudyFileError& e) {
    EXPECT_NE(
        std::string(e.what()).find("\"s1\" is not a hiding spot of the map \"m2\" (it has t1, t2)"),
        std::string::npos)
        << e.what();
  }
}

// Williams' design: every row a permutation, every condition once at each position, and every
// ordered pair (x then y) adjacent equally often over the square's rows.
TEST(StudyPlan, TheLatinSquareIsBalancedForFirstOrderCarryOver) {
  for (int n = 2; n <= 7; ++n) {
    const int rows = latin_square_rows(n);
    EXPECT_EQ(rows, n % 2 == 0 ? n : 2 * n);
    std::map<std::pair<int, int>, int> follows;
    std::vector<std::map<int, int>> at(static_cast<std::size_t>(n));
    for (int r = 0; r < rows; ++r) {
      const auto row = latin_square_row(n, r);
      ASSERT_EQ(row.size(), static_cast<std::size_t>(n));
      EXPECT_EQ(std::set<int>(row.begin(), row.end()).size(), static_cast<std::size_t>(n));
      for (int j = 0; j < n; ++j)
        ++at[static_cast<std::size_t>(j)][row[static_cast<std::size_t>(j)]];
      for (int j = 0; j + 1 < n; ++j)
        ++follows[{row[static_cast<std::size_t>(j)], row[static_cast<std::size_t>(j) + 1]}];
    }
    EXPECT_EQ(follows.size(), static_cast<std::size_t>(n * (n - 1))) << "n = " << n;
    const int each = follows.begin()->second;
    for (const auto& [pair, count] : follows) EXPECT_EQ(count, each) << "n = " << n;
    for (const auto& position : at)
      for (const auto& [c, count] : position) EXPECT_EQ(count, rows / n) << "n = " << n;
    EXPECT_EQ(latin_square_row(n, rows), latin_square_row(n, 0));  // the rows repeat
  }
}

TEST(StudyPlan, ABalancedRandomOrderIsOneGivenLeastSoFar) {
  StudyPlan plan = parse_study_plan(kMinimal, "study.yaml");
  plan.counterbalance = Counterbalance::BalancedRandom;
  std::vector<std::vector<int>> earlier;
  for (int i = 0; i < 6; ++i) earlier.push_back(condition_order(plan, i, earlier));
  // The first 3! participants get the 6 orders, each once.
  EXPECT_EQ(std::set<std::vector<int>>(earlier.begin(), earlier.end()).size(), 6u);
  // The same participant number and history give the same order; another seed may not.
  const auto again = condition_order(plan, 6, earlier);
  EXPECT_EQ(condition_order(plan, 6, earlier), again);
}

TEST(StudyPlan, EveryConditionPlaysTheSameMapsAndStrategies) {
  const StudyPlan plan = parse_study_plan(kMinimal, "study.yaml");
  const std::vector<int> order{2, 0, 1};
  const auto trials = plan_trials(plan, spots, "P-9", 4, order);
  ASSERT_EQ(trials.size(), 12u);
  std::map<std::string, std::multiset<std::pair<std::string, std::string>>> played;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const auto& t = trials[i];
    EXPECT_EQ(t.number, static_cast<int>(i));
    EXPECT_FALSE(t.practice);
    EXPECT_EQ(t.room.participant, "P-9");
    EXPECT_EQ(t.room.hider, HiderKind::Person);
    ASSERT_TRUE(t.room.seed);
    played[t.condition].insert({t.room.map, t.room.strategy});
    // Blocked: the conditions in the order given, four trials each.
    EXPECT_EQ(t.condition, plan.conditions[static_cast<std::size_t>(order[i / 4])].name);
    EXPECT_EQ(t.room.method, plan.conditions[static_cast<std::size_t>(order[i / 4])].seeker.method);
  }
  EXPECT_EQ(played["a"], played["b"]);
  EXPECT_EQ(played["a"], played["c"]);
  // Both maps, two trials each per condition.
  EXPECT_EQ(std::count_if(played["a"].begin(), played["a"].end(),
                          [](const auto& p) { return p.first == "m2"; }),
            2);
  // The same participant gets the same trials; the seeds differ between trials.
  const auto again = plan_trials(plan, spots, "P-9", 4, order);
  for (std::size_t i = 0; i < trials.size(); ++i) {
    EXPECT_EQ(again[i].room.seed, trials[i].room.seed);
    EXPECT_EQ(again[i].room.strategy, trials[i].room.strategy);
  }
  std::set<std::uint64_t> seeds;
  for (const auto& t : trials) seeds.insert(*t.room.seed);
  EXPECT_EQ(seeds.size(), trials.size());
}

TEST(StudyPlan, UnblockedTrialsTakeTheConditionsInTurnAfterThePractice) {
  StudyPlan plan = parse_study_plan(
      std::string(kMinimal) + "blocked: false\npractice: {map: m2, trials: 2}\n", "study.yaml");
  const auto trials = plan_trials(plan, spots, "P", 0, {1, 2, 0});
  ASSERT_EQ(trials.size(), 14u);
  EXPECT_TRUE(trials[0].practice && trials[1].practice);
  EXPECT_EQ(trials[0].room.map, "m2");
  EXPECT_EQ(trials[0].room.strategy, "t1");  // the map's first spot when none is named
  EXPECT_EQ(trials[0].room.method, "random");
  for (std::size_t i = 2; i < trials.size(); ++i)
    EXPECT_EQ(trials[i].condition, std::string(1, "bca"[(i - 2) % 3])) << i;
}

}  // namespace
}  // namespace cdp::session
