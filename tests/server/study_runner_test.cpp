// A study run through the server's HTTP API as the study page drives it: the stages in order and
// refused out of order, the trials' rooms played by a hider over the WebSocket, what a
// participant may not see, the operator's status, and a restart mid-trial.

#include "study_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "cdp/session/session_log.hpp"
#include "cdp/session/study_log.hpp"
#include "server/test_server.hpp"

namespace cdp::server::test {
namespace {

// Two conditions, one trial each, a practice trial, one check question, and a short step limit
// so that a hider who stays escapes in a few steps (unless caught).
constexpr const char* kStudy = R"(
name: test-study
title: A test study
seed: 5
conditions:
  - {name: seeker-a, method: cdp, seeker: {horizon: 3}}
  - {name: seeker-b, method: distance}
maps: [small-dense-room]
trials_per_condition: 1
practice: {map: crossroad, trials: 1}
step_limit: 4
texts: {consent: "Agree?", instructions: "Play.", debrief: "Thanks."}
comprehension:
  - {question: "One press?", choices: [one step, many steps], answer: 0}
questionnaire:
  - {id: effort, kind: likert, text: "Effort?", scale: 5}
  - {id: how, kind: choice, text: "How?", choices: [fast, slow]}
  - {id: notes, kind: text, text: "Notes?", required: false}
completion: {code: DONE-1}
)";

class StudyServer {
 public:
  explicit StudyServer(const fs::path& db = {}) {
    server_ = std::make_unique<TestServer>(TestServer::fast_limits(), SeekerConfig{},
                                           [&](ServerConfig& c, const fs::path& dir) {
                                             write_file(dir / "study.yaml", kStudy);
                                             c.study = dir / "study.yaml";
                                             if (!db.empty()) c.db = db;
                                           });
  }
  unsigned short port() const { return server_->port(); }
  TestServer& server() { return *server_; }

  json get(const std::string& pid) {
    return http_request(port(), http::verb::get, "/api/study/participants/" + pid).body_json();
  }
  HttpResult post(const std::string& pid, const std::string& action,
                  const json& body = json::object()) {
    return http_request(port(), http::verb::post, "/api/study/participants/" + pid + "/" + action,
                        body.dump());
  }

 private:
  std::unique_ptr<TestServer> server_;
};

// Plays the room's game to its end as a hider who stays; the outcome.
std::string play_out(unsigned short port, const std::string& room) {
  WsClient hider(port);
  hider.hello("hider", room);
  for (;;) {
    const json m = hider.read(20s);
    if (m.at("type") == "end") return m.at("outcome");
    if (m.at("type") == "state" && m.at("status") == "running")
      hider.send({{"type", "action"}, {"step", m.at("step")}, {"action", "stay"}});
  }
}

// Takes a participant through consent and instructions to their first trial's gate.
void to_practice(StudyServer& s, const std::string& pid) {
  EXPECT_EQ(s.get(pid).at("stage"), "consent");
  EXPECT_EQ(s.post(pid, "consent", {{"agree", true}}).body_json().at("stage"), "instructions");
  EXPECT_EQ(s.post(pid, "instructions").body_json().at("stage"), "practice");
}

// Starts the current trial and plays it out; the stage after it.
std::string play_trial(StudyServer& s, const std::string& pid) {
  const HttpResult r = s.post(pid, "trial");
  EXPECT_EQ(r.status, 200) << r.body;
  const json trial = r.body_json().at("trial");
  EXPECT_EQ(trial.at("status"), "playing");
  const std::string outcome = play_out(s.port(), trial.at("room"));
  EXPECT_TRUE(outcome == "caught" || outcome == "escaped") << outcome;
  return s.get(pid).at("stage");
}

TEST(StudyRunner, AParticipantGoesFromConsentToTheCompletionCode) {
  StudyServer s;
  to_practice(s, "P1");
  EXPECT_EQ(s.get("P1").at("trial").at("practice"), true);
  EXPECT_EQ(play_trial(s, "P1"), "check");

  // A wrong answer sends them back to the instructions, then to the check again.
  json wrong = s.post("P1", "check", {{"answers", {1}}}).body_json();
  EXPECT_EQ(wrong.at("stage"), "instructions");
  EXPECT_EQ(wrong.at("check").at("passed"), false);
  EXPECT_EQ(s.get("P1").at("check").at("passed"), false);  // after a reload too
  EXPECT_EQ(s.post("P1", "instructions").body_json().at("stage"), "check");
  EXPECT_EQ(s.post("P1", "check", {{"answers", {0}}}).body_json().at("stage"), "trial");

  const json gate = s.get("P1").at("trial");
  EXPECT_EQ(gate.at("number"), 1);
  EXPECT_EQ(gate.at("of"), 2);
  EXPECT_EQ(gate.at("status"), "ready");
  EXPECT_EQ(play_trial(s, "P1"), "trial");
  EXPECT_EQ(s.get("P1").at("trial").at("number"), 2);
  EXPECT_EQ(play_trial(s, "P1"), "questionnaire");

  // A required item missing, or an answer not of its kind, is refused by name.
  HttpResult missing = s.post("P1", "questionnaire", {{"answers", {{"effort", 3}}}});
  EXPECT_EQ(missing.status, 400);
  EXPECT_EQ(missing.body_json().at("message"), "item \"how\" is required");
  HttpResult off_scale =
      s.post("P1", "questionnaire", {{"answers", {{"effort", 6}, {"how", "fast"}}}});
  EXPECT_EQ(off_scale.status, 400);
  EXPECT_NE(off_scale.body.find("effort"), std::string::npos) << off_scale.body;
  EXPECT_EQ(s.post("P1", "questionnaire", {{"answers", {{"effort", 5}, {"how", "slow"}}}})
                .body_json()
                .at("stage"),
            "debrief");
  const json done = s.post("P1", "debrief").body_json();
  EXPECT_EQ(done.at("stage"), "done");
  EXPECT_EQ(done.at("completion").at("code"), "DONE-1");
}

TEST(StudyRunner, AStepOutOfTurnIsRefusedAndChangesNothing) {
  StudyServer s;
  EXPECT_EQ(s.get("P2").at("stage"), "consent");
  const HttpResult early = s.post("P2", "trial");
  EXPECT_EQ(early.status, 400);
  EXPECT_NE(early.body.find("consent"), std::string::npos) << early.body;
  EXPECT_EQ(s.post("P2", "consent", {{"agree", "yes"}}).status, 400);
  EXPECT_EQ(s.get("P2").at("stage"), "consent");
  EXPECT_EQ(s.post("P2", "consent", {{"agree", false}}).body_json().at("stage"), "declined");
  EXPECT_EQ(s.post("P2", "consent", {{"agree", true}}).status, 400);  // declined stays declined
  EXPECT_EQ(http_request(s.port(), http::verb::get, "/api/study/participants/%ZZ").status, 400);
  // An ID with a slash, sent encoded as the pages send it, is an ID: "x/abort" is not a request
  // to abort x's trial, and its own steps are its own.
  EXPECT_EQ(s.get("x%2Fabort").at("stage"), "consent");
  EXPECT_EQ(s.post("x%2Fabort", "consent", {{"agree", true}}).body_json().at("stage"),
            "instructions");
  EXPECT_EQ(s.get("x%2Fabort").at("stage"), "instructions");
  EXPECT_EQ(s.get("x").at("stage"), "consent");
}

TEST(StudyRunner, NothingAParticipantGetsNamesTheCondition) {
  StudyServer s;
  to_practice(s, "P3");
  play_trial(s, "P3");
  s.post("P3", "check", {{"answers", {0}}});
  std::string seen = s.get("P3").dump();
  const json started = s.post("P3", "trial").body_json();
  seen += started.dump();
  const std::string room = started.at("trial").at("room");
  seen += http_request(s.port(), http::verb::get, "/api/rooms").body;
  seen += http_request(s.port(), http::verb::get, "/api/study").body;
  WsClient hider(s.port());
  seen += hider.hello("hider", room).dump();
  seen += hider.read().dump();  // the first state
  for (const std::string word : {"seeker-a", "seeker-b", "\"method\"", "distance", "horizon"})
    EXPECT_EQ(seen.find(word), std::string::npos) << word << " in " << seen;
  // The operator sees the methods.
  const std::string listed =
      http_request(s.port(), http::verb::get, "/api/rooms", "", std::string(kToken)).body;
  EXPECT_NE(listed.find("\"method\""), std::string::npos) << listed;
}

TEST(StudyRunner, TheStatusIsTheOperatorsAndShowsTheCounterbalancedOrders) {
  StudyServer s;
  s.get("A");
  s.get("B");
  EXPECT_EQ(http_request(s.port(), http::verb::get, "/api/study/status").status, 401);
  const json status =
      http_request(s.port(), http::verb::get, "/api/study/status", "", std::string(kToken))
          .body_json();
  ASSERT_EQ(status.at("participants").size(), 2u);
  const json a = status.at("participants").at(0).at("condition_order");
  const json b = status.at("participants").at(1).at("condition_order");
  EXPECT_EQ(a, json({"seeker-a", "seeker-b"}));
  EXPECT_EQ(b, json({"seeker-b", "seeker-a"}));
  EXPECT_EQ(status.at("conditions").at("seeker-a").at("first"), 1);
  EXPECT_EQ(status.at("conditions").at("seeker-b").at("first"), 1);
}

TEST(StudyRunner, WithoutAStudyTheApiSaysSo) {
  TestServer plain;
  const HttpResult r = http_request(plain.port(), http::verb::get, "/api/study");
  EXPECT_EQ(r.status, 404);
  EXPECT_NE(r.body.find("--study"), std::string::npos) << r.body;
}

// A restart mid-trial: the game in progress is lost (its session ended as abandoned at the stop,
// or as interrupted at the next start after a kill), the
// participant is at the same trial, and Ready makes a new room for it (a second attempt).
TEST(StudyRunner, ARestartMidTrialKeepsTheParticipantAtTheTrial) {
  TempDir keep;
  const fs::path db = keep.path() / "sessions.sqlite";
  std::string first_room;
  {
    StudyServer s(db);
    to_practice(s, "P4");
    first_room = s.post("P4", "trial").body_json().at("trial").at("room");
    WsClient hider(s.port());
    hider.hello("hider", first_room);
    const json state = hider.read_until("state");
    hider.send({{"type", "action"}, {"step", state.at("step")}, {"action", "stay"}});
    hider.read_until("state");
  }
  StudyServer again(db);
  const json p = again.get("P4");
  EXPECT_EQ(p.at("stage"), "practice");
  EXPECT_EQ(p.at("trial").at("number"), 1);
  EXPECT_EQ(p.at("trial").at("status"), "ready");
  EXPECT_EQ(play_trial(again, "P4"), "check");
}

// What the person did and saw besides the steps: joined, each state sent, each input with the
// client's timings, a refused move, a dropped connection and the resume; and the steps table of
// the export carries the timings.
TEST(StudyRunner, AReloadAndTheInputsTimingsAreInTheSessionsEvents) {
  TempDir keep;
  const fs::path db = keep.path() / "sessions.sqlite";
  {
    StudyServer s(db);
    to_practice(s, "P5");
    const std::string room = s.post("P5", "trial").body_json().at("trial").at("room");
    std::string token;
    {
      WsClient hider(s.port());
      token = hider.hello("hider", room).at("resume_token");
      hider.read_until("state");
      hider.send({{"type", "action"},
                  {"step", 0},
                  {"action", "stay"},
                  {"shown_ms", 1000.5},
                  {"pressed_ms", 1450.25}});
      hider.read_until("state");
      hider.send({{"type", "action"}, {"step", 0}, {"action", "stay"}});  // out of turn: refused
      hider.read_until("error");
    }  // the page reloads: the connection drops without a close
    WsClient back(s.port());
    back.resume(room, token);
    const json state = back.read_until("state");
    EXPECT_EQ(state.at("step"), 1);
  }
  const session::SessionLog log(db);
  const auto events = log.events(log.sessions().at(0).id);
  std::vector<std::string> kinds;
  for (const auto& e : events) kinds.push_back(e.kind);
  const std::vector<std::string> expected{"joined",  "sent", "input",  "sent",
                                          "refused", "left", "resumed"};
  ASSERT_GE(kinds.size(), expected.size());
  EXPECT_EQ(std::vector<std::string>(kinds.begin(), kinds.begin() + 7), expected);
  EXPECT_EQ(json::parse(events[2].detail),
            json({{"action", "stay"}, {"shown_ms", 1000.5}, {"pressed_ms", 1450.25}}));
  EXPECT_EQ(events[2].step, 0);
  EXPECT_EQ(json::parse(events[4].detail).at("code"), "out_of_turn");

  // The study's steps table: the first step's state was sent, and its input's timings.
  session::StudyLog study(db);
  std::ostringstream out;
  study.export_steps(out, "test-study", "jsonl");
  // Only finished attempts count; this one was abandoned at the stop, so it is the latest.
  const json first = json::parse(out.str().substr(0, out.str().find('\n')));
  EXPECT_EQ(first.at("step"), 1);
  EXPECT_EQ(first.at("input_shown_ms"), 1000.5);
  EXPECT_EQ(first.at("input_pressed_ms"), 1450.25);
  EXPECT_TRUE(first.at("state_sent_at").is_string());
}

// The operator ends a participant's game from the dashboard: abandoned, and the trial is still
// to play, in a new room; the status shows the game while it runs.
TEST(StudyRunner, TheOperatorAbortsATrialAndItIsPlayedAgain) {
  StudyServer s;
  to_practice(s, "P6");
  const std::string room = s.post("P6", "trial").body_json().at("trial").at("room");
  WsClient hider(s.port());
  hider.hello("hider", room);
  hider.read_until("state");
  const auto status = [&] {
    return http_request(s.port(), http::verb::get, "/api/study/status", "", std::string(kToken))
        .body_json()
        .at("participants")
        .at(0);
  };
  EXPECT_EQ(status().at("game").at("room"), room);
  EXPECT_EQ(status().at("game").at("status"), "running");
  const auto abort = [&](std::optional<std::string> token) {
    return http_request(s.port(), http::verb::post, "/api/study/participants/P6/abort", "", token);
  };
  EXPECT_EQ(abort(std::nullopt).status, 401);
  const HttpResult aborted = abort(std::string(kToken));
  EXPECT_EQ(aborted.status, 200) << aborted.body;
  EXPECT_EQ(hider.read_until("end").at("outcome"), "abandoned");
  EXPECT_EQ(aborted.body_json().at("trial").at("status"), "ready");
  EXPECT_TRUE(status().at("game").is_null());
  EXPECT_EQ(abort(std::string(kToken)).status, 400);  // nothing running now
  const json again = s.post("P6", "trial").body_json().at("trial");
  EXPECT_NE(again.at("room"), room);
  const std::string outcome = play_out(s.port(), again.at("room"));
  EXPECT_TRUE(outcome == "caught" || outcome == "escaped") << outcome;
  EXPECT_EQ(s.get("P6").at("stage"), "check");
}

TEST(StudyRunner, TheExportIsADownloadForTheOperator) {
  StudyServer s;
  to_practice(s, "P7");
  const auto get = [&](const std::string& target, std::optional<std::string> token) {
    return http_request(s.port(), http::verb::get, target, "", token);
  };
  EXPECT_EQ(get("/api/study/export?table=trials", std::nullopt).status, 401);
  const HttpResult csv = get("/api/study/export?table=trials&format=csv", std::string(kToken));
  EXPECT_EQ(csv.status, 200);
  EXPECT_EQ(csv.content_type, "text/csv; charset=utf-8");
  EXPECT_EQ(std::count(csv.body.begin(), csv.body.end(), '\n'), 4);  // the header, 3 trials
  const HttpResult jsonl = get("/api/study/export?table=steps&format=jsonl", std::string(kToken));
  EXPECT_EQ(jsonl.status, 200);
  EXPECT_EQ(jsonl.body, "");  // nothing played yet
  const HttpResult bad = get("/api/study/export?table=moods", std::string(kToken));
  EXPECT_EQ(bad.status, 400);
  EXPECT_NE(bad.body.find("trials, steps, events or answers"), std::string::npos) << bad.body;
  const HttpResult answers = get("/api/study/export?table=answers", std::string(kToken));
  EXPECT_NE(answers.body.find("P7,0,consent,agree,true,"), std::string::npos) << answers.body;
}

TEST(StudyRunner, ABadStudyFileStopsTheServerNamingTheField) {
  TempDir dir;
  write_file(dir.path() / "bad.yaml", std::string(kStudy) + "colour: blue\n");
  try {
    TestServer s(TestServer::fast_limits(), SeekerConfig{},
                 [&](ServerConfig& c, const fs::path&) { c.study = dir.path() / "bad.yaml"; });
    FAIL() << "the server started";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("colour: unknown field"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace cdp::server::test
