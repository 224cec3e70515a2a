// The live link against a real server in-process (tests/server/test_server.hpp): a hider and an
// inspector play through their connections, a connection without a room joins the one pick_room
// picks, the inspector's controls reach the room, closing leaves the room, and every way of not
// getting in (no room, a wrong token, no server) ends as a closed connection that says why. And
// pick_room itself, on GET /api/rooms's answers. The debugger's questions are answered into the
// snapshot.

#include "net/connection.hpp"

#include <gtest/gtest.h>

#include <boost/asio/ip/tcp.hpp>
#include <chrono>
#include <functional>
#include <thread>

#include "logic/debugger_logic.hpp"
#include "server/test_server.hpp"

namespace cdp::client::test {
namespace {

using nlohmann::json;
using server::test::create_room;
using server::test::kToken;
using server::test::TestServer;
using namespace std::chrono_literals;

const std::string kMap = "small-dense-room";

WsUrl url_of(unsigned short port) {
  WsUrl url;
  url.host = "127.0.0.1";
  url.port = std::to_string(port);
  return url;
}

ConnectOptions options(unsigned short port, Role role, std::optional<std::string> room,
                       std::optional<std::string> token = std::nullopt) {
  ConnectOptions o;
  o.url = url_of(port);
  o.role = role;
  o.room = std::move(room);
  o.token = std::move(token);
  return o;
}

// True once `done` holds. The deadline only keeps a broken connection from hanging the test;
// no test measures how long anything takes.
bool eventually(const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

// Syncs as the render loop does, once a "frame", until the snapshot satisfies `done`; returns the
// last snapshot taken.
Snapshot sync_until(Connection& c, const std::function<bool(const Snapshot&)>& done) {
  std::vector<Request> none;
  Snapshot s = c.sync(none);
  eventually([&] {
    s = c.sync(none);
    return done(s);
  });
  return s;
}

// A room on the server's shared state, made as POST /api/rooms makes it.
std::string room_code(TestServer& server, const json& request) {
  return create_room(server.port(), request).at("code").get<std::string>();
}

// The room as GET /api/rooms lists it.
json listed(TestServer& server, const std::string& code) {
  for (const json& r : server.server().state().rooms_json(true)) {
    if (r.at("code") == code) return r;
  }
  throw std::runtime_error("room " + code + " is not listed");
}

// A simulated room whose first step is a minute away: running, and still at step 0 throughout.
json slow_simulated_room() {
  return {{"map", kMap},
          {"hider", "simulated"},
          {"strategy", "0"},
          {"step_period_ms", session::kMaxStepPeriodMs},
          {"seed", 2}};
}

TEST(Connection, AHiderAndAnInspectorPlayThroughTheirConnections) {
  TestServer server;
  const std::string code = room_code(server, {{"map", kMap}, {"hider", "person"}, {"seed", 1}});
  Connection inspector(options(server.port(), Role::Inspector, code, std::string(kToken)));
  Snapshot in = sync_until(inspector, [](const Snapshot& s) { return s.map.has_value(); });
  ASSERT_TRUE(in.map) << in.connection;
  EXPECT_EQ(in.connection, "connected to " + url_of(server.port()).text() + ", room " + code);
  EXPECT_EQ(in.room, code);
  EXPECT_EQ(in.role, Role::Inspector);
  EXPECT_EQ(in.method, "cdp");
  EXPECT_EQ(in.strategies.size(),
            static_cast<std::size_t>(server::test::environment(kMap)->bank->size()));

  Connection hider(options(server.port(), Role::Hider, code));
  Snapshot h = sync_until(hider, [](const Snapshot& s) { return s.state.has_value(); });
  ASSERT_TRUE(h.state) << h.connection;
  EXPECT_EQ(h.state->step, 0);
  EXPECT_FALSE(h.inspect);
  EXPECT_FALSE(h.method);  // the hider is not told which seeker it plays

  // The hider's action goes at the sync point and is remembered for its step at once.
  std::vector<Request> requests{session::ActionInput{0, Action::Stay, {}, {}}};
  h = hider.sync(requests);
  EXPECT_TRUE(requests.empty());
  EXPECT_EQ(h.action_sent_for_step, 0);
  h = sync_until(hider, [](const Snapshot& s) { return s.step() == 1; });
  EXPECT_EQ(h.step(), 1) << h.connection;

  in = sync_until(inspector, [](const Snapshot& s) { return s.step() == 1; });
  ASSERT_EQ(in.step(), 1) << in.connection;
  ASSERT_TRUE(in.inspect);
  EXPECT_EQ(in.inspect->hider_action, Action::Stay);
  ASSERT_EQ(in.history.size(), 2u);
  EXPECT_EQ(in.history[0].step, 0);
  EXPECT_TRUE(in.errors.empty()) << in.errors.front();
}

TEST(Connection, WithoutARoomItJoinsTheRoomPickRoomPicks) {
  TestServer server;
  const std::string waiting = room_code(server, {{"map", kMap}, {"hider", "person"}});
  const std::string running = room_code(server, slow_simulated_room());
  // A simulated room starts on its own strand, after the answer that made it: the inspector
  // looks for it once it runs. And the inspector joins before the hider, since once the hider is
  // in the waiting room runs too, and the pick would depend on which connection was faster.
  ASSERT_TRUE(eventually([&] { return listed(server, running).at("status") == "running"; }));
  Connection inspector(options(server.port(), Role::Inspector, std::nullopt, std::string(kToken)));
  const Snapshot in = sync_until(inspector, [](const Snapshot& s) { return s.map.has_value(); });
  Connection hider(options(server.port(), Role::Hider, std::nullopt));
  const Snapshot h = sync_until(hider, [](const Snapshot& s) { return s.map.has_value(); });
  EXPECT_EQ(in.room, running) << in.connection;
  EXPECT_EQ(h.room, waiting) << h.connection;
}

TEST(Connection, TheInspectorsControlsReachTheRoom) {
  TestServer server;
  const std::string code = room_code(server, slow_simulated_room());
  Connection inspector(options(server.port(), Role::Inspector, code, std::string(kToken)));
  Snapshot s = sync_until(inspector, [](const Snapshot& x) { return x.status == "running"; });
  ASSERT_EQ(s.status, "running") << s.connection;
  std::vector<Request> requests{session::Control{session::ControlCommand::Pause}};
  inspector.sync(requests);
  s = sync_until(inspector, [](const Snapshot& x) { return x.status == "paused"; });
  EXPECT_EQ(s.status, "paused");
  EXPECT_EQ(listed(server, code).at("status"), "paused");
  requests = {session::Control{session::ControlCommand::Resume}};
  inspector.sync(requests);
  s = sync_until(inspector, [](const Snapshot& x) { return x.status == "running"; });
  EXPECT_EQ(s.status, "running");
  EXPECT_EQ(s.step(), 0);
}

// The planner debugger over the connection: a late inspector gets the game's decisions with the
// welcome's history, asks about one and gets the room's answers in its snapshot; the room's
// breakpoints come back as its whole set.
TEST(Connection, TheDebuggersQuestionsAreAnsweredIntoTheSnapshot) {
  TestServer server;
  const std::string code = room_code(server, {{"map", kMap},
                                              {"hider", "simulated"},
                                              {"strategy", "behind-desk"},
                                              {"step_period_ms", 0},
                                              {"seed", 9},
                                              {"step_limit", 60}});
  ASSERT_TRUE(eventually([&] { return listed(server, code).at("status") == "ended"; }));
  Connection inspector(options(server.port(), Role::Inspector, code, std::string(kToken)));
  Snapshot s = sync_until(inspector, [](const Snapshot& x) { return x.end.has_value(); });
  const auto latest = latest_decision(s);
  ASSERT_TRUE(latest) << "the seeker of seed 9 plans: pick another seed if it no longer does";
  QuestionMaker questions;
  std::vector<Request> requests{questions.decision(*latest), questions.open(*latest, {}),
                                session::Breakpoints{{{session::BreakWhen::OverBudget, 50}}}};
  inspector.sync(requests);
  s = sync_until(inspector, [](const Snapshot& x) {
    return x.debugger && x.debugger->decision && x.debugger->tree.node({}) &&
           x.debugger->breakpoints;
  });
  ASSERT_TRUE(s.debugger && s.debugger->decision) << s.connection;
  const DebuggerState& d = *s.debugger;
  EXPECT_EQ(d.decision->step, *latest);
  EXPECT_EQ(d.tree.step, *latest);
  EXPECT_TRUE(d.tree.opened({}));
  const auto chosen = d.tree.chosen_path();
  ASSERT_EQ(chosen.size(), 1u);
  EXPECT_EQ(chosen.front(), d.decision->plan.action);
  ASSERT_TRUE(d.breakpoints);
  EXPECT_EQ(d.breakpoints->set.size(), 1u);
  // A step with no decision: the question's error, said in the debugger.
  requests = {questions.open(0, {})};
  inspector.sync(requests);
  s = sync_until(inspector, [](const Snapshot& x) { return x.debugger && x.debugger->error; });
  ASSERT_TRUE(s.debugger && s.debugger->error);
  EXPECT_NE(s.debugger->error->find("no_decision"), std::string::npos) << *s.debugger->error;
}

TEST(Connection, ClosingTheConnectionLeavesTheRoom) {
  TestServer server;
  const std::string code = room_code(server, {{"map", kMap}, {"hider", "person"}});
  auto spectators = [&] { return listed(server, code).at("spectators").get<int>(); };
  {
    Connection spectator(options(server.port(), Role::Spectator, code));
    EXPECT_TRUE(eventually([&] { return spectators() == 1; }));
  }
  EXPECT_TRUE(eventually([&] { return spectators() == 0; }));
}

TEST(Connection, AHiderWithNoRoomToJoinIsToldWhy) {
  TestServer server;
  room_code(server, slow_simulated_room());  // not one a person can join
  Connection hider(options(server.port(), Role::Hider, std::nullopt));
  const Snapshot s =
      sync_until(hider, [](const Snapshot& x) { return x.connection.starts_with("closed"); });
  EXPECT_EQ(s.connection,
            "closed: no room waits for a person hider: make one with POST /api/rooms, or pass "
            "--room");
  EXPECT_TRUE(s.room.empty());
}

TEST(Connection, ARefusedInspectorSeesTheErrorAndTheClose) {
  TestServer server;
  const std::string code = room_code(server, {{"map", kMap}, {"hider", "person"}});
  Connection inspector(options(server.port(), Role::Inspector, code, std::string("wrong")));
  const Snapshot s =
      sync_until(inspector, [](const Snapshot& x) { return x.connection.starts_with("closed"); });
  EXPECT_TRUE(s.connection.starts_with("closed by the server (code 1008")) << s.connection;
  ASSERT_EQ(s.errors.size(), 1u);
  EXPECT_NE(s.errors[0].find("unauthorized"), std::string::npos) << s.errors[0];
  EXPECT_FALSE(s.map);
}

TEST(Connection, NoServerIsAClosedConnectionNamingTheAddress) {
  // A loopback port nothing listens on: bound for a moment to learn one, then let go.
  boost::asio::io_context ioc;
  boost::asio::ip::tcp::acceptor probe(
      ioc, {boost::asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(0)});
  const unsigned short port = probe.local_endpoint().port();
  probe.close();
  Connection c(options(port, Role::Spectator, std::string("ABCDE")));
  const Snapshot s =
      sync_until(c, [](const Snapshot& x) { return x.connection.starts_with("closed"); });
  EXPECT_TRUE(s.connection.starts_with("closed: cannot connect to " + url_of(port).text()))
      << s.connection;
  // Requests made meanwhile go nowhere and do not fail.
  std::vector<Request> requests{session::Control{session::ControlCommand::Pause}};
  EXPECT_EQ(c.sync(requests).connection, s.connection);
}

TEST(PickRoom, EachRoleItsRoom) {
  const std::string rooms = R"([
    {"code":"AAAAA","hider":"simulated","status":"ended"},
    {"code":"BBBBB","hider":"person","status":"waiting"},
    {"code":"CCCCC","hider":"simulated","status":"running"},
    {"code":"DDDDD","hider":"person","status":"running"}])";
  EXPECT_EQ(pick_room(rooms, Role::Inspector).room, "DDDDD");
  EXPECT_EQ(pick_room(rooms, Role::Hider).room, "BBBBB");
  EXPECT_EQ(
      pick_room(R"([{"code":"AAAAA","hider":"simulated","status":"ended"}])", Role::Inspector).room,
      "AAAAA");
  const RoomPick none =
      pick_room(R"([{"code":"AAAAA","hider":"simulated","status":"ended"}])", Role::Hider);
  EXPECT_FALSE(none.room);
  EXPECT_NE(none.why.find("--room"), std::string::npos);
  EXPECT_FALSE(pick_room("{}", Role::Inspector).room);
  EXPECT_FALSE(pick_room("[]", Role::Inspector).room);
}

}  // namespace
}  // namespace cdp::client::test
