#pragma once
// A human-subject study as its YAML file states it (docs/study.md): the conditions, the maps and
// strategies, the counterbalancing, the texts, the comprehension check, the questionnaire and
// the completion; and the assignment that turns it into one participant's list of trials.
//
// Everything here is pure: the same file, participant number and earlier assignments give the
// same trials, so a participant's trials can be rebuilt from the log at any time.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cdp/session/protocol.hpp"

namespace cdp::session {

// A study file that cannot be used: the message names the file, the field and what was wrong.
struct StudyFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct StudyCondition {
  std::string name;    // for the data only: never sent to a participant
  RoomRequest seeker;  // the method and the seeker's settings (the other fields unused)
};

struct CheckQuestion {
  std::string question;
  std::vector<std::string> choices;
  int answer = 0;  // the index of the right choice
};

enum class ItemKind { Likert, Choice, Text };
std::string_view item_kind_name(ItemKind kind);

struct QuestionnaireItem {
  std::string id;
  ItemKind kind = ItemKind::Text;
  std::string text;
  int scale = 7;                     // likert: 5 or 7
  std::vector<std::string> labels;   // likert: the two ends
  std::vector<std::string> choices;  // choice
  bool required = true;
};

struct PracticePlan {
  std::string map;
  RoomRequest seeker;    // method and settings; random by default
  std::string strategy;  // "" for the map's first hiding spot
  int trials = 1;
};

enum class Counterbalance { LatinSquare, BalancedRandom };

struct StudyPlan {
  std::string name;
  std::string title;
  std::uint64_t seed = 0;
  std::string participant_param = "participant";
  std::vector<StudyCondition> conditions;
  std::vector<std::string> maps;
  std::vector<std::string> strategies;  // empty: every hiding spot of the trial's map
  int trials_per_condition = 1;
  Counterbalance counterbalance = Counterbalance::LatinSquare;
  bool blocked = true;
  std::optional<PracticePlan> practice;
  int step_limit = kPaperStepLimit;
  int step_period_ms = 0;
  bool show_map = true;
  std::string consent, instructions, debrief;
  std::vector<CheckQuestion> comprehension;
  std::vector<QuestionnaireItem> questionnaire;
  std::string completion_code;
  std::string redirect;

  const StudyCondition* condition(std::string_view name) const;
};

// Reads and checks a study file (every field's type and range, no unknown field, the conditions'
// seekers by a room request's rules). `source` names it in errors. Throws StudyFileError.
StudyPlan parse_study_plan(std::string_view yaml, const std::string& source);
StudyPlan load_study_plan(const std::filesystem::path& file);

// The hiding spots' names of a map, or none when there is no such map.
using MapStrategies = std::function<std::optional<std::vector<std::string>>(const std::string&)>;
// Checks the plan's maps and strategies against the maps there are: every map exists, every
// strategy is a hiding spot of every map it may be asked on. Throws StudyFileError.
void check_study_maps(const StudyPlan& plan, const MapStrategies& strategies_of,
                      const std::string& source);

// Row `row` (taken mod the square's rows) of a balanced Latin square of n conditions (Williams'
// design): each condition is at each position, and follows each other one, equally often over
// the square's rows, which are n for even n and 2n for odd n (the rows and their mirror images).
std::vector<int> latin_square_row(int n, int row);
int latin_square_rows(int n);

// The conditions' order for participant number `number` (0, 1, ... in order of arrival):
// Latin square, or a seeded random order among those given least often so far (`earlier`, the
// orders of the participants before, as condition indices).
std::vector<int> condition_order(const StudyPlan& plan, int number,
                                 const std::vector<std::vector<int>>& earlier);

struct PlannedTrial {
  int number = 0;  // 0, 1, ... over the participant's practice and study trials
  bool practice = false;
  std::string condition;  // the condition's name ("practice" for a practice trial)
  RoomRequest room;       // the room to make: map, method, strategy, seed, limits, settings
};

// A participant's trials in the order played: the practice ones, then the study's, made from the
// condition order as docs/study.md says. The rooms are for a person, with the participant's ID.
std::vector<PlannedTrial> plan_trials(const StudyPlan& plan, const MapStrategies& strategies_of,
                                      const std::string& participant, int number,
                                      const std::vector<int>& order);

}  // namespace cdp::session
