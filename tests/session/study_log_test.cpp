// The study tables: registration and assignment, progress, answers and events, the sessions of a
// trial, and the per-trial and per-step exports.

#include "cdp/session/study_log.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cdp/session/export_command.hpp"
#include "cdp/session/session_log.hpp"

namespace cdp::session {
namespace {

namespace fs = std::filesystem;

class StudyLogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cdp_study_log_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    file_ = dir_ / "sessions.sqlite";
    log_ = std::make_unique<SessionLog>(file_);
  }
  void TearDown() override {
    log_.reset();
    fs::remove_all(dir_);
  }

  // Two trials: a practice one and one of condition "a".
  static StudyLog::Assign two_trials(int* calls = nullptr) {
    return [calls](int number, const std::vector<std::vector<std::string>>& earlier) {
      if (calls) ++*calls;
      EXPECT_EQ(static_cast<std::size_t>(number), earlier.size());
      std::vector<StudyTrial> trials(2);
      trials[0] = {0,       true, "practice", "random",          "crossroad",
                   "north", 11,   "{}",       {"north", "south"}};
      trials[1] = {1, false, "a", "cdp", "office", "desk", 12, "{}", {"desk", "plant", "door"}};
      return std::pair{std::vector<std::string>{number % 2 ? "b" : "a", number % 2 ? "a" : "b"},
                       trials};
    };
  }

  // A session played for a trial, with `steps` steps, ended with `outcome` (none: still open).
  std::int64_t play(const std::string& pid, int trial, int steps,
                    std::optional<std::string> outcome) {
    SessionInfo info;
    info.room = "R";
    info.map = trial == 0 ? "crossroad" : "office";
    info.method = "cdp";
    info.hider_kind = "person";
    info.participant = pid;
    info.config_json = "{}";
    info.started_at = "2026-01-01T10:00:00Z";
    info.study = "s";
    info.trial = trial;
    const auto id = log_->begin_session(info);
    for (int n = 1; n <= steps; ++n) {
      StepRecord r;
      r.step = n;
      r.hider_heading = 2;   // N
      r.seeker_heading = 7;  // SE
      r.hider_action = "N";
      r.seeker_action = "SE";
      r.belief = trial == 0 ? std::vector<double>{0.25, 0.75} : std::vector<double>{0.5, 0.3, 0.2};
      log_->append_step(id, r);
    }
    if (outcome) log_->end_session(id, *outcome, steps, "2026-01-01T10:05:00Z");
    return id;
  }

  fs::path dir_, file_;
  std::unique_ptr<SessionLog> log_;
};

TEST_F(StudyLogTest, AParticipantIsNumberedAndAssignedOnceAtFirstSight) {
  StudyLog study(file_);
  int calls = 0;
  const auto first = study.register_participant("s", "P1", "consent", "t0", two_trials(&calls));
  const auto second = study.register_participant("s", "P2", "consent", "t1", two_trials(&calls));
  const auto again = study.register_participant("s", "P1", "consent", "t2", two_trials(&calls));
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(first.number, 0);
  EXPECT_EQ(second.number, 1);
  EXPECT_EQ(again.number, 0);
  EXPECT_EQ(again.created_at, "t0");
  EXPECT_EQ(first.condition_order, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(second.condition_order, (std::vector<std::string>{"b", "a"}));
  // Another study numbers its own participants from 0.
  EXPECT_EQ(study.register_participant("other", "P1", "consent", "t3", two_trials()).number, 0);
  const auto trials = study.trials("s", "P1");
  ASSERT_EQ(trials.size(), 2u);
  EXPECT_TRUE(trials[0].practice);
  EXPECT_EQ(trials[1].strategies, (std::vector<std::string>{"desk", "plant", "door"}));
  EXPECT_EQ(study.studies(), (std::vector<std::string>{"other", "s"}));
}

TEST_F(StudyLogTest, ProgressAnswersAndEventsAreKept) {
  StudyLog study(file_);
  study.register_participant("s", "P1", "consent", "t0", two_trials());
  study.set_progress("s", "P1", "trial", 1, "t5");
  study.add_response("s", "P1", "questionnaire", "effort", "5", "t6");
  study.add_event("s", "P1", "reload", R"({"page":"play"})", "t7");
  const auto p = study.participant("s", "P1");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->stage, "trial");
  EXPECT_EQ(p->trial, 1);
  EXPECT_EQ(p->updated_at, "t5");
  EXPECT_FALSE(study.participant("s", "nobody"));
  // A response of a kind the table does not take is refused, not stored.
  EXPECT_THROW(study.add_response("s", "P1", "mood", "x", "1", "t8"), std::runtime_error);
}

TEST_F(StudyLogTest, TheAnswersTableHasEveryAnswerInOrder) {
  StudyLog study(file_);
  study.register_participant("s", "P1", "consent", "t0", two_trials());
  study.add_response("s", "P1", "consent", "agree", "true", "t1");
  study.add_response("s", "P1", "check", "answers", "[1,0]", "t2");
  study.add_response("s", "P1", "questionnaire", "comments", "\"fun, hard\"", "t3");
  std::ostringstream csv;
  study.export_answers(csv, "s", "csv");
  EXPECT_EQ(csv.str(),
            "study,participant,participant_number,kind,item,value,answered_at\r\n"
            "s,P1,0,consent,agree,true,t1\r\n"
            "s,P1,0,check,answers,\"[1,0]\",t2\r\n"
            "s,P1,0,questionnaire,comments,\"\"\"fun, hard\"\"\",t3\r\n");
}

TEST_F(StudyLogTest, TheTrialsTableCountsTheFirstFinishedAttempt) {
  StudyLog study(file_);
  study.register_participant("s", "P1", "consent", "t0", two_trials());
  play("P1", 0, 3, "abandoned");
  const auto counted = play("P1", 0, 4, "escaped");
  play("P1", 1, 2, std::nullopt);  // still being played
  std::ostringstream csv;
  study.export_trials(csv, "s", "csv");
  std::istringstream lines(csv.str());
  std::string header, practice, trial, extra;
  std::getline(lines, header);
  std::getline(lines, practice);
  std::getline(lines, trial);
  EXPECT_FALSE(std::getline(lines, extra));
  EXPECT_EQ(header.rfind("study,participant,participant_number,trial,practice,condition", 0), 0u);
  EXPECT_NE(practice.find(",11,0,2," + std::to_string(counted) + ",escaped,false,4,"),
            std::string::npos)
      << practice;
  EXPECT_NE(trial.find("s,P1,0,1,false,a,cdp,office,desk,12,0,1,"), std::string::npos) << trial;

  std::ostringstream jsonl;
  study.export_trials(jsonl, "s", "jsonl");
  const auto row = nlohmann::json::parse(jsonl.str().substr(0, jsonl.str().find('\n')));
  EXPECT_EQ(row.at("attempts"), 2);
  EXPECT_EQ(row.at("outcome"), "escaped");
  EXPECT_EQ(row.at("caught"), false);
}

TEST_F(StudyLogTest, TheStepsTableNamesTheBeliefByStrategyAndHeadingsByCompass) {
  StudyLog study(file_);
  study.register_participant("s", "P1", "consent", "t0", two_trials());
  play("P1", 0, 2, "caught");
  play("P1", 1, 1, "escaped");
  std::ostringstream out;
  study.export_steps(out, "s", "jsonl");
  std::vector<nlohmann::json> rows;
  std::istringstream lines(out.str());
  for (std::string line; std::getline(lines, line);) rows.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at("hider_heading"), "N");
  EXPECT_EQ(rows[0].at("seeker_heading"), "SE");
  EXPECT_EQ(rows[0].at("belief_south"), 0.75);
  EXPECT_EQ(rows[2].at("condition"), "a");
  EXPECT_EQ(rows[2].at("belief_plant"), 0.3);

  std::ostringstream csv;
  study.export_steps(csv, "s", "csv");
  const std::string header = csv.str().substr(0, csv.str().find("\r\n"));
  EXPECT_NE(header.find(",belief_north,belief_south,belief_desk,belief_plant,belief_door"),
            std::string::npos)
      << header;
}

TEST_F(StudyLogTest, TheExportCommandNamesAStudyThatIsNotThere) {
  { StudyLog(file_).register_participant("pilot", "P1", "consent", "t0", two_trials()); }
  std::ostringstream out;
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(study_export_command(file_, "pilto", "trials", "csv", out), 1);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("'pilto'"), std::string::npos) << err;
  EXPECT_NE(err.find("its studies: pilot"), std::string::npos) << err;
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(study_export_command(file_, "pilot", "moods", "csv", out), 1);
  EXPECT_NE(::testing::internal::GetCapturedStderr().find(
                "the tables are trials, steps, events and answers"),
            std::string::npos);
  EXPECT_EQ(study_export_command(file_, "pilot", "trials", "csv", out), 0);
  const std::string written = out.str();
  EXPECT_EQ(std::count(written.begin(), written.end(), '\n'), 3);  // the header and 2 trials
}

TEST_F(StudyLogTest, AFileWithoutTheStudyTablesIsRefused) {
  const fs::path other = dir_ / "other.sqlite";
  { std::ofstream(other) << ""; }
  EXPECT_THROW(StudyLog{other}, std::runtime_error);
}

}  // namespace
}  // namespace cdp::session
