// What every session of one server shares, without the network: the maps it loads (a bad file
// skipped, none at all refused), the inspector token, rooms made from a request (the map and the
// strategy checked, the seed kept or drawn, the room's seeker settings over the server's), the
// room list and its counts, the ended rooms swept after their retention, and the sessions in
// progress ended as abandoned at shutdown. The io_context is not run by a thread: the tests run
// its ready work themselves (poll), so that a room is exactly where they left it.

#include "server_state.hpp"

#include <gtest/gtest.h>

#include <set>
#include <thread>

#include "room.hpp"
#include "test_server.hpp"

namespace cdp::server::test {
namespace {

const std::string kMap = "small-dense-room";
const std::string kToken2 = "token-1234";

// A maps folder with two of the shipped maps.
void copy_maps(const fs::path& dir) {
  fs::create_directories(dir);
  for (const char* name : {"crossroad", "small-dense-room"}) {
    const std::string file = std::string(name) + ".yaml";
    fs::copy_file(fs::path(CDP_MAPS_DIR) / file, dir / file);
  }
}

ServerConfig config_in(const fs::path& dir) {
  ServerConfig config;
  config.maps_dir = dir / "maps";
  config.db = dir / "sessions.sqlite";
  config.inspector_token = kToken2;
  config.planner_threads = 1;
  return config;
}

// The state over a fresh folder; its io_context outlives it (the rooms' handlers hold them).
struct StateInDir {
  explicit StateInDir(const std::function<void(ServerConfig&)>& adjust = {}) {
    copy_maps(dir.path() / "maps");
    ServerConfig config = config_in(dir.path());
    if (adjust) adjust(config);
    state = std::make_shared<ServerState>(ioc, std::move(config));
  }
  TempDir dir;
  net::io_context ioc;
  std::shared_ptr<ServerState> state;
};

RoomRequest person_room() {
  RoomRequest r;
  r.map = kMap;
  r.hider = HiderKind::Person;
  return r;
}

// A simulated room whose first step is a minute away: running once started, still at step 0.
RoomRequest slow_simulated_room() {
  RoomRequest r;
  r.map = kMap;
  r.hider = HiderKind::Simulated;
  r.strategy = "0";
  r.step_period_ms = session::kMaxStepPeriodMs;
  r.seed = 3;
  return r;
}

std::shared_ptr<Room> made(ServerState& state, const RoomRequest& request) {
  auto room = state.create_room(request);
  if (!room) throw std::runtime_error(room.error().message);
  return room.value();
}

// Runs the io_context's ready work until the room's session has started: its start is written by
// the log's writer on its own thread, which then posts the rest to the room.
void poll_until_running(net::io_context& ioc, const Room& room) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (room.summary().status == "waiting" && std::chrono::steady_clock::now() < give_up) {
    ioc.poll();
    ioc.restart();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

std::string error_of(ServerState& state, const RoomRequest& request, ErrorCode code) {
  auto room = state.create_room(request);
  if (room) return "a room was made";
  EXPECT_EQ(room.error().code, code) << room.error().message;
  return room.error().message;
}

TEST(ServerState, LoadsEveryMapAndSkipsABadFile) {
  StateInDir s([](ServerConfig& c) { write_file(c.maps_dir / "broken.yaml", "name: [\n"); });
  const json maps = s.state->maps_json();
  ASSERT_EQ(maps.size(), 2u) << maps.dump();
  EXPECT_EQ(maps[0].at("name"), "crossroad");
  EXPECT_EQ(maps[1].at("name"), kMap);
  const auto env = environment(kMap);
  EXPECT_EQ(maps[1].at("rows"), env->world->grid().rows());
  EXPECT_EQ(maps[1].at("cols"), env->world->grid().cols());
  EXPECT_EQ(maps[1].at("strategies").size(), static_cast<std::size_t>(env->bank->size()));
  EXPECT_EQ(maps[1].at("description"), env->world->map().description);
}

TEST(ServerState, RefusesAFolderWithoutMapsAndALogItCannotOpen) {
  TempDir dir;
  net::io_context ioc;
  ServerConfig empty = config_in(dir.path());
  fs::create_directories(empty.maps_dir);
  write_file(empty.maps_dir / "broken.yaml", "name: [\n");
  try {
    ServerState state(ioc, empty);
    ADD_FAILURE() << "a folder without a good map was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no map could be loaded from"), std::string::npos)
        << e.what();
  }
  ServerConfig no_log = config_in(dir.path());
  copy_maps(no_log.maps_dir);
  no_log.db = dir.path() / "no-such-folder" / "sessions.sqlite";
  try {
    ServerState state(ioc, no_log);
    ADD_FAILURE() << "a session log in a missing folder was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open the session log"), std::string::npos)
        << e.what();
  }
}

TEST(ServerState, TheInspectorTokenMatchesOnlyExactly) {
  StateInDir s;
  EXPECT_TRUE(s.state->inspector_token_matches(kToken2));
  for (const char* wrong : {"token-1235", "token-123", "token-12345", "", "TOKEN-1234"})
    EXPECT_FALSE(s.state->inspector_token_matches(wrong)) << wrong;
  // A state without a token lets no inspector in, not even one sending none.
  StateInDir none([](ServerConfig& c) { c.inspector_token.clear(); });
  EXPECT_FALSE(none.state->inspector_token_matches(""));
}

TEST(ServerState, GeneratedTokensAre32HexDigitsAndDiffer) {
  const std::string a = generate_token(), b = generate_token();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos) << a;
  EXPECT_NE(a, b);
}

TEST(ServerState, ARoomIsMadeFromTheRequestOverTheServersSettings) {
  StateInDir s([](ServerConfig& c) { c.seeker.rhp.horizon = 4; });
  RoomRequest request = person_room();
  request.method = "distance";
  request.strategy = "1";  // the bank's index
  request.seed = 42;
  request.seeker.given["lambda_task"] = 2.5;
  const auto room = made(*s.state, request);
  EXPECT_EQ(s.state->find_room(room->code()), room);
  const RoomSetup& setup = room->setup();
  EXPECT_EQ(setup.strategy, 1);
  EXPECT_EQ(setup.strategy_name, environment(kMap)->bank->strategy(1).name());
  EXPECT_EQ(setup.seed, 42u);
  EXPECT_EQ(setup.seeker.rhp.horizon, 4);               // the server's
  EXPECT_DOUBLE_EQ(setup.seeker.rhp.lambda_task, 2.5);  // the room's
  EXPECT_FALSE(setup.seeker.rhp.influence);             // the distance seeker's
  EXPECT_EQ(s.state->config().seeker.rhp.lambda_task, SeekerConfig{}.rhp.lambda_task);
  // Without a seed one is drawn; two rooms do not share it.
  const auto a = made(*s.state, person_room());
  const auto b = made(*s.state, person_room());
  EXPECT_NE(a->setup().seed, b->setup().seed);
  EXPECT_EQ(s.state->find_room("NOPE1"), nullptr);
}

TEST(ServerState, RoomCodesAreFiveUnambiguousLettersAndUnique) {
  StateInDir s;
  std::set<std::string> codes;
  for (int i = 0; i < 30; ++i) {
    const std::string code = made(*s.state, person_room())->code();
    ASSERT_EQ(code.size(), 5u);
    EXPECT_EQ(code.find_first_not_of("ABCDEFGHJKLMNPQRSTUVWXYZ"), std::string::npos) << code;
    codes.insert(code);
  }
  EXPECT_EQ(codes.size(), 30u);
  EXPECT_EQ(s.state->rooms_json(true).size(), 30u);
}

TEST(ServerState, ARequestForAMapOrStrategyThatIsNotThereMakesNoRoom) {
  StateInDir s;
  RoomRequest request = person_room();
  request.map = "atlantis";
  EXPECT_EQ(error_of(*s.state, request, ErrorCode::UnknownMap),
            "there is no map \"atlantis\" (maps: crossroad, small-dense-room)");
  request = person_room();
  request.strategy = "under-the-rug";
  const std::string m = error_of(*s.state, request, ErrorCode::BadField);
  EXPECT_TRUE(m.starts_with("field \"strategy\": ")) << m;
  EXPECT_NE(m.find("under-the-rug"), std::string::npos) << m;
  EXPECT_TRUE(s.state->rooms_json(true).empty());
}

TEST(ServerState, TheRoomListShowsEachRoomAndTheStatsCountThem) {
  StateInDir s;
  const auto waiting = made(*s.state, person_room());
  const auto running = made(*s.state, slow_simulated_room());
  poll_until_running(s.ioc, *running);  // the simulated room's session starts
  json rooms = s.state->rooms_json(true);
  ASSERT_EQ(rooms.size(), 2u);
  std::map<std::string, json> by_code;
  for (const auto& r : rooms) by_code[r.at("code")] = r;
  const json& w = by_code.at(waiting->code());
  EXPECT_EQ(w.at("map"), kMap);
  EXPECT_EQ(w.at("method"), "cdp");
  EXPECT_EQ(w.at("hider"), "person");
  EXPECT_EQ(w.at("status"), "waiting");
  EXPECT_EQ(w.at("step"), 0);
  EXPECT_EQ(w.at("step_limit"), kPaperStepLimit);
  EXPECT_EQ(w.at("step_period_ms"), 0);  // a person plays in lock-step by default
  EXPECT_EQ(w.at("hider_connected"), false);
  EXPECT_EQ(w.at("spectators"), 0);
  EXPECT_EQ(w.at("inspectors"), 0);
  EXPECT_FALSE(w.contains("session"));  // not started
  EXPECT_FALSE(w.contains("outcome"));
  EXPECT_FALSE(w.contains("strategy"));  // nothing that helps a hider
  const json& r = by_code.at(running->code());
  EXPECT_EQ(r.at("status"), "running");
  EXPECT_EQ(r.at("hider"), "simulated");
  EXPECT_EQ(r.at("hider_connected"), true);
  EXPECT_EQ(r.at("step_period_ms"), session::kMaxStepPeriodMs);
  EXPECT_GE(r.at("session").get<std::int64_t>(), 0);

  s.state->stats().record(30.0, true, 200);  // late: over a tenth of the period
  const json stats = s.state->stats_json();
  EXPECT_EQ(stats.at("rooms"), (json{{"running", 1}, {"waiting", 1}}));
  EXPECT_EQ(stats.at("timed_steps").at("steps"), 1);
  EXPECT_EQ(stats.at("timed_steps").at("overruns"), 1);
  EXPECT_EQ(stats.at("timed_steps").at("late"), 1);
  // The running room's start went through the log's writer.
  EXPECT_GE(stats.at("log").at("commits").get<int>(), 1);
  EXPECT_GE(stats.at("log").at("writes").get<int>(), 1);
}

TEST(ServerState, AtShutdownASessionInProgressEndsAbandoned) {
  StateInDir s;
  const auto waiting = made(*s.state, person_room());
  const auto running = made(*s.state, slow_simulated_room());
  poll_until_running(s.ioc, *running);
  s.state->stop_planners();
  s.state->end_sessions();
  EXPECT_EQ(running->summary().status, "ended");
  EXPECT_EQ(running->summary().outcome, "abandoned");
  EXPECT_EQ(waiting->summary().status, "waiting");  // no session to end
  // Within the retention the ended room is still listed, with its outcome.
  const json rooms = s.state->rooms_json(true);
  ASSERT_EQ(rooms.size(), 2u);
  EXPECT_EQ(s.state->stats_json().at("rooms"), (json{{"ended", 1}, {"waiting", 1}}));
  SessionLog log(s.dir.path() / "sessions.sqlite");
  const auto sessions = log.sessions();
  ASSERT_EQ(sessions.size(), 1u);
  EXPECT_EQ(sessions[0].info.room, running->code());
  EXPECT_EQ(sessions[0].outcome, "abandoned");
}

// A room whose session's start the log's writer has taken but the room has not yet heard back
// from: at shutdown its session is ended as well, after its start.
TEST(ServerState, AtShutdownASessionWhoseStartIsBeingWrittenEndsAbandoned) {
  StateInDir s;
  const auto starting = made(*s.state, slow_simulated_room());
  s.ioc.poll_one();  // the room hands its start to the writer; the writer's answer is not run
  s.state->stop_planners();
  s.state->end_sessions();
  EXPECT_EQ(starting->summary().status, "ended");
  SessionLog log(s.dir.path() / "sessions.sqlite");
  const auto sessions = log.sessions();
  ASSERT_EQ(sessions.size(), 1u);
  EXPECT_EQ(sessions[0].info.room, starting->code());
  EXPECT_EQ(sessions[0].outcome, "abandoned");
}

// Work that came to a room while its write was in flight waits for the write's answer, which a
// stopped server never delivers: at shutdown that work is dropped, and with it its hold on the
// room, which is freed with the server.
TEST(ServerState, AtShutdownWorkWaitingOnAWriteDoesNotKeepTheRoom) {
  std::weak_ptr<Room> weak;
  {
    StateInDir s;
    {
      session::SessionLog::Batch hold(s.state->log());  // the log's writer waits for the log
      const auto room = made(*s.state, slow_simulated_room());
      weak = room;
      s.ioc.poll();  // the room hands its start to the writer
      room->leave(nullptr);
      s.ioc.restart();  // poll() stopped the context when it ran out of work
      s.ioc.poll();     // the leave finds the write in flight and waits for it
    }                   // the log is free: the writer writes the start; its answer is never run
    s.state->stop_planners();
    s.state->end_sessions();
    EXPECT_EQ(SessionLog(s.dir.path() / "sessions.sqlite").sessions().at(0).outcome, "abandoned");
  }
  EXPECT_TRUE(weak.expired()) << "the room outlived its server";
}

// A session log as a server killed mid-game leaves it: one session ended, one open with steps.
void leave_a_log_open(const fs::path& db) {
  SessionLog log(db);
  session::SessionInfo info;
  info.room = "DEADR";
  info.map = kMap;
  info.method = "cdp";
  info.hider_kind = "simulated";
  info.config_json = "{}";
  info.started_at = "2026-01-01T00:00:00.000Z";
  const auto ended = log.begin_session(info);
  log.end_session(ended, "escaped", 0, "2026-01-01T00:00:30.000Z");
  const auto open = log.begin_session(info);
  for (int n = 1; n <= 3; ++n) {
    session::StepRecord r;
    r.step = n;
    r.hider_action = r.seeker_action = "stay";
    r.seeker_mode = "plan";
    log.append_step(open, r);
  }
}

TEST(ServerState, AtTheStartTheSessionsAnInterruptedRunLeftOpenAreClosed) {
  StateInDir s([](ServerConfig& c) { leave_a_log_open(c.db); });
  const auto sessions = s.state->log().sessions();
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_EQ(sessions[0].outcome, "escaped");
  EXPECT_EQ(sessions[0].ended_at, "2026-01-01T00:00:30.000Z");
  EXPECT_EQ(sessions[1].outcome, "interrupted");
  EXPECT_EQ(sessions[1].steps, 3);
  EXPECT_EQ(sessions[1].ended_at, "2026-01-01T00:00:00.000Z");  // no step holds a time
  EXPECT_EQ(s.state->log().steps(sessions[1].id).size(), 3u);
  // A room made now logs a session of its own, which runs.
  const auto room = made(*s.state, slow_simulated_room());
  poll_until_running(s.ioc, *room);
  EXPECT_EQ(room->summary().status, "running");
  ASSERT_EQ(s.state->log().sessions().size(), 3u);
  EXPECT_FALSE(s.state->log().sessions()[2].outcome);
}

TEST(ServerState, ASecondServerOnTheLogLeavesTheFirstsSessionsOpen) {
  StateInDir first;
  const auto running = made(*first.state, slow_simulated_room());
  poll_until_running(first.ioc, *running);
  ASSERT_EQ(running->summary().status, "running");
  const fs::path db = first.state->config().db;
  {
    net::io_context ioc;
    ServerConfig config = first.state->config();
    const auto second = std::make_shared<ServerState>(ioc, std::move(config));
    const auto sessions = second->log().sessions();
    ASSERT_EQ(sessions.size(), 1u);
    EXPECT_FALSE(sessions[0].outcome)
        << "the live room's session was closed: " << sessions[0].outcome.value_or("");
  }
  // The first server goes on logging its session, and ends it as ever.
  EXPECT_FALSE(first.state->log().sessions()[0].outcome);
  first.state->stop_planners();
  first.state->end_sessions();
  EXPECT_EQ(first.state->log().sessions()[0].outcome, "abandoned");
}

TEST(ServerState, ASessionLeftOpenBesideALiveServerIsClosedByTheNextLoneStart) {
  TempDir dir;
  copy_maps(dir.path() / "maps");
  const ServerConfig config = config_in(dir.path());
  net::io_context ioc;
  auto live = std::make_shared<ServerState>(ioc, config);
  leave_a_log_open(config.db);  // as if a second server on the log had been killed meanwhile
  {
    net::io_context ioc2;
    ServerState beside(ioc2, config);  // the first still holds the log: nothing is closed
    EXPECT_FALSE(beside.log().sessions().at(1).outcome);
  }
  live.reset();
  net::io_context ioc3;
  ServerState alone(ioc3, config);
  EXPECT_EQ(alone.log().sessions().at(1).outcome, "interrupted");
  EXPECT_EQ(alone.log().sessions().at(1).steps, 3);
}

TEST(ServerState, AnEndedRoomIsSweptFromTheListAfterItsRetention) {
  StateInDir s(
      [](ServerConfig& c) { c.limits.ended_room_retention = std::chrono::milliseconds(0); });
  const auto waiting = made(*s.state, person_room());
  const auto ended = made(*s.state, slow_simulated_room());
  poll_until_running(s.ioc, *ended);
  s.state->stop_planners();
  s.state->end_sessions();
  // Past its retention (none here) it can no longer be joined at once, and it is swept from the
  // list when the rooms are listed (or a room is made).
  EXPECT_EQ(s.state->find_room(ended->code()), nullptr);
  const json rooms = s.state->rooms_json(true);
  ASSERT_EQ(rooms.size(), 1u);
  EXPECT_EQ(rooms[0].at("code"), waiting->code());
  EXPECT_EQ(s.state->find_room(ended->code()), nullptr);
  EXPECT_EQ(s.state->find_room(waiting->code()), waiting);
  // Its session stays in the log.
  EXPECT_EQ(SessionLog(s.dir.path() / "sessions.sqlite").sessions().size(), 1u);
}

// A slot from the state, or none when it refuses (and then why, in `refusal`).
std::optional<ConnectionSlot> open_from(ServerState& state, const std::string& address,
                                        std::string* refusal = nullptr) {
  auto slot = state.open_connection(net::ip::make_address(address));
  if (!slot) {
    EXPECT_EQ(slot.error().code, ErrorCode::ServerBusy);
    if (refusal) *refusal = slot.error().message;
    return std::nullopt;
  }
  return std::move(slot.value());
}

TEST(ServerState, ConnectionSlotsCountUpToTheLimitAndFreeTheirPlaceWhenTheyGo) {
  StateInDir s([](ServerConfig& c) { c.limits.max_connections = 2; });
  auto a = open_from(*s.state, "10.0.0.1");
  auto b = open_from(*s.state, "10.0.0.2");
  ASSERT_TRUE(a && b);
  EXPECT_EQ(s.state->open_connections(), 2u);
  std::string why;
  EXPECT_FALSE(open_from(*s.state, "10.0.0.3", &why));  // at the limit
  EXPECT_NE(why.find("the server has 2 connections open"), std::string::npos) << why;
  EXPECT_EQ(s.state->open_connections(), 2u);  // and a refusal counts nothing
  // Handed on, as an HTTP session hands its slot to the WebSocket it upgrades to: still one.
  std::optional<ConnectionSlot> moved(std::move(*a));
  a.reset();
  EXPECT_EQ(s.state->open_connections(), 2u);
  moved.reset();
  EXPECT_EQ(s.state->open_connections(), 1u);
  auto c = open_from(*s.state, "10.0.0.1");
  ASSERT_TRUE(c);
  *b = std::move(*c);  // the slot assigned over goes, the one moved in stays
  EXPECT_EQ(s.state->open_connections(), 1u);
  // A slot that outlives the state frees nothing that is gone.
  s.state.reset();
  b.reset();
}

TEST(ServerState, OneAddressOpensNoMoreThanItsShareAndTheOthersAreNotHeldUp) {
  StateInDir s([](ServerConfig& c) { c.limits.per_address.max_connections = 2; });
  auto a = open_from(*s.state, "10.0.0.1");
  auto b = open_from(*s.state, "10.0.0.1");
  ASSERT_TRUE(a && b);
  std::string why;
  EXPECT_FALSE(open_from(*s.state, "10.0.0.1", &why));
  EXPECT_NE(why.find("your address has 2 connections open"), std::string::npos) << why;
  EXPECT_EQ(s.state->open_connections(), 2u);  // the refusal gave its server-wide place back
  EXPECT_TRUE(open_from(*s.state, "10.0.0.2"));
  EXPECT_TRUE(open_from(*s.state, "::1"));
  a.reset();
  EXPECT_TRUE(open_from(*s.state, "10.0.0.1"));  // a place of its own again
}

}  // namespace
}  // namespace cdp::server::test
