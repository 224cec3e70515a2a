// Replay of a session log: a game logged as a room logs it is rebuilt exactly, plans included;
// the hider's view holds only what the hider was sent; a log that differs from its replay is
// found and the step named; bad files, sessions and seeker settings are named.

#include "replay/replay.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <optional>

#include "cdp/hider/strategy.hpp"
#include "cdp/play/match_runner.hpp"
#include "cdp/session/session_log.hpp"
#include "test_environment.hpp"

namespace cdp::client::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "cdp-client-test-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct LoggedGame {
  std::int64_t session = 0;
  int steps = 0;
  int planned_steps = 0;
  std::vector<std::vector<double>> beliefs;
};

// Plays one game as a room plays it (through the match runner, with a simulated hider) and logs it
// as the room does (session::step_record). With cut_after, the game stops after that step and its
// session is left open, as a server killed mid-game leaves it.
LoggedGame play_and_log(session::SessionLog& log, const std::string& map, const std::string& method,
                        int strategy, std::uint64_t seed, int step_limit,
                        std::optional<int> cut_after = std::nullopt) {
  const auto env = environment(map);
  SeekerConfig config;
  config.rhp.influence = method == "cdp";
  MatchRunner runner(*env, method, config, seed, step_limit);
  const Match& match = runner.match();
  SimulatedHider hider(env->bank->strategy(strategy));
  session::SessionInfo info;
  info.room = "TEST1";
  info.map = map;
  info.method = method;
  info.hider_kind = "simulated";
  info.strategy_asked = env->bank->strategy(strategy).name();
  info.seed = seed;
  info.step_limit = step_limit;
  info.config_json = seeker_config_json(config);
  info.started_at = "2026-01-01T00:00:00.000Z";
  LoggedGame game;
  game.session = log.begin_session(info);
  while (!match.over()) {
    const SeekerDecision d = runner.decide();
    const Action h = hider.act(match.hider_observation());
    runner.step(h, d.action);
    // A fixed planning time, so that the replay's comparison does not hang on the clock.
    session::StepRecord r = session::step_record(
        match, h, d.action, session::belief_values(runner.seeker()), 1.5, d.mode);
    game.planned_steps += r.seeker_mode == "plan" ? 1 : 0;
    game.beliefs.push_back(r.belief);
    log.append_step(game.session, r);
    if (cut_after && r.step == *cut_after) {
      game.steps = r.step;
      return game;
    }
  }
  game.steps = match.state().step;
  log.end_session(game.session, std::string(outcome_name(match.state().outcome)), game.steps,
                  "2026-01-01T00:01:00.000Z");
  return game;
}

// The game most tests replay: cdp on small-dense-room, the hider behind the desk, seed 5.
LoggedGame one_game(const fs::path& db) {
  session::SessionLog log(db);
  return play_and_log(log, "small-dense-room", "cdp", 2, 5, 100);
}

// Makes the log say the game was played with another seed, so that its replay differs.
void say_another_seed(const fs::path& db) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db.string().c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "UPDATE sessions SET seed = '6'", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(raw);
}

TEST(Replay, RebuildsTheGameAndItsPlans) {
  TempDir dir;
  const fs::path db = dir.path() / "sessions.sqlite";
  LoggedGame game;
  {
    session::SessionLog log(db);
    play_and_log(log, "small-dense-room", "distance", 1, 11, 60);
    game = play_and_log(log, "small-dense-room", "cdp", 2, 5, 100);
  }
  ASSERT_GT(game.planned_steps, 0) << "pick a seed where the seeker plans at least once";
  const Replay r(db, game.session, CDP_MAPS_DIR);
  EXPECT_FALSE(r.diverged_at()) << r.divergence();
  ASSERT_EQ(r.frame_count(), game.steps + 1);
  int plans = 0;
  for (int f = 1; f < r.frame_count(); ++f) {
    const ReplayStep& st = r.step(f);
    EXPECT_EQ(st.inspect.step, f);
    plans += st.plan ? 1 : 0;
    EXPECT_EQ(st.plan.has_value(), st.inspect.mode == "plan") << f;
    ASSERT_EQ(st.inspect.belief.size(), game.beliefs[static_cast<std::size_t>(f - 1)].size());
    EXPECT_DOUBLE_EQ(st.inspect.belief[0].second, game.beliefs[static_cast<std::size_t>(f - 1)][0]);
  }
  EXPECT_EQ(plans, game.planned_steps);
  EXPECT_EQ(r.step(0).inspect.mode, "start");
  EXPECT_NE(r.title().find("session " + std::to_string(game.session)), std::string::npos);

  // The snapshot at a frame: history up to it, the latest plan at or before it, the end only at
  // the last frame.
  const int mid = r.frame_count() / 2;
  const Snapshot s = r.snapshot(mid);
  EXPECT_EQ(s.role, Role::Inspector);
  EXPECT_EQ(s.history.size(), static_cast<std::size_t>(mid + 1));
  EXPECT_EQ(s.step(), mid);
  EXPECT_LE(s.plan_step, mid);
  EXPECT_FALSE(s.end);
  ASSERT_TRUE(s.cdp);
  EXPECT_TRUE(r.snapshot(r.frame_count() - 1).end);
  EXPECT_EQ(r.snapshot(-5).step(), 0);
  EXPECT_EQ(r.snapshot(100000).step(), game.steps);
}

session::ServerMessage answer_of(const Replay& r, const session::Question& q) {
  const auto parsed = session::parse_server_message(r.answer(q));
  EXPECT_TRUE(parsed) << parsed.error().message;
  return parsed.value();
}

// The planner debugger in a replay: every replayed decision can be asked about, with the
// room's answers (the decision is the plan the step showed, a what-if with the room's own
// settings chooses the room's action, the root opens into the plan's first actions).
TEST(Replay, AnswersTheDebuggersQuestionsAboutItsDecisions) {
  TempDir dir;
  const fs::path db = dir.path() / "sessions.sqlite";
  const LoggedGame game = one_game(db);
  const Replay r(db, game.session, CDP_MAPS_DIR);
  ASSERT_FALSE(r.diverged_at()) << r.divergence();
  int asked = 0;
  for (int f = 1; f < r.frame_count(); ++f) {
    const ReplayStep& st = r.step(f);
    session::Question q;
    q.id = f;
    q.step = f;
    if (!st.plan) {
      const auto m = answer_of(r, q);
      ASSERT_TRUE(std::holds_alternative<session::ErrorNotice>(m)) << f;
      EXPECT_EQ(std::get<session::ErrorNotice>(m).error.code, session::ErrorCode::NoDecision);
      EXPECT_EQ(std::get<session::ErrorNotice>(m).id, f);
      continue;
    }
    ++asked;
    const auto decision = std::get<session::DecisionReply>(answer_of(r, q));
    EXPECT_EQ(decision.plan, *st.plan) << f;
    EXPECT_EQ(decision.seeker.cell, r.step(f - 1).inspect.seeker.cell) << f;
    q.kind = session::QuestionKind::WhatIf;
    const auto what_if = std::get<session::WhatIfReply>(answer_of(r, q));
    EXPECT_EQ(what_if.plan.action, st.plan->action) << f;
    EXPECT_EQ(what_if.compare.size(), 1u) << f;
    q.kind = session::QuestionKind::Open;
    const auto tree = std::get<session::SubtreeReply>(answer_of(r, q));
    ASSERT_FALSE(tree.tree.nodes.empty());
    int chosen_children = 0;
    for (const SubtreeNode& n : tree.tree.nodes) {
      if (n.depth == 1 && n.chosen) {
        ++chosen_children;
        EXPECT_EQ(n.action, st.plan->action) << f;
      }
    }
    EXPECT_EQ(chosen_children, 1) << f;
  }
  EXPECT_EQ(asked, game.planned_steps);
  session::Question later;
  later.id = 9;
  later.step = r.frame_count() + 3;
  const auto none = std::get<session::ErrorNotice>(answer_of(r, later));
  EXPECT_EQ(none.error.code, session::ErrorCode::NoDecision);
  EXPECT_NE(none.error.message.find("has not been played"), std::string::npos);
  // What a room would refuse, the replay refuses with the same words.
  session::Question heavy;
  heavy.kind = session::QuestionKind::WhatIf;
  heavy.id = 10;
  heavy.step = 1;
  heavy.seeker["intercept_belief"] = 1.5;
  const auto refused = std::get<session::ErrorNotice>(answer_of(r, heavy));
  EXPECT_EQ(refused.error.code, session::ErrorCode::BadField);
  EXPECT_NE(refused.error.message.find("intercept_belief"), std::string::npos);
  EXPECT_EQ(refused.id, 10);
}

TEST(Replay, HasNoDecisionsPastWhereItDiverged) {
  TempDir dir;
  const fs::path db = dir.path() / "sessions.sqlite";
  const LoggedGame game = one_game(db);
  say_another_seed(db);
  const Replay r(db, game.session, CDP_MAPS_DIR);
  ASSERT_TRUE(r.diverged_at());
  session::Question q;
  q.id = 4;
  q.step = *r.diverged_at();
  const auto m = std::get<session::ErrorNotice>(answer_of(r, q));
  EXPECT_EQ(m.error.code, session::ErrorCode::NoDecision);
  EXPECT_NE(m.error.message.find("diverged"), std::string::npos) << m.error.message;
  EXPECT_EQ(m.id, 4);
}

TEST(Replay, TheHidersViewHoldsOnlyWhatTheHiderWasSent) {
  TempDir dir;
  const fs::path db = dir.path() / "sessions.sqlite";
  const LoggedGame game = one_game(db);
  const Replay r(db, game.session, CDP_MAPS_DIR);
  const auto env = environment("small-dense-room");
  int in_view = 0;
  for (int f = 0; f < r.frame_count(); ++f) {
    const Snapshot h = r.snapshot(f, Role::Hider);
    EXPECT_EQ(h.role, Role::Hider);
    EXPECT_FALSE(h.inspect);
    EXPECT_FALSE(h.plan);
    EXPECT_FALSE(h.cdp);
    EXPECT_TRUE(h.history.empty());
    ASSERT_TRUE(h.state);
    const InspectMessage& truth = r.step(f).inspect;
    EXPECT_EQ(h.state->hider, truth.hider);
    // The seeker exactly when the hider saw it, as the server's state carries it.
    EXPECT_EQ(h.state->seeker.has_value(), env->world->sees(truth.hider, truth.seeker.cell)) << f;
    if (f > 0) {
      EXPECT_EQ(h.state->seeker.has_value(), truth.hider_sees_seeker) << f;
    }
    if (h.state->seeker) {
      EXPECT_EQ(*h.state->seeker, truth.seeker);
      ++in_view;
    }
    for (const Cell& c : h.state->view) EXPECT_TRUE(env->world->playable(c));
    EXPECT_FALSE(h.state->view.empty());
  }
  EXPECT_GT(in_view, 0) << "pick a game in which the hider sees the seeker";
}

TEST(Replay, ClampsTheTimeline) {
  EXPECT_EQ(Replay::clamp_frame(-1, 10), 0);
  EXPECT_EQ(Replay::clamp_frame(3, 10), 3);
  EXPECT_EQ(Replay::clamp_frame(10, 10), 9);
  EXPECT_EQ(Replay::clamp_frame(5, 0), 0);
}

TEST(Replay, SaysWhereALogDiffersFromItsReplay) {
  TempDir dir;
  const fs::path db = dir.path() / "sessions.sqlite";
  const LoggedGame game = one_game(db);
  ASSERT_GE(game.steps, 4);
  // The log says the game was played with another seed: the replayed start differs.
  say_another_seed(db);
  const Replay r(db, game.session, CDP_MAPS_DIR);
  ASSERT_TRUE(r.diverged_at());
  EXPECT_NE(r.divergence().find("step"), std::string::npos);
  // The logged values are still shown, without plans from the divergence on.
  EXPECT_EQ(r.frame_count(), game.steps + 1);
  for (int f = *r.diverged_at(); f < r.frame_count(); ++f) EXPECT_FALSE(r.step(f).plan);
}

TEST(Replay, PlaysAnInterruptedSessionToItsLastLoggedStep) {
  TempDir dir;
  const fs::path db = dir.path() / "sessions.sqlite";
  LoggedGame game;
  {
    session::SessionLog log(db);
    game = play_and_log(log, "small-dense-room", "cdp", 2, 5, 100, /*cut_after=*/6);
  }
  ASSERT_EQ(game.steps, 6) << "pick a game that lasts more than 6 steps";
  {
    // The next server's start closes it.
    session::SessionLog log(db);
    ASSERT_EQ(log.close_interrupted(), 1);
  }
  const Replay r(db, game.session, CDP_MAPS_DIR);
  EXPECT_FALSE(r.diverged_at()) << r.divergence();
  EXPECT_EQ(r.outcome(), "interrupted");
  EXPECT_NE(r.title().find("interrupted"), std::string::npos) << r.title();
  ASSERT_EQ(r.frame_count(), game.steps + 1);
  for (int f = 1; f < r.frame_count(); ++f) {
    EXPECT_EQ(r.step(f).inspect.step, f);
    EXPECT_DOUBLE_EQ(r.step(f).inspect.belief[0].second,
                     game.beliefs[static_cast<std::size_t>(f - 1)][0]);
  }
  // The end, at the last logged step only, in both views.
  EXPECT_FALSE(r.snapshot(game.steps - 1).end);
  for (const Role role : {Role::Inspector, Role::Hider}) {
    const Snapshot last = r.snapshot(game.steps, role);
    ASSERT_TRUE(last.end);
    EXPECT_EQ(last.end->outcome, "interrupted");
    EXPECT_EQ(last.end->step, game.steps);
    EXPECT_EQ(last.status, "ended");
  }
}

TEST(Replay, BadInputNamesWhatIsWrong) {
  TempDir dir;
  const fs::path db = dir.path() / "sessions.sqlite";
  auto message_of = [&](const fs::path& file, std::int64_t session) {
    try {
      Replay r(file, session, CDP_MAPS_DIR);
    } catch (const ReplayError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message_of(dir.path() / "none.sqlite", 1).find("does not exist"), std::string::npos);
  {
    session::SessionLog log(db);
    play_and_log(log, "small-dense-room", "random", 0, 3, 10);
  }
  const std::string m = message_of(db, 42);
  EXPECT_NE(m.find("no session 42"), std::string::npos) << m;
  EXPECT_NE(m.find("it has 1"), std::string::npos) << m;
  EXPECT_THROW(parse_seeker_config("{}"), ReplayError);
  try {
    parse_seeker_config(R"({"rhp":{"horizon":5},"belief":{},"search":"merged"})");
    FAIL();
  } catch (const ReplayError& e) {
    EXPECT_NE(std::string(e.what()).find("rhp.lambda_cdp"), std::string::npos) << e.what();
  }
  SeekerConfig c;
  c.rhp.horizon = 3;
  c.belief.likelihood = Likelihood::Action;
  c.search = SearchKind::Tree;
  const SeekerConfig back = parse_seeker_config(seeker_config_json(c));
  EXPECT_EQ(back.rhp.horizon, 3);
  EXPECT_EQ(back.belief.likelihood, Likelihood::Action);
  EXPECT_EQ(back.search, SearchKind::Tree);
  EXPECT_EQ(seeker_config_json(back), seeker_config_json(c));
}

// The cdp-watch settings: a log from before them replays with watch off, one with them keeps
// them, and one of the wrong kind is refused by name.
TEST(Replay, ReadsTheWatchSettingsWhenLogged) {
  const json logged = json::parse(seeker_config_json(SeekerConfig{}));
  json old = logged;
  for (const char* key : {"watch", "lambda_watch", "intercept_belief"}) old["rhp"].erase(key);
  const SeekerConfig defaults = parse_seeker_config(old.dump());
  EXPECT_FALSE(defaults.rhp.watch);
  EXPECT_DOUBLE_EQ(defaults.rhp.lambda_watch, RhpConfig{}.lambda_watch);
  EXPECT_DOUBLE_EQ(defaults.rhp.intercept_belief, RhpConfig{}.intercept_belief);

  json watch = logged;
  watch["rhp"]["watch"] = true;
  watch["rhp"]["lambda_watch"] = 2.5;
  watch["rhp"]["intercept_belief"] = 0.75;
  const SeekerConfig c = parse_seeker_config(watch.dump());
  EXPECT_TRUE(c.rhp.watch);
  EXPECT_DOUBLE_EQ(c.rhp.lambda_watch, 2.5);
  EXPECT_DOUBLE_EQ(c.rhp.intercept_belief, 0.75);

  auto error_of = [&](const char* key, const json& value) {
    json bad = logged;
    bad["rhp"][key] = value;
    try {
      parse_seeker_config(bad.dump());
    } catch (const ReplayError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("watch", 1), "config_json: \"rhp.watch\" must be true or false, not 1");
  EXPECT_EQ(error_of("lambda_watch", "1"),
            "config_json: \"rhp.lambda_watch\" must be a number between 0 and 1000000, not \"1\"");
  EXPECT_EQ(error_of("intercept_belief", nullptr),
            "config_json: \"rhp.intercept_belief\" must be a number between 0 and 1, not null");
}

}  // namespace
}  // namespace cdp::client::test
