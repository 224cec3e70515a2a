// mechanism.md and mechanism.json, from rows made by hand: every column's form, n/a where a
// method has no CDP term, "-" and null for what was not measured.

#include "report/mechanism.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cdp::report {
namespace {

MechanismRow mechanism_row(std::string map, std::string method, int episodes, int plans) {
  MechanismRow m;
  m.map = std::move(map);
  m.method = std::move(method);
  m.episodes = episodes;
  m.plans = plans;
  return m;
}

// A CDP seeker that measured everything, Baseline 2 (no CDP term, never seen at a CDP) and a
// cdp-watch seeker that never planned.
std::vector<MechanismRow> hand_made() {
  MechanismRow c = mechanism_row("m1", "cdp", 4, 10);
  c.changed_plans = 3;
  c.changed_share = 0.3;
  c.sightings = 10;
  c.sightings_per_episode = 2.5;
  c.unseen_share = 0.5;
  c.cdp_sightings = 3;
  c.cdp_entropy_drop = 0.25;
  c.other_sightings = 7;
  c.other_entropy_drop = 0.4 / 7;
  c.identified_rate = 0.75;
  c.mean_identified_step = 7;
  c.median_identified_step = 5;
  MechanismRow d = mechanism_row("m1", "distance", 2, 4);
  d.sightings = 4;
  d.sightings_per_episode = 2;
  d.unseen_share = 0.25;
  d.other_sightings = 4;
  d.other_entropy_drop = 0.2;
  d.identified_rate = 1;
  d.mean_identified_step = 7.5;
  d.median_identified_step = 7.5;
  return {mechanism_row("m0", "cdp-watch", 1, 0), c, d};
}

TEST(MechanismFiles, MarkdownHasTheParagraphAndARowPerMapAndMethod) {
  const std::string md = mechanism_markdown(hand_made());
  EXPECT_EQ(
      md.rfind("# The mechanism: what the CDP term changes and what the seeker learns\n\n", 0), 0u);
  EXPECT_NE(md.find("*changed*"), std::string::npos);  // the paragraph names the columns
  EXPECT_NE(md.find("| map | method | episodes | plans | changed | sightings / episode |"),
            std::string::npos);
  EXPECT_NE(md.find("| m1 | cdp | 4 | 10 | 0.300 | 2.50 | 0.500 | 0.250 (3) | 0.057 (7) | 0.750 | "
                    "7.00 | 5.0 |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| m1 | distance | 2 | 4 | n/a | 2.00 | 0.250 | - (0) | 0.200 (4) | 1.000 | "
                    "7.50 | 7.5 |\n"),
            std::string::npos)
      << md;
  // A method with the CDP term but no plans: no share, "-" rather than n/a.
  EXPECT_NE(md.find("| m0 | cdp-watch | 1 | 0 | - | 0.00 | - | - (0) | - (0) | 0.000 | - | - |\n"),
            std::string::npos)
      << md;
  EXPECT_LT(md.find("| m0 |"), md.find("| m1 | cdp |"));  // in the rows' order
}

TEST(MechanismFiles, JsonHoldsEveryFieldAndNullForWhatIsNotSet) {
  const auto j = nlohmann::json::parse(mechanism_json(hand_made()));
  ASSERT_EQ(j.size(), 3u);
  const auto& c = j[1];
  EXPECT_EQ(c["map"], "m1");
  EXPECT_EQ(c["method"], "cdp");
  EXPECT_EQ(c["episodes"], 4);
  EXPECT_EQ(c["plans"], 10);
  EXPECT_EQ(c["changed_plans"], 3);
  EXPECT_EQ(c["changed_share"], 0.3);
  EXPECT_EQ(c["sightings"], 10);
  EXPECT_EQ(c["sightings_per_episode"], 2.5);
  EXPECT_EQ(c["unseen_share"], 0.5);
  EXPECT_EQ(c["cdp_sightings"], 3);
  EXPECT_EQ(c["cdp_entropy_drop"], 0.25);
  EXPECT_EQ(c["other_sightings"], 7);
  EXPECT_EQ(c["other_entropy_drop"].get<double>(), 0.4 / 7);  // full precision
  EXPECT_EQ(c["identified_rate"], 0.75);
  EXPECT_EQ(c["mean_identified_step"], 7.0);
  EXPECT_EQ(c["median_identified_step"], 5.0);
  EXPECT_TRUE(j[2]["changed_share"].is_null());
  EXPECT_TRUE(j[2]["cdp_entropy_drop"].is_null());
  EXPECT_EQ(j[2]["median_identified_step"], 7.5);
  for (const char* key : {"changed_share", "unseen_share", "mean_identified_step"}) {
    EXPECT_TRUE(j[0][key].is_null()) << key;
  }
}

}  // namespace
}  // namespace cdp::report
