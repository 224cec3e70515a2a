// The study's report: steps to catch per condition with escapes as the step limit, practice and
// unfinished trials left out, the two standard errors, and the files it writes.

#include "cdp/session/study_report.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cdp/session/session_log.hpp"

namespace cdp::session {
namespace {

namespace fs = std::filesystem;

class StudyReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cdp_study_report_test_" + std::to_string(::getpid()) + "_" +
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

  // A participant with a practice trial and trials 1..conditions.size() under those conditions,
  // each with a step limit of 100.
  void assign(StudyLog& study, const std::string& pid, const std::vector<std::string>& conditions) {
    study.register_participant("s", pid, "consent", "t", [&](int, const auto&) {
      std::vector<StudyTrial> trials;
      trials.push_back(
          {0, true, "practice", "random", "m", "a", 1, R"({"step_limit":100})", {"a"}});
      for (std::size_t i = 0; i < conditions.size(); ++i)
        trials.push_back({static_cast<int>(i) + 1,
                          false,
                          conditions[i],
                          conditions[i] == "x" ? "cdp" : "distance",
                          "m",
                          "a",
                          2,
                          R"({"step_limit":100})",
                          {"a"}});
      return std::pair{conditions, trials};
    });
  }
  void play(const std::string& pid, int trial, int steps, const std::string& outcome) {
    SessionInfo info;
    info.room = "R";
    info.map = "m";
    info.method = "cdp";
    info.hider_kind = "person";
    info.participant = pid;
    info.config_json = "{}";
    info.started_at = "t";
    info.study = "s";
    info.trial = trial;
    const auto id = log_->begin_session(info);
    log_->end_session(id, outcome, steps, "t");
  }

  fs::path dir_, file_;
  std::unique_ptr<SessionLog> log_;
};

TEST_F(StudyReportTest, AnEscapeCountsAsTheStepLimitAndPracticeIsLeftOut) {
  StudyLog study(file_);
  assign(study, "A", {"x", "y"});
  assign(study, "B", {"y", "x"});
  play("A", 0, 3, "caught");      // practice: left out
  play("A", 1, 20, "caught");     // x
  play("A", 2, 40, "escaped");    // y: counts as 100
  play("B", 1, 30, "abandoned");  // y, not finished
  play("B", 2, 10, "caught");     // x
  const auto results = study_results(study, "s");
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].condition, "x");
  EXPECT_EQ(results[0].method, "cdp");
  EXPECT_EQ(results[0].trials, 2);
  EXPECT_EQ(results[0].caught, 2);
  EXPECT_DOUBLE_EQ(results[0].mean, 15);
  EXPECT_DOUBLE_EQ(results[0].se, 5);  // sd of {10, 20} is sqrt(50); / sqrt(2)
  EXPECT_EQ(results[0].participants, 2);
  EXPECT_DOUBLE_EQ(results[0].participant_se, 5);
  EXPECT_EQ(results[1].condition, "y");
  EXPECT_EQ(results[1].trials, 1);
  EXPECT_EQ(results[1].caught, 0);
  EXPECT_EQ(results[1].unfinished, 1);
  EXPECT_DOUBLE_EQ(results[1].mean, 100);
  EXPECT_DOUBLE_EQ(results[1].se, 0);
}

TEST_F(StudyReportTest, TheCommandWritesTheTableTheCsvAndTheFigure) {
  {
    StudyLog study(file_);
    assign(study, "A", {"x", "y"});
    play("A", 1, 27, "caught");
    play("A", 2, 51, "caught");
  }
  std::ostringstream out;
  const fs::path report = dir_ / "report";
  ASSERT_EQ(study_report_command(file_, "s", report, out), 0);
  EXPECT_NE(out.str().find("| x | cdp | 27.0 ± 0.0 |"), std::string::npos) << out.str();
  EXPECT_TRUE(fs::exists(report / "report.md"));
  EXPECT_GT(fs::file_size(report / "steps-to-catch.png"), 1000u);
  std::ifstream csv(report / "steps-to-catch.csv");
  std::string header, x;
  std::getline(csv, header);
  std::getline(csv, x);
  EXPECT_EQ(x, "x,cdp,1,1,0,27.000,0.000,1,0.000");
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(study_report_command(file_, "nope", report, out), 1);
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("cdp-server report: "),
            std::string::npos);
}

}  // namespace
}  // namespace cdp::session
