// The HTTP side: health, the REST API (maps, rooms, room creation with its 400s), and static
// files that never come from outside the web root.

#include "http_session.hpp"

#include <thread>

#include "test_server.hpp"

namespace cdp::server::test {
namespace {

TEST(HttpSession, Healthz) {
  TestServer server;
  const auto r = http_request(server.port(), http::verb::get, "/healthz");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.body_json().at("status"), "ok");
  EXPECT_EQ(r.content_type, "application/json");
  const auto stats = http_request(server.port(), http::verb::get, "/api/stats");
  EXPECT_EQ(stats.status, 200);
  EXPECT_EQ(stats.body_json().at("timed_steps").at("steps"), 0);
}

TEST(HttpSession, MapsListsNamesSizesAndStrategies) {
  TestServer server;
  const auto r = http_request(server.port(), http::verb::get, "/api/maps");
  ASSERT_EQ(r.status, 200);
  const json maps = r.body_json();
  // Every map file of the folder the server was given: the paper's four and the imported ones.
  ASSERT_EQ(maps.size(), list_map_files(CDP_MAPS_DIR).size());
  ASSERT_GE(maps.size(), 4u);
  for (const auto& m : maps) {
    const auto env = environment(m.at("name"));
    EXPECT_EQ(m.at("rows"), env->world->grid().rows());
    EXPECT_EQ(m.at("cols"), env->world->grid().cols());
    ASSERT_EQ(m.at("strategies").size(), static_cast<std::size_t>(env->bank->size()));
    EXPECT_EQ(m.at("strategies").at(0), env->bank->strategy(0).name());
  }
}

TEST(HttpSession, RoomsAreMadeAndListed) {
  TestServer server;
  EXPECT_EQ(http_request(server.port(), http::verb::get, "/api/rooms").body_json(), json::array());
  const json room = create_room(server.port(), {{"map", "crossroad"},
                                                {"method", "distance"},
                                                {"hider", "person"},
                                                {"strategy", "0"},
                                                {"participant", "P1"},
                                                {"step_period_ms", 250},
                                                {"step_limit", 50},
                                                {"show_map", false}});
  EXPECT_EQ(room.at("code").get<std::string>().size(), 5u);
  EXPECT_EQ(room.at("step_period_ms"), 250);
  EXPECT_EQ(room.at("strategy"),
            environment("crossroad")->bank->strategy(0).name());  // "0" is its index
  EXPECT_TRUE(room.at("seed").is_number_unsigned());              // drawn, and told
  const json rooms = http_request(server.port(), http::verb::get, "/api/rooms").body_json();
  ASSERT_EQ(rooms.size(), 1u);
  EXPECT_EQ(rooms[0].at("code"), room.at("code"));
  EXPECT_EQ(rooms[0].at("status"), "waiting");
  EXPECT_FALSE(rooms[0].contains("strategy"));  // nothing that helps a hider
  EXPECT_FALSE(rooms[0].contains("session"));   // a person's session starts when it joins

  // A hider who may not see the map gets its size only, and its view's symbols with each state.
  WsClient hider(server.port());
  const json welcome = hider.hello("hider", room.at("code"));
  ASSERT_EQ(welcome.at("type"), "welcome");
  EXPECT_FALSE(welcome.at("show_map"));
  EXPECT_FALSE(welcome.at("map").contains("grid"));
  EXPECT_FALSE(welcome.at("map").contains("hiding_spots"));
  const json state = hider.read();
  // ... and the walls and objects its cone holds, in line of sight.
  const World& world = *environment("crossroad")->world;
  const Pose hider_pose = pose_of(state.at("hider"));
  ASSERT_TRUE(state.contains("blocked_in_view"));
  EXPECT_FALSE(state.at("blocked_in_view").empty());  // a crossroad's hallways have walls
  for (const auto& b : state.at("blocked_in_view")) {
    const Cell c{b.at(0).get<int>(), b.at(1).get<int>()};
    EXPECT_TRUE(world.grid().blocked(c));
    EXPECT_TRUE(in_cone(hider_pose, c, world.map().field_of_view));
    EXPECT_EQ(b.at(2).get<std::string>().size(), 1u);
  }
}

TEST(HttpSession, BadRoomRequestsGet400WithAClearError) {
  TestServer server;
  struct Case {
    std::string body;
    std::string code;
    std::string mentions;
  };
  const std::vector<Case> cases = {
      {"{not json", "bad_json", "JSON"},
      {"[]", "bad_json", "object"},
      {R"({})", "bad_field", "map"},
      {R"({"map":"atlantis"})", "unknown_map", "atlantis"},
      {R"({"map":"crossroad","method":"magic"})", "bad_field", "method"},
      {R"({"map":"crossroad","hider":"robot"})", "bad_field", "hider"},
      {R"({"map":"crossroad","hider":"simulated"})", "bad_field", "strategy"},
      {R"({"map":"crossroad","strategy":"under-the-rug"})", "bad_field", "under-the-rug"},
      {R"({"map":"crossroad","step_period_ms":-5})", "bad_field", "step_period_ms"},
      {R"({"map":"crossroad","step_period_ms":"fast"})", "bad_field", "step_period_ms"},
      {R"({"map":"crossroad","step_limit":0})", "bad_field", "step_limit"},
      {R"({"map":"crossroad","seed":-1})", "bad_field", "seed"},
      {R"({"map":"crossroad","show_map":"yes"})", "bad_field", "show_map"},
      {R"({"map":"crossroad","step_period":100})", "bad_field", "step_period"},
      {R"({"map":"crossroad","seeker":5})", "bad_field", "seeker"},
      {R"({"map":"crossroad","seeker":{"horizon":0}})", "bad_field", "horizon"},
      {R"({"map":"crossroad","seeker":{"horizon":13}})", "bad_field", "between 1 and 12"},
      {R"({"map":"crossroad","seeker":{"lambda_cdp":-1}})", "bad_field", "lambda_cdp"},
      {R"({"map":"crossroad","seeker":{"lambda_task":"x"}})", "bad_field", "lambda_task"},
      {R"({"map":"crossroad","seeker":{"likelihood":"vibes"}})", "bad_field", "vibes"},
      {R"({"map":"crossroad","seeker":{"switching":1.5}})", "bad_field", "switching"},
      {R"({"map":"crossroad","seeker":{"theta":3}})", "bad_field", "theta"},
  };
  for (const auto& c : cases) {
    const auto r = http_request(server.port(), http::verb::post, "/api/rooms", c.body, kToken);
    EXPECT_EQ(r.status, 400) << c.body;
    const json e = r.body_json();
    EXPECT_EQ(e.value("type", ""), "error") << c.body;
    EXPECT_EQ(e.value("code", ""), c.code) << c.body << " -> " << r.body;
    EXPECT_NE(e.value("message", "").find(c.mentions), std::string::npos)
        << c.body << " -> " << r.body;
  }
  EXPECT_EQ(http_request(server.port(), http::verb::get, "/api/rooms").body_json(), json::array());
  EXPECT_EQ(http_request(server.port(), http::verb::delete_, "/api/rooms").status, 405);
  EXPECT_EQ(http_request(server.port(), http::verb::get, "/api/nothing").status, 404);
}

// The status line and the error body of a raw answer.
struct RawAnswer {
  int status = 0;
  json body;
};
RawAnswer parse_raw(const std::string& answer) {
  RawAnswer r;
  if (answer.rfind("HTTP/1.1 ", 0) == 0) r.status = std::stoi(answer.substr(9, 3));
  const auto body = answer.find("\r\n\r\n");
  if (body != std::string::npos) r.body = json::parse(answer.substr(body + 4), nullptr, false);
  return r;
}

TEST(HttpSession, EveryBadRequestIsAnsweredWithItsStatusAndAnErrorBody) {
  TestServer server;
  struct Case {
    std::string name;
    std::string bytes;
    int status;
    std::string mentions;
  };
  const std::string get = "GET /healthz HTTP/1.1\r\nHost: x\r\n";
  const std::vector<Case> cases = {
      {"a header section over 8 KiB", get + "X-Big: " + std::string(9000, 'a') + "\r\n\r\n", 431,
       "8192 bytes"},
      {"a garbage request line", "HELLO THERE\r\n\r\n", 400, "could not be read"},
      {"a request line with no version", "GET /healthz\r\n\r\n", 400, "could not be read"},
      {"a NUL in a header", get + "X-Nul: a" + std::string(1, '\0') + "b\r\n\r\n", 400,
       "could not be read"},
      {"a negative Content-Length",
       "POST /api/rooms HTTP/1.1\r\nHost: x\r\nContent-Length: -5\r\n\r\n", 400,
       "could not be read"},
      {"two Content-Lengths that disagree",
       "POST /api/rooms HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\nContent-Length: 3\r\n\r\n{}",
       400, "could not be read"},
      {"a bad chunk",
       "POST /api/rooms HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n", 400,
       "could not be read"},
      {"a body over 64 KiB",
       "POST /api/rooms HTTP/1.1\r\nHost: x\r\nContent-Length: 70000\r\n\r\n" +
           std::string(70000, ' '),
       413, "65536 bytes"},
  };
  for (const auto& c : cases) {
    const RawAnswer r = parse_raw(raw_http(server.port(), c.bytes));
    EXPECT_EQ(r.status, c.status) << c.name;
    EXPECT_EQ(r.body.value("type", ""), "error") << c.name;
    EXPECT_EQ(r.body.value("code", ""), "bad_request") << c.name;
    EXPECT_NE(r.body.value("message", "").find(c.mentions), std::string::npos)
        << c.name << ": " << r.body.dump();
  }
  // A client that goes away mid-request is nobody to answer, and the server carries on.
  EXPECT_EQ(raw_http(server.port(), "GET /heal"), "");
  EXPECT_EQ(http_request(server.port(), http::verb::get, "/healthz").status, 200);
}

TEST(HttpSession, OnlyTheOperatorTokenMakesRooms) {
  TestServer server;
  const std::string body = R"({"map":"crossroad"})";
  auto post = [&](std::optional<std::string> authorization) {
    std::string bytes = "POST /api/rooms HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n";
    if (authorization) bytes += "Authorization: " + *authorization + "\r\n";
    bytes += "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
    return parse_raw(raw_http(server.port(), bytes));
  };
  for (const std::optional<std::string>& refused :
       {std::optional<std::string>{}, std::optional<std::string>{"Bearer wrong"},
        std::optional<std::string>{std::string("Bearer ") + kToken + "x"},
        std::optional<std::string>{std::string("Basic ") + kToken},
        std::optional<std::string>{"Bearer"}, std::optional<std::string>{"Bearer "}}) {
    const RawAnswer r = post(refused);
    EXPECT_EQ(r.status, 401) << refused.value_or("(none)");
    EXPECT_EQ(r.body.value("code", ""), "unauthorized") << refused.value_or("(none)");
  }
  EXPECT_EQ(http_request(server.port(), http::verb::get, "/api/rooms").body_json(), json::array());
  EXPECT_EQ(post(std::string("Bearer ") + kToken).status, 201);
  EXPECT_EQ(post(std::string("bearer ") + kToken).status, 201);  // the scheme is case-blind
  EXPECT_EQ(http_request(server.port(), http::verb::get, "/api/rooms").body_json().size(), 2u);
}

TEST(HttpSession, RoomsPastTheCapAreRefusedBusyUntilOneIsRemoved) {
  Limits limits = TestServer::fast_limits();
  limits.max_rooms = 2;
  limits.ended_room_retention = 0ms;
  TestServer server(limits);
  const json person = {{"map", "crossroad"}};
  create_room(server.port(), person);
  create_room(server.port(), {{"map", "crossroad"},
                              {"hider", "simulated"},
                              {"strategy", "0"},
                              {"step_limit", 3},
                              {"seed", 1}});
  const auto refused =
      http_request(server.port(), http::verb::post, "/api/rooms", person.dump(), kToken);
  EXPECT_EQ(refused.status, 503);
  EXPECT_EQ(refused.body_json().value("code", ""), "server_busy");
  EXPECT_NE(refused.body_json().value("message", "").find("2 rooms"), std::string::npos);
  // The simulated game ends within its three steps and, kept for no time, is removed: there is
  // room again.
  for (int i = 0; i < 200; ++i) {
    const auto r =
        http_request(server.port(), http::verb::post, "/api/rooms", person.dump(), kToken);
    if (r.status == 201) return;
    ASSERT_EQ(r.status, 503);
    std::this_thread::sleep_for(20ms);
  }
  FAIL() << "no room was freed";
}

TEST(HttpSession, ARoomNobodyJoinsExpiresAndCannotBeJoined) {
  Limits limits = TestServer::fast_limits();
  limits.waiting_room_expiry = 300ms;
  TestServer server(limits);
  const std::string waiting = create_room(server.port(), {{"map", "crossroad"}}).at("code");
  const std::string played = create_room(server.port(), {{"map", "crossroad"}}).at("code");
  WsClient hider(server.port());
  hider.send({{"type", "hello"}, {"version", 1}, {"role", "hider"}, {"room", played}});
  ASSERT_EQ(hider.read_until("welcome").value("type", ""), "welcome");
  std::this_thread::sleep_for(400ms);
  // Gone at once, before any listing sweeps it.
  WsClient early(server.port());
  early.send({{"type", "hello"}, {"version", 1}, {"role", "spectator"}, {"room", waiting}});
  EXPECT_EQ(early.read_until("error").value("code", ""), "unknown_room");
  const json rooms = http_request(server.port(), http::verb::get, "/api/rooms").body_json();
  ASSERT_EQ(rooms.size(), 1u) << rooms.dump();
  EXPECT_EQ(rooms[0].at("code"), played);  // a room in play does not expire
  WsClient late(server.port());
  late.send({{"type", "hello"}, {"version", 1}, {"role", "hider"}, {"room", waiting}});
  EXPECT_EQ(late.read_until("error").value("code", ""), "unknown_room");
}

TEST(HttpSession, ARoomRunsWithItsOwnSeekerSettingsAndLogsThem) {
  TestServer server;
  const json room =
      create_room(server.port(),
                  {{"map", "crossroad"},
                   {"method", "distance"},
                   {"seeker", {{"horizon", 3}, {"lambda_task", 2.5}, {"likelihood", "action"}}}});
  // The answer shows every setting the room runs with: the ones asked for, the server's others.
  const json& s = room.at("seeker");
  EXPECT_EQ(s.at("horizon"), 3);
  EXPECT_EQ(s.at("lambda_task"), 2.5);
  EXPECT_EQ(s.at("likelihood"), "action");
  EXPECT_EQ(s.at("lambda_cdp"), 1.0);
  EXPECT_EQ(s.at("cone_penalty"), 4);
  // Another room on the same map keeps the server's settings.
  const json other = create_room(server.port(), {{"map", "crossroad"}});
  EXPECT_EQ(other.at("seeker").at("horizon"), 5);
  EXPECT_EQ(other.at("seeker").at("likelihood"), "state");
  // The session log holds the room's configuration once its session starts.
  WsClient hider(server.port());
  ASSERT_EQ(hider.hello("hider", room.at("code")).at("type"), "welcome");
  ASSERT_EQ(hider.read().at("type"), "state");
  SessionLog log(server.db());
  const auto sessions = log.sessions();
  ASSERT_EQ(sessions.size(), 1u);
  const json config = json::parse(sessions[0].info.config_json);
  EXPECT_EQ(config.at("rhp").at("horizon"), 3);
  EXPECT_EQ(config.at("rhp").at("lambda_task"), 2.5);
  EXPECT_EQ(config.at("rhp").at("influence"), false);
  EXPECT_EQ(config.at("belief").at("likelihood"), "action");
}

TEST(HttpSession, StaticFilesComeFromTheWebRoot) {
  TestServer server;
  auto get = [&](const std::string& target) {
    return http_request(server.port(), http::verb::get, target);
  };
  EXPECT_EQ(get("/").body, "<html>the lobby</html>");
  EXPECT_EQ(get("/").content_type, "text/html; charset=utf-8");
  EXPECT_EQ(get("/index.html?x=1").body, "<html>the lobby</html>");
  EXPECT_EQ(get("/app.js").content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(get("/font.ttf").content_type, "font/ttf");
  EXPECT_EQ(get("/cue.wav").content_type, "audio/wav");
  EXPECT_EQ(get("/sub/").body, "<html>sub</html>");
  EXPECT_EQ(get("/sub").body, "<html>sub</html>");
  EXPECT_EQ(get("/%61pp.js").status, 200);
  EXPECT_EQ(get("/missing.html").status, 404);
}

TEST(HttpSession, NoPathOutsideTheWebRootIsEverServed) {
  TestServer server;
  // What lies beside the web root: the database, secret.txt, and the repository beyond.
  for (const std::string& target : std::vector<std::string>{
           "/../secret.txt", "/../CMakeLists.txt", "/../../CMakeLists.txt", "/%2e%2e/secret.txt",
           "/%2E%2E/secret.txt", "/.%2e/secret.txt", "/%2e%2e%2fsecret.txt",
           "/sub/../../secret.txt", "/sub/%2e%2e/%2e%2e/secret.txt", "/..%2fsecret.txt",
           "/..%5csecret.txt", "/link.txt", "/../sessions.sqlite", "/%00/index.html", "/%zz",
           "//etc/passwd", "/" + (server.dir() / "secret.txt").string()}) {
    const auto r = http_request(server.port(), http::verb::get, target);
    EXPECT_NE(r.status, 200) << target;
    EXPECT_EQ(r.body.find("SECRET"), std::string::npos) << target;
  }
  // The server is still well.
  EXPECT_EQ(http_request(server.port(), http::verb::get, "/healthz").status, 200);
}

TEST(HttpSession, ResolveStaticPathKeepsInsideTheRoot) {
  TempDir dir;
  write_file(dir.path() / "root" / "a.txt", "a");
  write_file(dir.path() / "outside.txt", "o");
  const auto root = dir.path() / "root";
  EXPECT_TRUE(resolve_static_path(root, "/a.txt"));
  EXPECT_FALSE(resolve_static_path(root, "/../outside.txt"));
  EXPECT_FALSE(resolve_static_path(root, "/%2e%2e/outside.txt"));
  EXPECT_FALSE(resolve_static_path(root, "a.txt"));
  EXPECT_FALSE(resolve_static_path(root, "/a.txt%"));
  EXPECT_FALSE(resolve_static_path(dir.path() / "nowhere", "/a.txt"));
}

}  // namespace
}  // namespace cdp::server::test
