// The WebSocket connection facing bad input: every malformed message gets an `error` with its
// code and the connection carries on (a ping after each is answered); the inspector without the
// token and a wrong protocol version are refused and closed; the strictness rules of
// docs/protocol.md (unknown and repeated fields, integers, invalid UTF-8) hold over a real
// connection; the limits (message size, rate) hold; and another room's game goes on untouched
// meanwhile.

#include <thread>

#include "test_server.hpp"

namespace cdp::server::test {
namespace {

const std::string kMap = "small-dense-room";

// Sends a message, expects an error with this code, then checks the connection still answers.
void expect_error_then_alive(WsClient& c, const std::string& text, const std::string& code) {
  c.send_text(text);
  const json e = c.read();
  EXPECT_EQ(e.at("type"), "error") << text << " -> " << e.dump();
  EXPECT_EQ(e.value("code", ""), code) << text << " -> " << e.dump();
  EXPECT_FALSE(e.value("message", "").empty());
  c.send({{"type", "ping"}});
  EXPECT_EQ(c.read().at("type"), "pong") << "after " << text;
}

TEST(WebsocketSession, PingIsAnswered) {
  TestServer server;
  WsClient c(server.port());
  c.send({{"type", "ping"}});
  EXPECT_EQ(c.read().at("type"), "pong");
}

TEST(WebsocketSession, MalformedInputGetsAnErrorAndTheConnectionCarriesOn) {
  TestServer server;
  // A game in another room, which must finish untouched by all of this.
  const json other = create_room(server.port(), {{"map", kMap},
                                                 {"hider", "simulated"},
                                                 {"strategy", "0"},
                                                 {"step_period_ms", 5},
                                                 {"step_limit", 40},
                                                 {"seed", 6}});
  WsClient watcher(server.port());
  ASSERT_EQ(watcher.hello("spectator", other.at("code")).at("type"), "welcome");

  const json room = create_room(server.port(), {{"map", kMap}, {"hider", "person"}, {"seed", 1}});
  const std::string code = room.at("code");
  WsClient c(server.port());
  expect_error_then_alive(c, "{not json", "bad_json");
  expect_error_then_alive(c, "", "bad_json");
  expect_error_then_alive(c, "[1,2,3]", "bad_json");
  expect_error_then_alive(c, "\"hello\"", "bad_json");
  expect_error_then_alive(c, "{}", "bad_field");
  expect_error_then_alive(c, R"({"type":7})", "bad_field");
  expect_error_then_alive(c, R"({"type":"dance"})", "unknown_type");
  expect_error_then_alive(c, R"({"type":"hello","version":1,"role":"king","room":"X"})",
                          "bad_field");
  expect_error_then_alive(c, R"({"type":"hello","version":1,"role":"hider"})", "bad_field");
  expect_error_then_alive(c, R"({"type":"hello","version":1,"role":"spectator","room":"NOPE"})",
                          "unknown_room");
  expect_error_then_alive(c, R"({"type":"action","step":0,"action":"N"})", "not_joined");
  expect_error_then_alive(c, R"({"type":"control","command":"pause"})", "not_joined");
  expect_error_then_alive(c, R"({"type":"action","step":0,"action":"UP"})", "bad_field");
  expect_error_then_alive(c, R"({"type":"action","step":-1,"action":"N"})", "bad_field");
  expect_error_then_alive(c, R"({"type":"action","action":"N"})", "bad_field");
  expect_error_then_alive(c, R"({"type":"control","command":"rewind"})", "bad_field");
  expect_error_then_alive(c, R"({"type":"ping","colour":"red"})", "bad_field");
  expect_error_then_alive(c, R"({"type":"ping","type":"ping"})", "bad_field");
  expect_error_then_alive(
      c, R"({"type":"hello","version":1,"role":"spectator","room":"NOPE","colour":"red"})",
      "bad_field");
  c.send_binary(std::string("\x01\x02\x03", 3));
  EXPECT_EQ(c.read().at("code"), "bad_json");

  // Joined as the hider: out-of-turn and illegal actions.
  const json welcome = c.hello("hider", code);
  ASSERT_EQ(welcome.at("type"), "welcome") << welcome.dump();
  const json state = c.read();
  ASSERT_EQ(state.at("type"), "state");
  ASSERT_EQ(state.at("step"), 0);
  expect_error_then_alive(
      c, R"({"type":"hello","version":1,"role":"spectator","room":")" + code + "\"}",
      "already_joined");
  expect_error_then_alive(c, R"({"type":"action","step":5,"action":"stay"})", "out_of_turn");
  expect_error_then_alive(c, R"({"type":"control","command":"pause"})", "forbidden");
  // A move into a wall: find one from the hider's cell.
  const Pose at = pose_of(state.at("hider"));
  const Grid& grid = environment(kMap)->world->grid();
  for (Action a : kAllActions) {
    if (!grid.is_legal(at.cell, a)) {
      expect_error_then_alive(
          c, json{{"type", "action"}, {"step", 0}, {"action", std::string(action_name(a))}}.dump(),
          "illegal_move");
      break;
    }
  }
  // And the game still takes a good action.
  c.send({{"type", "action"}, {"step", 0}, {"action", "stay"}});
  EXPECT_EQ(c.read_until("state").at("step"), 1);

  // A second hider and a spectator's action.
  WsClient second(server.port());
  EXPECT_EQ(second.hello("hider", code).at("code"), "role_taken");
  const json sw = second.hello("spectator", code);  // after a refusal, another hello is fine
  EXPECT_EQ(sw.at("type"), "welcome") << sw.dump();
  second.read_until("state");
  expect_error_then_alive(second, R"({"type":"action","step":1,"action":"stay"})", "out_of_turn");
  // A simulated room has no place for a person.
  WsClient third(server.port());
  EXPECT_EQ(third.hello("hider", other.at("code")).at("code"), "role_taken");

  const json end = watcher.read_until("end");
  EXPECT_TRUE(end.at("outcome") == "caught" || end.at("outcome") == "escaped");
}

TEST(WebsocketSession, InspectorWithoutTheTokenIsRefusedAndClosed) {
  TestServer server;
  const json room = create_room(server.port(), {{"map", kMap}, {"hider", "person"}});
  for (const std::optional<std::string>& token :
       {std::optional<std::string>{}, std::optional<std::string>{"wrong"},
        std::optional<std::string>{""}}) {
    WsClient c(server.port());
    const json e = c.hello("inspector", room.at("code"), token);
    EXPECT_EQ(e.at("type"), "error");
    EXPECT_EQ(e.at("code"), "unauthorized");
    EXPECT_TRUE(c.closes());
    EXPECT_EQ(c.close_reason().code, websocket::close_code::policy_error);
  }
  WsClient good(server.port());
  EXPECT_EQ(good.hello("inspector", room.at("code"), std::string(kToken)).at("type"), "welcome");
}

TEST(WebsocketSession, AnotherProtocolVersionIsRefusedAndClosed) {
  TestServer server;
  const json room = create_room(server.port(), {{"map", kMap}, {"hider", "person"}});
  WsClient c(server.port());
  c.send({{"type", "hello"},
          {"version", kProtocolVersion + 1},
          {"role", "spectator"},
          {"room", room.at("code")}});
  EXPECT_EQ(c.read().at("code"), "unsupported_version");
  EXPECT_TRUE(c.closes());
}

// ---- Strictness (docs/protocol.md) over a real connection ----------------------------------

// Sends a message, expects an error with this code, then a close with the policy code (1008).
void expect_error_then_closed(WsClient& c, const std::string& text, const std::string& code) {
  c.send_text(text);
  const json e = c.read();
  EXPECT_EQ(e.at("type"), "error") << text << " -> " << e.dump();
  EXPECT_EQ(e.value("code", ""), code) << text << " -> " << e.dump();
  EXPECT_TRUE(c.closes()) << text;
  EXPECT_EQ(c.close_reason().code, websocket::close_code::policy_error) << text;
}

TEST(WebsocketSession, AHelloVersionMissingOrNotTheIntegerOneIsUnsupportedAndClosed) {
  TestServer server;
  const json room = create_room(server.port(), {{"map", kMap}, {"hider", "person"}});
  const std::string code = room.at("code");
  for (const std::string version : {"", R"("version":"1",)", R"("version":1.5,)",
                                    R"("version":1.0,)", R"("version":-0,)", R"("version":2,)"}) {
    WsClient c(server.port());
    expect_error_then_closed(
        c, R"({"type":"hello",)" + version + R"("role":"spectator","room":")" + code + "\"}",
        "unsupported_version");
  }
  WsClient good(server.port());
  EXPECT_EQ(good.hello("spectator", code).at("type"), "welcome");
}

TEST(WebsocketSession, AnInspectorTokenThatIsNotAStringIsUnauthorizedAndClosed) {
  TestServer server;
  const json room = create_room(server.port(), {{"map", kMap}, {"hider", "person"}});
  const std::string code = room.at("code");
  for (const std::string token : {"5", "null", "[\"test-inspector-token\"]"}) {
    WsClient c(server.port());
    expect_error_then_closed(c,
                             R"({"type":"hello","version":1,"role":"inspector","room":")" + code +
                                 R"(","token":)" + token + "}",
                             "unauthorized");
  }
  // A spectator needs no token: the wrong kind of one is a bad field, and it may try again.
  WsClient spectator(server.port());
  expect_error_then_alive(
      spectator,
      R"({"type":"hello","version":1,"role":"spectator","room":")" + code + R"(","token":5})",
      "bad_field");
  EXPECT_EQ(spectator.hello("spectator", code).at("type"), "welcome");
}

TEST(WebsocketSession, InvalidUtf8InATextFrameClosesWith1007) {
  TestServer server;
  WsClient c(server.port());
  c.send_text("{\"type\":\"ping\",\"x\":\"\xff\xfe\"}");
  EXPECT_TRUE(c.closes());
  EXPECT_EQ(c.close_reason().code, websocket::close_code::bad_payload);
  // No error message came first: Beast refused the frame before the server read it.
  EXPECT_TRUE(c.received().empty());
  WsClient fresh(server.port());  // the server carries on
  fresh.send({{"type", "ping"}});
  EXPECT_EQ(fresh.read().at("type"), "pong");
}

// What the hider sends that is refused is not played: after each refusal the game is still at
// step 0, and then takes a good action for it.
TEST(WebsocketSession, ActionsWithUnknownOrRepeatedFieldsOrBadStepsAreRefusedNotPlayed) {
  TestServer server;
  const json mine = create_room(server.port(), {{"map", kMap}, {"hider", "person"}, {"seed", 1}});
  const json other = create_room(server.port(), {{"map", kMap}, {"hider", "person"}, {"seed", 2}});
  const std::string other_code = other.at("code");
  WsClient hider(server.port());
  ASSERT_EQ(hider.hello("hider", mine.at("code")).at("type"), "welcome");
  ASSERT_EQ(hider.read().at("step"), 0);
  // An action naming another room is refused, not played in the sender's.
  for (const std::string& text :
       {R"({"type":"action","step":0,"action":"stay","room":")" + other_code + "\"}",
        std::string(R"({"type":"action","step":5,"step":0,"action":"stay"})"),
        std::string(R"({"type":"action","step":-1,"action":"stay"})"),
        std::string(R"({"type":"action","step":-0,"action":"stay"})"),
        std::string(R"({"type":"action","step":0.0,"action":"stay"})")}) {
    hider.send_text(text);
    const json e = hider.read();
    EXPECT_EQ(e.at("type"), "error") << text << " -> " << e.dump();
    EXPECT_EQ(e.value("code", ""), "bad_field") << text << " -> " << e.dump();
  }
  hider.send({{"type", "action"}, {"step", 0}, {"action", "stay"}});
  const json state = hider.read();
  EXPECT_EQ(state.at("type"), "state") << state.dump();
  EXPECT_EQ(state.at("step"), 1);
  // Nothing happened in the other room: it still waits for its hider. (This room's listing is
  // updated after its broadcast, so the state above, not the listing, shows its step.)
  for (const json& r : server.server().state().rooms_json(true)) {
    if (r.at("code") == other_code) {
      EXPECT_EQ(r.at("status"), "waiting") << r.dump();
    }
  }
}

TEST(WebsocketSession, TheWelcomeCarriesYourStrategyOnlyWhenTheRoomAsksOne) {
  TestServer server;
  const json none = create_room(server.port(), {{"map", kMap}, {"hider", "person"}});
  WsClient a(server.port());
  const json wa = a.hello("hider", none.at("code"));
  ASSERT_EQ(wa.at("type"), "welcome") << wa.dump();
  EXPECT_FALSE(wa.contains("your_strategy")) << wa.dump();
  const json asked = create_room(
      server.port(), {{"map", kMap}, {"hider", "person"}, {"strategy", "behind-cabinet"}});
  WsClient b(server.port());
  const json wb = b.hello("hider", asked.at("code"));
  ASSERT_EQ(wb.at("type"), "welcome") << wb.dump();
  EXPECT_EQ(wb.value("your_strategy", ""), "behind-cabinet");
}

TEST(WebsocketSession, AMessageOverTheSizeLimitClosesTheConnection) {
  Limits limits = TestServer::fast_limits();
  limits.max_message_bytes = 1024;
  TestServer server(limits);
  WsClient c(server.port());
  // Padded with white space, as a field would be refused as unknown.
  c.send_text(R"({"type":"ping")" + std::string(900, ' ') + "}");
  EXPECT_EQ(c.read().at("type"), "pong");
  c.send_text(R"({"type":"ping")" + std::string(2000, ' ') + "}");
  EXPECT_TRUE(c.closes());
  EXPECT_EQ(c.close_reason().code, websocket::close_code::too_big);
  WsClient fresh(server.port());  // the server carries on
  fresh.send({{"type", "ping"}});
  EXPECT_EQ(fresh.read().at("type"), "pong");
}

TEST(WebsocketSession, TheRateLimitDropsExcessAndClosesOnSustainedAbuse) {
  Limits limits;
  limits.messages_per_second = 50;
  limits.burst = 10;
  limits.max_drops = 30;
  TestServer server(limits);
  {
    WsClient c(server.port());
    for (int i = 0; i < 20; ++i) c.send({{"type", "ping"}});
    int pongs = 0;
    int limited = 0;
    for (int i = 0; i < 20; ++i) {
      const json m = c.read();
      if (m.at("type") == "pong") ++pongs;
      if (m.value("code", "") == "rate_limited") ++limited;
    }
    EXPECT_GE(pongs, 10);
    EXPECT_GE(limited, 1);
    EXPECT_EQ(pongs + limited, 20);
    std::this_thread::sleep_for(300ms);  // the bucket refills
    c.send({{"type", "ping"}});
    EXPECT_EQ(c.read().at("type"), "pong");
  }
  WsClient abuser(server.port());
  for (int i = 0; i < 200; ++i) {
    try {
      abuser.send({{"type", "ping"}});
    } catch (const std::exception&) {
      break;  // already closed
    }
  }
  EXPECT_TRUE(abuser.closes());
  EXPECT_EQ(abuser.close_reason().code, websocket::close_code::policy_error);
}

TEST(WebsocketSession, UpgradeElsewhereThanWsIsRefused) {
  TestServer server;
  EXPECT_THROW(WsClient(server.port(), "/other"), boost::system::system_error);
}

}  // namespace
}  // namespace cdp::server::test
