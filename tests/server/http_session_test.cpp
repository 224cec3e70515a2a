// The HTTP side: health, the REST API (maps, rooms, room creation with its 400s), and static
// files that never come from outside the web root.

#include "http_session.hpp"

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
    const auto r = http_request(server.port(), http::verb::post, "/api/rooms", c.body);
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
