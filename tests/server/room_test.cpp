// Whole games through the server, in-process on a loopback port: a simulated hider watched by an
// inspector, a person (a scripted client) in lock-step and in timed mode, the information-hiding
// rule checked on every message a hider or a spectator is sent, the session log's rows, and the
// inspector's pause / step / resume.

#include <set>
#include <thread>

#include "cdp/session/session_log.hpp"
#include "cdp/study/episode.hpp"
#include "test_server.hpp"

namespace cdp::server::test {
namespace {

const std::string kMap = "small-dense-room";

struct EpisodeFacts {
  EpisodeResult result;
  int first_plan_step = -1;
};

EpisodeFacts episode(const std::string& method, int strategy, std::uint64_t seed) {
  EpisodeFacts f;
  f.result = run_episode(*environment(kMap), method, strategy, seed, {}, kPaperStepLimit,
                         [&](const Match& m, const SimulatedHider&, const SeekerController& s) {
                           if (f.first_plan_step < 0 && s.last_plan() && s.last_mode() == "plan") {
                             f.first_plan_step = m.state().step;
                           }
                         });
  return f;
}

// A seed whose game plans at all, and not before `min_first_plan` steps.
std::uint64_t seed_with_plan(const std::string& method, int strategy, int min_first_plan) {
  for (std::uint64_t seed = 1; seed < 500; ++seed) {
    const auto f = episode(method, strategy, seed);
    if (f.first_plan_step >= min_first_plan && f.result.steps > f.first_plan_step + 2) return seed;
  }
  throw std::runtime_error("no seed with a plan");
}

// The keys that must never reach a hider or a spectator, at any depth.
const std::set<std::string> kSecretKeys = {"belief",
                                           "plan",
                                           "tree",
                                           "mode",
                                           "planning_ms",
                                           "overrun",
                                           "seeker_sees_hider",
                                           "hider_sees_seeker",
                                           "divergence",
                                           "critical",
                                           "strategies",
                                           "seeker_action",
                                           "method",
                                           "hider_strategy"};

void expect_no_secret_keys(const json& j, const std::string& where) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      EXPECT_FALSE(kSecretKeys.contains(key))
          << where << " holds \"" << key << "\": " << j.dump().substr(0, 300);
      expect_no_secret_keys(value, where);
    }
  } else if (j.is_array()) {
    for (const auto& v : j) expect_no_secret_keys(v, where);
  }
}

// Checks one message a hider or a spectator was sent against the truth (the inspector's view of
// the same step), with the engine's visibility.
void check_hider_message(const json& m, const std::map<int, json>& truth, const World& world,
                         const std::string& who) {
  const std::string type = m.at("type");
  static const std::set<std::string> allowed = {"welcome", "state", "end", "error", "pong"};
  EXPECT_TRUE(allowed.contains(type)) << who << " was sent a " << type << " message";
  expect_no_secret_keys(m, who);
  if (type == "welcome") {
    EXPECT_FALSE(m.contains("seeker")) << who;
    return;
  }
  if (type != "state") return;
  const int step = m.at("step");
  ASSERT_TRUE(truth.contains(step)) << "no inspect message for step " << step;
  const json& t = truth.at(step);
  const Pose hider = pose_of(m.at("hider"));
  const Pose seeker = pose_of(t.at("seeker"));
  EXPECT_EQ(hider, pose_of(t.at("hider"))) << who << " step " << step;
  const bool in_view = world.sees(hider, seeker.cell);
  EXPECT_EQ(m.contains("seeker"), in_view) << who << " step " << step << ": " << m.dump();
  if (m.contains("seeker") && in_view) {
    EXPECT_EQ(pose_of(m.at("seeker")), seeker) << who << " step " << step;
  }
  // The view is exactly the hider's visible set.
  std::set<std::pair<int, int>> view;
  for (const auto& c : m.at("view")) view.insert({c.at(0).get<int>(), c.at(1).get<int>()});
  const NodeSet seen = world.visibility().visible(world.node_of(hider.cell), hider.heading);
  EXPECT_EQ(static_cast<int>(view.size()), seen.count()) << who << " step " << step;
  for (const auto& [r, c] : view)
    EXPECT_TRUE(seen.contains(world.node_of({r, c}))) << who << " step " << step;
}

struct PlayedGame {
  json end;
  std::vector<json> hider;
  std::vector<json> spectator;
  std::map<int, json> inspect;  // by step
  std::int64_t session = -1;
};

// Plays one person game in a fresh room with an inspector and a spectator watching. The hider
// follows `strategy` with the engine's SimulatedHider, fed only what the server sent it; in timed
// mode `noise` of its actions are random ones (some illegal, some late).
PlayedGame play_person_game(TestServer& server, const std::string& method, int strategy,
                            std::uint64_t seed, int period_ms, bool noise = false) {
  const auto env = environment(kMap);
  const json room = create_room(server.port(), {{"map", kMap},
                                                {"method", method},
                                                {"hider", "person"},
                                                {"strategy", env->bank->strategy(strategy).name()},
                                                {"participant", "P07"},
                                                {"step_period_ms", period_ms},
                                                {"seed", seed}});
  const std::string code = room.at("code");
  PlayedGame g;
  WsClient inspector(server.port());
  EXPECT_EQ(inspector.hello("inspector", code, std::string(kToken)).at("type"), "welcome");
  EXPECT_EQ(inspector.read().at("type"), "cdp_map");
  WsClient spectator(server.port());
  EXPECT_EQ(spectator.hello("spectator", code).at("type"), "welcome");
  WsClient hider(server.port());
  const json welcome = hider.hello("hider", code);
  EXPECT_EQ(welcome.at("type"), "welcome") << welcome.dump();
  EXPECT_EQ(welcome.at("your_strategy"), env->bank->strategy(strategy).name());
  EXPECT_TRUE(welcome.at("map").contains("grid"));

  SimulatedHider sim(env->bank->strategy(strategy));
  Rng noise_rng(seed * 7 + 1);
  for (;;) {
    json m;
    try {
      m = hider.read();
    } catch (const std::exception& e) {
      std::string last;
      const auto& got = hider.received();
      for (std::size_t i = got.size() > 3 ? got.size() - 3 : 0; i < got.size(); ++i)
        last += got[i].dump() + "\n";
      throw std::runtime_error(std::string(e.what()) + "; the hider's last messages:\n" + last);
    }
    if (m.at("type") == "end") {
      g.end = m;
      break;
    }
    if (m.at("type") != "state") continue;
    HiderObservation obs;
    obs.self = pose_of(m.at("hider"));
    if (m.contains("seeker")) obs.seeker = pose_of(m.at("seeker"));
    obs.step = m.at("step");
    Action a = sim.act(obs);
    if (noise && noise_rng.uniform_int(0, 3) == 0)
      a = kAllActions[static_cast<std::size_t>(noise_rng.uniform_int(0, 8))];
    hider.send({{"type", "action"}, {"step", obs.step}, {"action", std::string(action_name(a))}});
  }
  g.hider = hider.received();
  for (;;) {
    const json m = inspector.read();
    if (m.at("type") == "inspect") g.inspect[m.at("step").get<int>()] = m;
    if (m.at("type") == "end") break;
  }
  spectator.read_until("end");
  g.spectator = spectator.received();
  for (const auto& r : server.server().state().rooms_json(true)) {
    if (r.at("code") == code) g.session = r.at("session");
  }
  return g;
}

TEST(Room, SimulatedHiderWatchedByAnInspectorReplaysTheEpisode) {
  TestServer server;
  const int strategy = 0;
  const std::uint64_t seed = seed_with_plan("cdp", strategy, 4);
  const auto expected = episode("cdp", strategy, seed);
  const auto env = environment(kMap);
  const json room = create_room(server.port(), {{"map", kMap},
                                                {"method", "cdp"},
                                                {"hider", "simulated"},
                                                {"strategy", env->bank->strategy(strategy).name()},
                                                {"step_period_ms", 15},
                                                {"seed", seed}});
  EXPECT_EQ(room.at("seed"), seed);
  WsClient inspector(server.port());
  const json welcome = inspector.hello("inspector", room.at("code"), std::string(kToken));
  ASSERT_EQ(welcome.at("type"), "welcome") << welcome.dump();
  EXPECT_EQ(welcome.at("role"), "inspector");
  EXPECT_EQ(welcome.at("strategies").size(), static_cast<std::size_t>(env->bank->size()));
  const json cdp = inspector.read();
  ASSERT_EQ(cdp.at("type"), "cdp_map");
  EXPECT_EQ(cdp.at("radius"), 8);
  EXPECT_EQ(cdp.at("critical").size(), env->cdp->critical_nodes().size());

  int inspects = 0;
  int with_tree = 0;
  json end;
  for (;;) {
    const json m = inspector.read();
    if (m.at("type") == "end") {
      end = m;
      break;
    }
    ASSERT_EQ(m.at("type"), "inspect");
    ++inspects;
    const json& belief = m.at("belief");
    ASSERT_EQ(belief.size(), static_cast<std::size_t>(env->bank->size()));
    double sum = 0;
    for (std::size_t i = 0; i < belief.size(); ++i) {
      EXPECT_EQ(belief[i].at("strategy"), env->bank->strategy(static_cast<int>(i)).name());
      sum += belief[i].at("p").get<double>();
    }
    EXPECT_NEAR(sum, 1.0, 1e-6);
    EXPECT_TRUE(m.contains("planning_ms") && m.contains("overrun") && m.contains("mode"));
    if (!m.at("plan").is_null()) {
      ++with_tree;
      const json& tree = m.at("plan").at("tree");
      EXPECT_GE(tree.size(), 1u);
      EXPECT_LE(tree.size(), 4u * 5u + 1u);
      EXPECT_EQ(m.at("mode"), "plan");
    }
  }
  EXPECT_GT(inspects, 0);
  EXPECT_GT(with_tree, 0);
  EXPECT_EQ(end.at("step"), expected.result.steps);
  EXPECT_EQ(end.at("outcome"), expected.result.caught ? "caught" : "escaped");

  // The session log: one session with every step, committed.
  SessionLog log(server.db());
  const auto sessions = log.sessions();
  ASSERT_EQ(sessions.size(), 1u);
  EXPECT_EQ(sessions[0].info.room, room.at("code"));
  EXPECT_EQ(sessions[0].info.hider_kind, "simulated");
  EXPECT_EQ(sessions[0].info.seed, seed);
  EXPECT_EQ(sessions[0].outcome, end.at("outcome").get<std::string>());
  EXPECT_EQ(sessions[0].steps, end.at("step").get<int>());
  const auto steps = log.steps(sessions[0].id);
  ASSERT_EQ(static_cast<int>(steps.size()), end.at("step").get<int>());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    EXPECT_EQ(steps[i].step, static_cast<int>(i) + 1);
    EXPECT_EQ(steps[i].belief.size(), static_cast<std::size_t>(env->bank->size()));
    EXPECT_TRUE(steps[i].hider_input.empty());
  }
}

TEST(Room, PersonInLockStepPlaysTheSameGameAsTheEpisode) {
  TestServer server;
  const auto env = environment(kMap);
  for (const int strategy : {1, 3}) {
    const std::uint64_t seed = 11 + static_cast<std::uint64_t>(strategy);
    const auto expected = episode("cdp", strategy, seed);
    const PlayedGame g = play_person_game(server, "cdp", strategy, seed, 0);
    EXPECT_EQ(g.end.at("step"), expected.result.steps) << "strategy " << strategy;
    EXPECT_EQ(g.end.at("outcome"), expected.result.caught ? "caught" : "escaped");

    SessionLog log(server.db());
    const auto sessions = log.sessions();
    const auto it = std::find_if(sessions.begin(), sessions.end(),
                                 [&](const auto& s) { return s.id == g.session; });
    ASSERT_NE(it, sessions.end());
    EXPECT_EQ(it->info.hider_kind, "person");
    EXPECT_EQ(it->info.participant, "P07");
    EXPECT_EQ(it->info.strategy_asked, env->bank->strategy(strategy).name());
    EXPECT_EQ(it->info.step_period_ms, 0);
    EXPECT_EQ(it->steps, expected.result.steps);
    const auto steps = log.steps(g.session);
    ASSERT_EQ(static_cast<int>(steps.size()), expected.result.steps);
    for (const auto& s : steps) {
      EXPECT_EQ(s.hider_input, s.hider_action) << "step " << s.step;
      EXPECT_FALSE(s.input_received_at.empty());
      // The logged poses are the ones the inspector was sent.
      const json& t = g.inspect.at(s.step);
      EXPECT_EQ(pose_of(t.at("seeker")).cell, (Cell{s.seeker_row, s.seeker_col}));
      EXPECT_EQ(pose_of(t.at("hider")).cell, (Cell{s.hider_row, s.hider_col}));
    }
  }
}

// An inspector who joins mid-game (or reloads) gets the game so far in its welcome: one entry
// per step, the start first, with the belief and the decision time each inspect message had.
TEST(Room, ALateInspectorGetsTheBeliefAndTimingHistory) {
  TestServer server;
  const json room =
      create_room(server.port(), {{"map", kMap},
                                  {"hider", "person"},
                                  {"seed", 5},
                                  {"strategy", environment(kMap)->bank->strategy(1).name()}});
  const std::string code = room.at("code");
  WsClient early(server.port());
  early.hello("inspector", code, std::string(kToken));
  WsClient hider(server.port());
  hider.hello("hider", code);
  std::vector<json> seen;  // the early inspector's inspect messages, one per step
  for (int step = 0; step < 4; ++step) {
    hider.read_until("state");
    seen.push_back(early.read_until("inspect"));
    hider.send({{"type", "action"}, {"step", step}, {"action", "stay"}});
  }
  seen.push_back(early.read_until("inspect"));
  WsClient late(server.port());
  const json welcome = late.hello("inspector", code, std::string(kToken));
  const json& history = welcome.at("history");
  ASSERT_EQ(history.size(), seen.size());
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(history[i].at("step"), seen[i].at("step"));
    EXPECT_EQ(history[i].at("mode"), seen[i].at("mode"));
    EXPECT_EQ(history[i].at("planning_ms"), seen[i].at("planning_ms"));
    json belief = json::array();
    for (const auto& b : seen[i].at("belief")) belief.push_back(b.at("p"));
    EXPECT_EQ(history[i].at("belief"), belief) << "step " << i;
  }
  EXPECT_EQ(history[0].at("mode"), "start");
  // The hider's welcome has none: the seeker's belief is not the hider's to know.
  WsClient spectator(server.port());
  EXPECT_FALSE(spectator.hello("spectator", code).contains("history"));
}

// THE information-hiding test: whole games with every method, in lock-step and timed mode, and
// every message to the hider and to a spectator checked against the engine's visibility.
TEST(Room, HiderAndSpectatorsSeeTheSeekerOnlyInTheirCone) {
  TestServer server;
  const World& world = *environment(kMap)->world;
  int states = 0;
  int seeker_shown = 0;
  int seeker_hidden = 0;
  struct Case {
    std::string method;
    int strategy;
    std::uint64_t seed;
    int period_ms;
    bool noise;
  };
  const std::vector<Case> cases = {{"cdp", 0, 3, 0, false},      {"cdp", 2, 5, 0, false},
                                   {"distance", 4, 8, 0, false}, {"random", 5, 13, 0, false},
                                   {"cdp", 1, 21, 5, true},      {"random", 3, 34, 5, true}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.method + " strategy " + std::to_string(c.strategy) + " seed " +
                 std::to_string(c.seed));
    const PlayedGame g =
        play_person_game(server, c.method, c.strategy, c.seed, c.period_ms, c.noise);
    for (const auto& m : g.hider) {
      check_hider_message(m, g.inspect, world, "the hider");
      if (m.at("type") == "state") {
        ++states;
        (m.contains("seeker") ? seeker_shown : seeker_hidden)++;
      }
    }
    for (const auto& m : g.spectator) check_hider_message(m, g.inspect, world, "a spectator");
  }
  // The test means something only if both cases happened.
  EXPECT_GT(states, 100);
  EXPECT_GT(seeker_shown, 0);
  EXPECT_GT(seeker_hidden, 0);
}

// A seeker slower than the period: the steps wait for it, none is skipped, and the inspector is
// told. The literal tree search at D = 6 takes tens of milliseconds a decision.
TEST(Room, APlannerOverrunMakesTheStepWaitAndIsFlagged) {
  SeekerConfig slow;
  slow.search = SearchKind::Tree;
  slow.rhp.horizon = 6;
  TestServer server(TestServer::fast_limits(), slow);
  const auto env = environment(kMap);
  const int strategy = 0;
  const std::uint64_t seed = seed_with_plan("cdp", strategy, 6);
  const json room = create_room(server.port(), {{"map", kMap},
                                                {"hider", "simulated"},
                                                {"strategy", env->bank->strategy(strategy).name()},
                                                {"step_period_ms", 2},
                                                {"step_limit", 40},
                                                {"seed", seed}});
  WsClient inspector(server.port());
  ASSERT_EQ(inspector.hello("inspector", room.at("code"), std::string(kToken)).at("type"),
            "welcome");
  int overruns = 0;
  int last_step = -1;
  json end;
  for (;;) {
    const json m = inspector.read();
    if (m.at("type") == "end") {
      end = m;
      break;
    }
    if (m.at("type") != "inspect") continue;
    const int step = m.at("step");
    if (last_step >= 0) {
      EXPECT_EQ(step, last_step + 1);  // no step skipped
    }
    last_step = step;
    // An overrun is a decision that came after the period, whatever delayed it; the slow plans
    // are certainly among them.
    if (m.at("overrun").get<bool>() && m.at("planning_ms").get<double>() > 2.0) ++overruns;
  }
  EXPECT_GT(overruns, 0);
  const json stats =
      http_request(server.port(), http::verb::get, "/api/stats").body_json().at("timed_steps");
  EXPECT_GT(stats.at("overruns").get<int>(), 0);
  EXPECT_EQ(stats.at("steps"), end.at("step"));
  SessionLog log(server.db());
  const auto steps = log.steps(log.sessions().at(0).id);
  ASSERT_EQ(static_cast<int>(steps.size()), end.at("step").get<int>());
  for (std::size_t i = 0; i < steps.size(); ++i) EXPECT_EQ(steps[i].step, static_cast<int>(i) + 1);
}

// A person's timed game waits for their first move, so that the clock starts once they have seen
// the first frame; after it, a step with no input is a stay.
TEST(Room, TimedModeWaitsForTheFirstMoveThenStaysWhenNoInputComes) {
  TestServer server;
  const json room = create_room(
      server.port(),
      {{"map", kMap}, {"hider", "person"}, {"step_period_ms", 5}, {"step_limit", 12}, {"seed", 4}});
  WsClient hider(server.port());
  ASSERT_EQ(hider.hello("hider", room.at("code")).at("type"), "welcome");
  EXPECT_EQ(hider.read_until("state").at("step"), 0);
  // Forty periods without a move: the game is still at its first frame.
  EXPECT_THROW(hider.read(200ms), WsClient::ReadTimeout);
  hider.send({{"type", "action"}, {"step", 0}, {"action", "stay"}});
  const json end = hider.read_until("end");
  EXPECT_EQ(end.at("step"), 12);
  SessionLog log(server.db());
  const auto steps = log.steps(log.sessions().at(0).id);
  ASSERT_EQ(static_cast<int>(steps.size()), 12);
  EXPECT_EQ(steps[0].hider_input, "stay");
  for (std::size_t i = 1; i < steps.size(); ++i) {
    EXPECT_EQ(steps[i].hider_action, "stay");
    EXPECT_TRUE(steps[i].hider_input.empty()) << "step " << steps[i].step;
  }
}

TEST(Room, InspectorPausesStepsAndResumes) {
  TestServer server;
  const auto env = environment(kMap);
  const json room = create_room(server.port(), {{"map", kMap},
                                                {"hider", "simulated"},
                                                {"strategy", env->bank->strategy(0).name()},
                                                {"step_period_ms", 20},
                                                {"step_limit", 60},
                                                {"seed", 2}});
  WsClient inspector(server.port());
  ASSERT_EQ(inspector.hello("inspector", room.at("code"), std::string(kToken)).at("type"),
            "welcome");
  inspector.read();  // cdp_map
  inspector.send({{"type", "control"}, {"command", "pause"}});
  // Drain what was in flight, then nothing comes while paused. The last message is the pause's
  // announcement: the current step again, with status paused.
  int step = -1;
  json last;
  for (;;) {
    std::optional<json> m;
    try {
      m = inspector.next(150ms);
    } catch (const WsClient::ReadTimeout&) {
      break;
    }
    ASSERT_TRUE(m);
    if (m->at("type") == "end") GTEST_SKIP() << "the game ended before the pause";
    if (m->at("type") == "inspect") {
      step = m->at("step");
      last = *m;
    }
  }
  ASSERT_GE(step, 0);
  EXPECT_EQ(last.at("status"), "paused");
  EXPECT_EQ(static_cast<int>(last.at("belief").size()), env->bank->size());
  EXPECT_EQ(server.server().state().rooms_json(true).at(0).at("status"), "paused");
  inspector.send({{"type", "control"}, {"command", "step"}});
  const json one = inspector.read_until("inspect", 2s);
  EXPECT_EQ(one.at("step"), step + 1);
  EXPECT_EQ(one.at("status"), "paused");
  inspector.send({{"type", "control"}, {"command", "resume"}});
  const json resumed = inspector.read_until("inspect", 2s);
  EXPECT_EQ(resumed.at("step"), step + 1);
  EXPECT_EQ(resumed.at("status"), "running");
  const json end = inspector.read_until("end");
  EXPECT_GT(end.at("step").get<int>(), step + 1);
}

TEST(Room, AnEndedRoomIsRemovedAfterItsRetentionAndItsSessionStaysLogged) {
  Limits limits = TestServer::fast_limits();
  limits.ended_room_retention = 200ms;
  TestServer server(limits);
  const auto env = environment(kMap);
  const json room = create_room(server.port(), {{"map", kMap},
                                                {"hider", "simulated"},
                                                {"strategy", env->bank->strategy(1).name()},
                                                {"step_period_ms", 0},
                                                {"step_limit", 5},
                                                {"seed", 4}});
  WsClient watcher(server.port());
  const json welcome = watcher.hello("spectator", room.at("code"));
  ASSERT_EQ(welcome.at("type"), "welcome");
  watcher.read_until("end");
  // Within the retention the ended room is listed and can still be joined to see the outcome.
  ASSERT_EQ(server.server().state().rooms_json(true).size(), 1u);
  EXPECT_EQ(server.server().state().rooms_json(true).at(0).at("status"), "ended");
  std::this_thread::sleep_for(300ms);
  EXPECT_TRUE(server.server().state().rooms_json(true).empty());
  WsClient late(server.port());
  EXPECT_EQ(late.hello("spectator", room.at("code")).at("code"), "unknown_room");
  // The session itself is in the log, whole.
  SessionLog log(server.db());
  const auto sessions = log.sessions();
  ASSERT_EQ(sessions.size(), 1u);
  EXPECT_EQ(sessions[0].info.room, room.at("code"));
  EXPECT_TRUE(sessions[0].outcome.has_value());
  EXPECT_EQ(static_cast<int>(log.steps(sessions[0].id).size()), sessions[0].steps);
}

TEST(Room, AHiderWhoLeavesAndDoesNotComeBackAbandonsTheSession) {
  Limits limits = TestServer::fast_limits();
  limits.resume_window = 150ms;
  TestServer server(limits);
  const json room = create_room(server.port(), {{"map", kMap}, {"hider", "person"}, {"seed", 9}});
  WsClient watcher(server.port());
  ASSERT_EQ(watcher.hello("spectator", room.at("code")).at("type"), "welcome");
  {
    WsClient hider(server.port());
    ASSERT_EQ(hider.hello("hider", room.at("code")).at("type"), "welcome");
    ASSERT_EQ(hider.read().at("type"), "state");
    hider.send({{"type", "action"}, {"step", 0}, {"action", "stay"}});
    ASSERT_EQ(hider.read().at("step"), 1);
  }  // the connection drops
  const json end = watcher.read_until("end");
  EXPECT_EQ(end.at("outcome"), "abandoned");
  EXPECT_EQ(end.at("step"), 1);
  SessionLog log(server.db());
  EXPECT_EQ(log.sessions().at(0).outcome, "abandoned");
  EXPECT_EQ(log.steps(log.sessions().at(0).id).size(), 1u);
}

TEST(Room, ASessionInProgressWhenTheServerStopsIsLoggedAsAbandoned) {
  TempDir keep;
  fs::path db;
  {
    TestServer server;
    const json room = create_room(server.port(), {{"map", kMap}, {"hider", "person"}, {"seed", 5}});
    WsClient hider(server.port());
    ASSERT_EQ(hider.hello("hider", room.at("code")).at("type"), "welcome");
    ASSERT_EQ(hider.read().at("type"), "state");
    hider.send({{"type", "action"}, {"step", 0}, {"action", "stay"}});
    ASSERT_EQ(hider.read().at("step"), 1);
    server.server().stop();
    db = keep.path() / "sessions.sqlite";
    fs::copy_file(server.db(), db);
    for (const char* suffix : {"-wal", "-shm"}) {
      const fs::path side = server.db().string() + suffix;
      if (fs::exists(side)) fs::copy_file(side, db.string() + suffix);
    }
  }
  SessionLog log(db);
  ASSERT_EQ(log.sessions().size(), 1u);
  EXPECT_EQ(log.sessions().at(0).outcome, "abandoned");
  EXPECT_EQ(log.sessions().at(0).steps, 1);
}

TEST(Room, AHiderRejoinsWithItsResumeToken) {
  TestServer server;
  const auto env = environment(kMap);
  const int strategy = 2;
  const std::uint64_t seed = 17;
  const auto expected = episode("cdp", strategy, seed);
  ASSERT_GT(expected.result.steps, 3);
  const json room =
      create_room(server.port(), {{"map", kMap},
                                  {"hider", "person"},
                                  {"seed", seed},
                                  {"strategy", env->bank->strategy(strategy).name()}});
  const std::string code = room.at("code");
  SimulatedHider sim(env->bank->strategy(strategy));
  auto answer = [&](WsClient& c, const json& state) {
    HiderObservation obs;
    obs.self = pose_of(state.at("hider"));
    if (state.contains("seeker")) obs.seeker = pose_of(state.at("seeker"));
    obs.step = state.at("step");
    c.send({{"type", "action"},
            {"step", obs.step},
            {"action", std::string(action_name(sim.act(obs)))}});
  };
  std::string token;
  json state;
  {
    WsClient hider(server.port());
    const json welcome = hider.hello("hider", code);
    token = welcome.at("resume_token");
    EXPECT_EQ(token.size(), 32u);
    state = hider.read();
    for (int i = 0; i < 2; ++i) {
      answer(hider, state);
      state = hider.read_until("state");
    }
    ASSERT_EQ(state.at("step"), 2);
  }
  // While the hider is away the room waits; its place is kept for the token.
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(server.server().state().rooms_json(true).at(0).at("status"), "hider_away");
  WsClient intruder(server.port());
  EXPECT_EQ(intruder.hello("hider", code).at("code"), "role_taken");
  EXPECT_EQ(intruder.resume(code, "x").at("code"), "bad_resume");

  WsClient back(server.port());
  const json welcome = back.resume(code, token);
  ASSERT_EQ(welcome.at("type"), "welcome") << welcome.dump();
  const json again = back.read();
  ASSERT_EQ(again.at("type"), "state");
  EXPECT_EQ(again, state);  // the same step, as it was left
  for (json m = again;; m = back.read()) {
    if (m.at("type") == "end") {
      EXPECT_EQ(m.at("step"), expected.result.steps);  // the same game as without the break
      EXPECT_EQ(m.at("outcome"), expected.result.caught ? "caught" : "escaped");
      break;
    }
    if (m.at("type") == "state") answer(back, m);
  }
}

// A hider back with its resume token on a new connection before the server has seen the old one
// go (a reload): the new connection takes the role over at the same step, and the old one is
// told so and closed.
TEST(Room, AHiderBackWithItsTokenBeforeItsOldConnectionIsSeenToGoTakesOver) {
  TestServer server;
  const std::string code = create_room(server.port(), {{"map", kMap}, {"seed", 3}}).at("code");
  WsClient old(server.port());
  const json welcome = old.hello("hider", code);
  const std::string token = welcome.at("resume_token");
  const json state = old.read_until("state");
  WsClient intruder(server.port());  // no token: refused as ever
  EXPECT_EQ(intruder.hello("hider", code).at("code"), "role_taken");
  WsClient back(server.port());
  ASSERT_EQ(back.resume(code, token).at("type"), "welcome");
  EXPECT_EQ(back.read_until("state").at("step"), state.at("step"));
  const json told = old.read_until("error");
  EXPECT_EQ(told.at("code"), "role_taken");
  EXPECT_TRUE(old.closes());
  // The new connection plays on.
  back.send({{"type", "action"}, {"step", state.at("step")}, {"action", "stay"}});
  EXPECT_EQ(back.read_until("state").at("step"), state.at("step").get<int>() + 1);
}

}  // namespace
}  // namespace cdp::server::test
