// The seeker's settings codec: one table that the log, the command line, the sweep and the room
// requests all read, so each field's names and range are written once.

#include "cdp/planning/seeker_settings.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "cdp/planning/seekers.hpp"

namespace cdp {
namespace {

using nlohmann::json;

// The log's format as the sessions and study folders written so far have it (docs/results/*/
// settings.json): the codec must write it byte for byte, or older logs and new ones would differ.
TEST(SeekerSettings, TheConfigJsonIsTheLogsFormat) {
  EXPECT_EQ(seeker_config_json(SeekerConfig{}),
            R"({"belief":{"floor":0.0001,"likelihood":"state","switching":0.0},)"
            R"("explore_ties":"nearest","rhp":{"alternatives":3,"approach_distance":2,)"
            R"("cdp_radius":8,"cone_penalty":4,"cost_offset":1.0,"horizon":5,"influence":true,)"
            R"("intercept_belief":0.95,"lambda_cdp":1.0,"lambda_task":1.0,"lambda_watch":16.0,)"
            R"("watch":false},"search":"merged"})");
}

TEST(SeekerSettings, NamesAreUniqueAndEveryKnobHasAFlag) {
  std::set<std::string_view> keys, flags, rooms;
  for (const SeekerSetting& s : seeker_settings()) {
    EXPECT_TRUE(keys.insert(s.key).second) << s.key;
    if (!s.flag.empty()) {
      EXPECT_TRUE(flags.insert(s.flag).second) << s.flag;
      EXPECT_EQ(s.flag.substr(0, 2), "--") << s.flag;
      EXPECT_FALSE(s.help.empty()) << s.flag;
      EXPECT_EQ(seeker_setting_by_flag(s.flag), &s);
    }
    if (!s.room_name.empty()) {
      EXPECT_TRUE(rooms.insert(s.room_name).second) << s.room_name;
      EXPECT_FALSE(s.flag.empty()) << s.room_name << ": a room's setting the CLI cannot set";
      EXPECT_EQ(seeker_setting_by_room_name(s.room_name), &s);
    }
  }
  // The names a room request takes: the paper's method's, and cdp-watch's two weights.
  EXPECT_EQ(rooms,
            (std::set<std::string_view>{"horizon", "lambda_cdp", "lambda_task", "cdp_radius",
                                        "approach", "cone_penalty", "likelihood", "switching",
                                        "belief_floor", "lambda_watch", "intercept_belief"}));
  EXPECT_EQ(seeker_setting_by_flag("--theta"), nullptr);  // the CDP map's, not the seeker's
  EXPECT_EQ(seeker_setting_by_room_name("approach_distance"), nullptr);
}

// A value other than the default for every field, as text.
std::string other_value(const SeekerSetting& s, const SeekerConfig& c) {
  const SettingValue now = s.get(c);
  switch (s.kind) {
    case SettingKind::Flag:
      return std::get<bool>(now) ? "false" : "true";
    case SettingKind::Integer: {
      const int lo = static_cast<int>(s.lo);
      return std::to_string(std::get<int>(now) == lo ? lo + 1 : lo);
    }
    case SettingKind::Number:
      return std::get<double>(now) == s.hi ? "0" : setting_text(s.hi);
    case SettingKind::Choice:
      return std::string(std::get<std::string>(now) == s.choices[0] ? s.choices[1] : s.choices[0]);
  }
  return "";
}

// Every field changed from the text form reads back from the log's JSON as it was set, and each
// set changes only its own field.
TEST(SeekerSettings, EveryFieldRoundTripsThroughTextAndTheLog) {
  SeekerConfig c;
  for (const SeekerSetting& s : seeker_settings()) {
    SCOPED_TRACE(std::string(s.key));
    const std::string before = seeker_config_json(c);
    SettingValue v;
    ASSERT_FALSE(setting_from_text(s, other_value(s, c), v).has_value());
    s.set(c, v);
    EXPECT_EQ(s.get(c), v);
    EXPECT_NE(seeker_config_json(c), before);
    const json diff = json::diff(json::parse(before), json::parse(seeker_config_json(c)));
    EXPECT_EQ(diff.size(), 1u) << diff.dump();
  }
  const SeekerConfig back = seeker_config_from_json(seeker_config_json(c));
  EXPECT_EQ(seeker_config_json(back), seeker_config_json(c));
  EXPECT_EQ(back.rhp.approach_distance, c.rhp.approach_distance);
  EXPECT_EQ(back.search, c.search);
  EXPECT_EQ(back.belief.likelihood, c.belief.likelihood);
}

TEST(SeekerSettings, TextOutsideItsRangeOrKindIsRefusedWithWhatItMustBe) {
  auto error_of = [](std::string_view flag, std::string_view text) {
    SettingValue v;
    return setting_from_text(*seeker_setting_by_flag(flag), text, v).value_or("no error");
  };
  EXPECT_EQ(error_of("--horizon", "13"), "must be an integer between 1 and 12, not '13'");
  EXPECT_EQ(error_of("--horizon", "0"), "must be an integer between 1 and 12, not '0'");
  EXPECT_EQ(error_of("--horizon", "2.5"), "must be an integer between 1 and 12, not '2.5'");
  EXPECT_EQ(error_of("--horizon", ""), "must be an integer between 1 and 12, not ''");
  EXPECT_EQ(error_of("--belief-floor", "0.5"), "must be a number between 0 and 0.1, not '0.5'");
  EXPECT_EQ(error_of("--lambda-cdp", "-1"), "must be a number between 0 and 1000000, not '-1'");
  EXPECT_EQ(error_of("--lambda-cdp", "nan"), "must be a number between 0 and 1000000, not 'nan'");
  EXPECT_EQ(error_of("--likelihood", "both"), "must be state or action, not 'both'");
  EXPECT_EQ(error_of("--explore-ties", "far"), "must be nearest, random or order, not 'far'");
  EXPECT_EQ(error_of("--horizon", "12"), "no error");
  EXPECT_EQ(error_of("--belief-floor", "0.1"), "no error");
}

TEST(SeekerSettings, JsonOfTheWrongKindOrRangeIsRefused) {
  auto error_of = [](std::string_view room_name, const json& value) {
    SettingValue v;
    return setting_from_json(*seeker_setting_by_room_name(room_name), value, v)
        .value_or("no error");
  };
  EXPECT_EQ(error_of("horizon", 13), "must be an integer between 1 and 12, not 13");
  EXPECT_EQ(error_of("horizon", 2.5), "must be an integer between 1 and 12, not 2.5");
  EXPECT_EQ(error_of("horizon", "5"), "must be an integer between 1 and 12, not \"5\"");
  EXPECT_EQ(error_of("horizon", 1e30), "must be an integer between 1 and 12, not 1e+30");
  EXPECT_EQ(error_of("horizon", 18446744073709551615u),
            "must be an integer between 1 and 12, not 18446744073709551615");
  EXPECT_EQ(error_of("likelihood", 1), "must be state or action, not 1");
  EXPECT_EQ(error_of("switching", true), "must be a number between 0 and 1, not true");
  EXPECT_EQ(error_of("lambda_cdp", 3), "no error");  // an integer is a number
  SettingValue v;
  ASSERT_FALSE(setting_from_json(*seeker_setting_by_room_name("lambda_cdp"), 3, v));
  EXPECT_EQ(v, SettingValue(3.0));
}

// A log from before a setting existed replays with the value the seeker then had; a field every
// log has is required, and a bad one is named.
TEST(SeekerSettings, OlderLogsReadWithTheValuesTheyWerePlayedWith) {
  json logged = json::parse(seeker_config_json(SeekerConfig{}));
  json old = logged;
  for (const char* key : {"watch", "lambda_watch", "intercept_belief"}) old["rhp"].erase(key);
  old.erase("explore_ties");
  const SeekerConfig c = seeker_config_from_json(old.dump());
  EXPECT_FALSE(c.rhp.watch);
  EXPECT_DOUBLE_EQ(c.rhp.lambda_watch, RhpConfig{}.lambda_watch);
  EXPECT_EQ(c.explore_ties, ExploreTies::Order);  // the map's order, as then

  auto error_of = [](const json& j) {
    try {
      seeker_config_from_json(j.dump());
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  json missing = logged;
  missing["rhp"].erase("lambda_cdp");
  EXPECT_EQ(error_of(missing), "missing field \"rhp.lambda_cdp\"");
  json bad = logged;
  bad["rhp"]["watch"] = 1;
  EXPECT_EQ(error_of(bad), "\"rhp.watch\" must be true or false, not 1");
  bad = logged;
  bad["belief"] = 3;
  EXPECT_EQ(error_of(bad), "\"belief\" must be an object");
  EXPECT_EQ(error_of(json::array()), "it is not a JSON object");
  bad = logged;
  bad["search"] = "deep";
  EXPECT_EQ(error_of(bad), "\"search\" must be merged or tree, not \"deep\"");
}

}  // namespace
}  // namespace cdp
