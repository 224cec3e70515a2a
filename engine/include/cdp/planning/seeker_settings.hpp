#pragma once
// The seeker's settings, written once: every field of SeekerConfig (seekers.hpp) with the names it
// goes by and its one range. Everything that reads or writes a seeker's settings goes through this
// table:
//
// - the session log's and the study folders' config (seeker_config_json, read back by
//   seeker_config_from_json for the replay), under `key`;
// - cdp-sim's command line (its flag, help and default) and its sweep axes (the flag's name);
// - a room request's "seeker" object (POST /api/rooms, session/protocol.hpp), under `room_name`.
//
// A field without a flag or a room name is not a knob: the method's name sets it (influence,
// watch, apply_method) or it is the planner's constant that the log records so that a replay
// plays what was played (cost_offset, alternatives, search).
//
// The header names SeekerConfig without including it, so that the protocol, which speaks of
// settings, does not compile the planner.

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace cdp {

struct SeekerConfig;

enum class SettingKind {
  Integer,  // a whole number in [lo, hi]
  Number,   // a real number in [lo, hi]
  Flag,     // true or false
  Choice,   // one of `choices`
};

// A setting's value: bool for a Flag, int for an Integer, double for a Number, the name for a
// Choice.
using SettingValue = std::variant<bool, int, double, std::string>;

struct SeekerSetting {
  std::string_view key;        // in the config JSON, "part.field" or "field": "rhp.horizon"
  std::string_view room_name;  // in a room request's "seeker"; empty: a room cannot set it
  std::string_view flag;       // on cdp-sim's command line, "--horizon"; empty: no flag
  std::string_view help;       // the flag's help
  SettingKind kind = SettingKind::Number;
  double lo = 0, hi = 0;                  // Integer and Number, inclusive
  std::vector<std::string_view> choices;  // Choice
  // The value the seeker had before the field was logged, for configs that lack it (logs written
  // before the setting existed); none when every config has it.
  std::optional<SettingValue> before_logged;
  SettingValue (*get)(const SeekerConfig&) = nullptr;
  void (*set)(SeekerConfig&, const SettingValue&) = nullptr;
};

// Every setting, in the order the command line's help lists them.
const std::vector<SeekerSetting>& seeker_settings();
// The setting with that flag ("--horizon") or room name ("horizon"), if any.
const SeekerSetting* seeker_setting_by_flag(std::string_view flag);
const SeekerSetting* seeker_setting_by_room_name(std::string_view name);

// What a value of the setting must be, for messages: "an integer between 1 and 12", "a number
// between 0 and 0.1", "true or false", "state or action".
std::string setting_expects(const SeekerSetting& setting);

// A value as text (the command line's default, a sweep cell's label): 5, 0.95, true, state.
std::string setting_text(const SettingValue& value);

// A value as JSON: a boolean, an integer, a number or a string.
nlohmann::json setting_json(const SettingValue& value);

// Reads a value written as text (a flag, a sweep value) or as JSON (a log's config, a room
// request). On success sets `out` and returns none; otherwise returns what is wrong, without the
// field's name, e.g. "must be an integer between 1 and 12, not 13", for the caller to prefix
// with the name it was given by.
std::optional<std::string> setting_from_text(const SeekerSetting& setting, std::string_view text,
                                             SettingValue& out);
std::optional<std::string> setting_from_json(const SeekerSetting& setting,
                                             const nlohmann::json& value, SettingValue& out);

}  // namespace cdp
