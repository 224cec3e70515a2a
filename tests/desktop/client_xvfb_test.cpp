// cdp-client as a user runs it: against a cdp-server started as a child on a free loopback port,
// under Xvfb with Mesa's software OpenGL (xvfb-run), as inspector and as hider, and in replay of
// the session log that server wrote; each writes a screenshot, which must have the window's size
// and show more than one colour. And the command line's errors, which name what was wrong.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using nlohmann::json;
using namespace std::chrono_literals;

constexpr const char* kToken = "xvfb-test-token";
constexpr int kWidth = 1280, kHeight = 720;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "cdp-client-xvfb-XXXXXX").string();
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

// A child process with its stdout and stderr in files.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const fs::path& out, const fs::path& err)
      : out_(out), err_(err) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const int rc = posix_spawnp(&pid_, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("cannot start " + argv[0]);
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  // The exit code, or -1 after killing a child that outran the timeout.
  int wait(std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(20ms);
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
    return -1;
  }
  void terminate() {
    if (pid_ > 0) kill(pid_, SIGTERM);
  }
  std::string out() const { return read_text(out_); }
  std::string err() const { return read_text(err_); }

 private:
  pid_t pid_ = -1;
  fs::path out_, err_;
};

struct HttpAnswer {
  int status = 0;
  std::string body;
};

HttpAnswer http_request(unsigned short port, http::verb verb, const std::string& target,
                        const std::string& body = "") {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.expires_after(10s);
  stream.connect(net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  http::request<http::string_body> req{verb, target, 11};
  req.set(http::field::host, "127.0.0.1");
  req.set(http::field::authorization, std::string("Bearer ") + kToken);
  if (!body.empty()) {
    req.set(http::field::content_type, "application/json");
    req.body() = body;
  }
  req.prepare_payload();
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(stream, buffer, res);
  beast::error_code ec;
  stream.socket().shutdown(net::ip::tcp::socket::shutdown_both, ec);
  return {static_cast<int>(res.result_int()), res.body()};
}

// The screenshot has the window's size and is a picture, not a blank: many colours.
void expect_picture(const fs::path& png) {
  ASSERT_TRUE(fs::exists(png)) << png;
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << png;
  EXPECT_EQ(image.cols, kWidth);
  EXPECT_EQ(image.rows, kHeight);
  std::set<std::uint32_t> colours;
  for (int r = 0; r < image.rows; r += 3) {
    for (int c = 0; c < image.cols; c += 3) {
      const auto& p = image.at<cv::Vec3b>(r, c);
      colours.insert(static_cast<std::uint32_t>(p[0]) << 16 |
                     static_cast<std::uint32_t>(p[1]) << 8 | p[2]);
    }
  }
  EXPECT_GT(colours.size(), 50u) << png << " is nearly one colour";
}

class ClientUnderXvfb : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    server_ = new Child({CDP_SERVER, "--port", "0", "--bind", "127.0.0.1", "--db",
                         (dir_->path() / "sessions.sqlite").string(), "--inspector-token", kToken,
                         "--log-level", "warn", "--resume-seconds", "5"},
                        dir_->path() / "server.out", dir_->path() / "server.err");
    const std::regex url(R"(http://127\.0\.0\.1:(\d+)/)");
    for (int i = 0; i < 1000 && port_ == 0; ++i) {
      std::smatch m;
      const std::string out = server_->out();
      if (std::regex_search(out, m, url))
        port_ = static_cast<unsigned short>(std::stoi(m[1]));
      else
        std::this_thread::sleep_for(20ms);
    }
  }
  static void TearDownTestSuite() {
    server_->terminate();
    const int rc = server_->wait(20s);
    EXPECT_EQ(rc, 0) << server_->err();
    delete server_;
    delete dir_;
  }
  void SetUp() override {
    if (std::string(XVFB_RUN).empty())
      GTEST_SKIP() << "xvfb-run is not installed (scripts/setup installs it)";
    ASSERT_NE(port_, 0) << "cdp-server did not print its port: " << server_->err();
  }

  static json make_room(const json& request) {
    const HttpAnswer a = http_request(port_, http::verb::post, "/api/rooms", request.dump());
    EXPECT_EQ(a.status, 201) << a.body;
    return json::parse(a.body);
  }
  // The room's summary once its game has ended (or after 30 s, whatever it says then).
  static json summary_at_end(const std::string& code) {
    json summary;
    for (int i = 0; i < 1500; ++i) {
      summary = room_summary(code);
      if (summary.value("status", "") == "ended") break;
      std::this_thread::sleep_for(20ms);
    }
    return summary;
  }
  // A lock-step game on small-dense-room with a simulated hider, played to its end: the room's
  // summary then (its session and its last step).
  static json simulated_game(const std::string& strategy, int seed, int step_limit) {
    const json room = make_room({{"map", "small-dense-room"},
                                 {"hider", "simulated"},
                                 {"strategy", strategy},
                                 {"step_period_ms", 0},
                                 {"seed", seed},
                                 {"step_limit", step_limit}});
    const json summary = summary_at_end(room.at("code"));
    EXPECT_EQ(summary.value("status", ""), "ended") << summary.dump();
    return summary;
  }
  static json room_summary(const std::string& code) {
    const json rooms = json::parse(http_request(port_, http::verb::get, "/api/rooms").body);
    for (const json& r : rooms)
      if (r.at("code") == code) return r;
    return json();
  }

  // The sanitizer build: keep Mesa's driver mapped until the leak check (tests/desktop/
  // CMakeLists.txt says why), by starting the client through `env` with it preloaded. A
  // preloaded library comes before ASan's runtime, which ASan accepts when told.
  static void add_gl_driver_to_keep(std::vector<std::string>& argv) {
    if (std::string(GL_DRIVER_TO_KEEP).empty()) return;
    const char* asan = std::getenv("ASAN_OPTIONS");
    argv.insert(argv.end(),
                {"env", std::string("LD_PRELOAD=") + GL_DRIVER_TO_KEEP,
                 std::string("ASAN_OPTIONS=") + (asan && *asan ? std::string(asan) + ":" : "") +
                     "verify_asan_link_order=0"});
  }

  // Runs cdp-client under xvfb-run; returns its exit code.
  static int run_client(std::vector<std::string> args, const std::string& name,
                        std::string* out = nullptr, std::string* err = nullptr) {
    std::vector<std::string> argv{
        XVFB_RUN, "-a", "-s",
        "-screen 0 " + std::to_string(kWidth) + "x" + std::to_string(kHeight) + "x24"};
    add_gl_driver_to_keep(argv);
    argv.insert(argv.end(), {CDP_CLIENT, "--width", std::to_string(kWidth), "--height",
                             std::to_string(kHeight)});
    argv.insert(argv.end(), args.begin(), args.end());
    Child client(argv, dir_->path() / (name + ".out"), dir_->path() / (name + ".err"));
    const int rc = client.wait(120s);
    if (out) *out = client.out();
    if (err) *err = client.err();
    if (rc != 0)
      ADD_FAILURE() << name << " exited with " << rc << ":\n" << client.out() << client.err();
    return rc;
  }

  static std::string url() { return "ws://127.0.0.1:" + std::to_string(port_) + "/ws"; }

  static TempDir* dir_;
  static Child* server_;
  static unsigned short port_;
};

TempDir* ClientUnderXvfb::dir_ = nullptr;
Child* ClientUnderXvfb::server_ = nullptr;
unsigned short ClientUnderXvfb::port_ = 0;

TEST_F(ClientUnderXvfb, InspectorScreenshot) {
  const json room = make_room({{"map", "small-dense-room"},
                               {"hider", "simulated"},
                               {"strategy", "behind-desk"},
                               {"step_period_ms", 100},
                               {"seed", 21}});
  const fs::path png = dir_->path() / "inspector.png";
  std::string out;
  ASSERT_EQ(run_client({"--connect", url(), "--role", "inspector", "--room", room.at("code"),
                        "--token", kToken, "--screenshot", png.string(), "--frames", "90"},
                       "inspector", &out),
            0);
  EXPECT_NE(out.find("wrote"), std::string::npos) << out;
  expect_picture(png);
  const json summary = room_summary(room.at("code"));
  EXPECT_GE(summary.value("step", 0), 1) << summary.dump();
}

TEST_F(ClientUnderXvfb, HiderScreenshotJoinsTheRoom) {
  const json room = make_room(
      {{"map", "small-dense-room"}, {"hider", "person"}, {"strategy", "behind-desk"}, {"seed", 4}});
  EXPECT_EQ(room_summary(room.at("code")).at("status"), "waiting");
  const fs::path png = dir_->path() / "hider.png";
  // Without --room: the newest room waiting for a person hider, which is this one.
  ASSERT_EQ(run_client({"--connect", url(), "--role", "hider", "--screenshot", png.string(),
                        "--frames", "30"},
                       "hider"),
            0);
  expect_picture(png);
  // The hider's hello started the session; its leaving made the room wait for it to rejoin.
  const json summary = room_summary(room.at("code"));
  EXPECT_NE(summary.at("status"), "waiting") << summary.dump();
  EXPECT_GE(summary.value("session", -1), 1) << summary.dump();
}

TEST_F(ClientUnderXvfb, ReplayOfTheServersLog) {
  const json summary = simulated_game("behind-cabinet", 9, 60);
  ASSERT_EQ(summary.value("status", ""), "ended");
  const int session = summary.at("session").get<int>();
  const int steps = summary.at("step").get<int>();
  const fs::path png = dir_->path() / "replay.png";
  std::string err;
  ASSERT_EQ(run_client({"--replay", (dir_->path() / "sessions.sqlite").string(), "--session",
                        std::to_string(session), "--step", std::to_string(steps / 2),
                        "--screenshot", png.string(), "--frames", "5"},
                       "replay", nullptr, &err),
            0);
  // The server's game replays exactly: the seed and the logged hider actions make the same game.
  EXPECT_EQ(err.find("diverged"), std::string::npos) << err;
  expect_picture(png);
}

// The screenshots a person should look at go to build/screenshots/, the others stay in the
// test's folder.
fs::path kept_screenshot(const std::string& name) {
  fs::create_directories(CDP_SCREENSHOTS_DIR);
  return fs::path(CDP_SCREENSHOTS_DIR) / name;
}

// The planner debugger in a replay: the latest decision's literal tree opened three levels down
// (stay, stay, stay is legal everywhere), and the what-if with Baseline 2 beside the room's.
TEST_F(ClientUnderXvfb, DebuggerOpensANodeThreeLevelsDownAndShowsBaseline2) {
  // A game in which the seeker saw the hider and planned: the first of a few seeds that has one
  // (the replay's screenshot line names the plan's step).
  std::vector<std::string> replay;
  std::string out;
  const fs::path tree_png = kept_screenshot("desktop-debugger-open.png");
  for (int seed : {9, 21, 3, 14, 27, 40}) {
    const json summary = simulated_game("behind-desk", seed, 60);
    ASSERT_EQ(summary.value("status", ""), "ended");
    replay = {"--replay",  (dir_->path() / "sessions.sqlite").string(),
              "--session", std::to_string(summary.at("session").get<int>()),
              "--step",    std::to_string(summary.at("step").get<int>())};
    std::vector<std::string> args = replay;
    args.insert(args.end(),
                {"--open", "stay,stay,stay", "--screenshot", tree_png.string(), "--frames", "8"});
    ASSERT_EQ(run_client(args, "debugger-open", &out), 0);
    if (out.find("the plan of step") != std::string::npos) break;
  }
  ASSERT_NE(out.find("the plan of step"), std::string::npos) << "no seed made a plan: " << out;
  EXPECT_NE(out.find("the deepest stay,stay,stay"), std::string::npos) << out;
  expect_picture(tree_png);
  const fs::path what_if_png = kept_screenshot("desktop-debugger-what-if.png");
  replay.insert(replay.end(),
                {"--what-if", "distance", "--screenshot", what_if_png.string(), "--frames", "8"});
  ASSERT_EQ(run_client(replay, "debugger-what-if", &out), 0);
  EXPECT_NE(out.find("what if: Baseline 2 would"), std::string::npos) << out;
  expect_picture(what_if_png);
}

// The session log's steps, as `cdp-server export --format jsonl` writes them.
std::vector<json> exported_steps(const fs::path& db, int session, const fs::path& dir) {
  Child exporter({CDP_SERVER, "export", "--db", db.string(), "--session", std::to_string(session),
                  "--format", "jsonl"},
                 dir / "export.out", dir / "export.err");
  EXPECT_EQ(exporter.wait(60s), 0) << exporter.err();
  std::vector<json> steps;
  std::istringstream lines(exporter.out());
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) steps.push_back(json::parse(line));
  return steps;
}

// The moments of a simulated hider's game worth a picture: the robot in view before the end, the
// hider settled on a cell for five steps or more (its hiding spot, as the client confirms), and
// a catch at the end.
struct Moments {
  int seen = -1, settled = -1, last = 0;
  bool caught = false;
};
Moments moments(const std::vector<json>& steps) {
  Moments m;
  int run = 0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const json& s = steps[i];
    const int step = s.at("step").get<int>();
    m.last = step;
    if (m.seen < 0 && s.at("hider_sees_seeker").get<bool>() && i + 1 < steps.size()) m.seen = step;
    const bool same = i > 0 && s.at("hider_row") == steps[i - 1].at("hider_row") &&
                      s.at("hider_col") == steps[i - 1].at("hider_col");
    run = same ? run + 1 : 0;
    if (m.settled < 0 && run == 4) m.settled = step - 4;
  }
  m.caught = !steps.empty() && steps.back().value("outcome", "") == "caught";
  return m;
}

// The hider's view at each moment a participant meets, in the shared style, from a logged game
// replayed as the hider saw it: the start, mid-game, the robot seen, the spot reached, caught.
TEST_F(ClientUnderXvfb, TheHidersViewAtEachMomentOfAGame) {
  const fs::path db = dir_->path() / "sessions.sqlite";
  int session = -1;
  Moments m;
  for (int seed : {5, 1, 4, 6, 2, 3}) {  // the first game with all of the moments
    const json summary = simulated_game("behind-desk", seed, 60);
    ASSERT_EQ(summary.value("status", ""), "ended");
    session = summary.at("session").get<int>();
    m = moments(exported_steps(db, session, dir_->path()));
    if (m.caught && m.seen > 0 && m.settled > 0) break;
  }
  ASSERT_TRUE(m.caught && m.seen > 0 && m.settled > 0) << "no seed gave every moment";
  const struct {
    const char* name;
    int step;
    const char* shows;
  } shots[] = {{"start", 0, "the seeker not in view"},
               {"mid", m.settled / 2, "status running"},  // on the way to the spot
               {"seen", m.seen, "the seeker in view"},
               {"spot", m.settled, "the hider at its hiding spot"},
               {"caught", m.last, "the game over: caught"}};
  for (const auto& shot : shots) {
    const fs::path png = kept_screenshot(std::string("desktop-hider-") + shot.name + ".png");
    std::string out;
    ASSERT_EQ(run_client({"--replay", db.string(), "--session", std::to_string(session), "--role",
                          "hider", "--step", std::to_string(shot.step), "--screenshot",
                          png.string(), "--frames", "5"},
                         std::string("hider-") + shot.name, &out),
              0);
    EXPECT_NE(out.find(shot.shows), std::string::npos) << shot.name << ": " << out;
    expect_picture(png);
  }
}

// The palette drives the client: a style file with one colour changed (the walls') gives
// another picture of the same moment, changed where the walls are.
TEST_F(ClientUnderXvfb, AnotherStyleFileChangesThePicture) {
  std::ifstream in(std::string(CDP_SOURCE_DIR) + "/assets/style.json");
  std::stringstream text;
  text << in.rdbuf();
  json style = json::parse(text.str());
  style["terrain"]["wall"]["colour"] = "#ff00ff";
  const fs::path other = dir_->path() / "magenta-walls.json";
  std::ofstream(other) << style.dump(1);
  const json summary = simulated_game("behind-desk", 9, 10);
  ASSERT_EQ(summary.value("status", ""), "ended");
  const std::vector<std::string> replay{
      "--replay",    (dir_->path() / "sessions.sqlite").string(),
      "--session",   std::to_string(summary.at("session").get<int>()),
      "--role",      "hider",
      "--frames",    "5",
      "--screenshot"};
  auto shot = [&](const std::string& name, const std::vector<std::string>& extra) {
    std::vector<std::string> args = extra;
    args.insert(args.end(), replay.begin(), replay.end());
    args.push_back((dir_->path() / name).string());
    EXPECT_EQ(run_client(args, name), 0);
    return cv::imread((dir_->path() / name).string(), cv::IMREAD_COLOR);
  };
  const cv::Mat built_in = shot("built-in.png", {});
  const cv::Mat magenta = shot("magenta.png", {"--style", other.string()});
  ASSERT_FALSE(built_in.empty());
  ASSERT_EQ(built_in.size(), magenta.size());
  // Pure magenta (BGR 255, 0, 255) shaded: where the style's walls are drawn.
  int changed = 0, magenta_like = 0;
  for (int r = 0; r < magenta.rows; ++r) {
    for (int c = 0; c < magenta.cols; ++c) {
      const auto a = built_in.at<cv::Vec3b>(r, c), b = magenta.at<cv::Vec3b>(r, c);
      if (a != b) ++changed;
      if (b[1] < 20 && b[0] > 60 && std::abs(int(b[0]) - int(b[2])) < 8) ++magenta_like;
    }
  }
  EXPECT_GT(changed, 2000) << "the wall colour changed almost nothing";
  EXPECT_GT(magenta_like, 2000) << "no magenta walls in the picture";
  // A style file that is not one is refused, naming the file and the field.
  std::ofstream(dir_->path() / "broken.json") << R"({"terrain": {}})";
  std::string err;
  Child broken({CDP_CLIENT, "--style", (dir_->path() / "broken.json").string(), "--replay", "x",
                "--session", "1"},
               dir_->path() / "broken.out", dir_->path() / "broken.err");
  EXPECT_EQ(broken.wait(20s), 2);
  EXPECT_NE(broken.err().find("broken.json: terrain: missing \"wall\""), std::string::npos)
      << broken.err();
}

TEST_F(ClientUnderXvfb, NoServerIsAnErrorInScreenshotMode) {
  // A port nobody listens on: the one the server had, after binding another socket to find one.
  net::io_context ioc;
  net::ip::tcp::acceptor a(ioc, net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), 0));
  const unsigned short closed = a.local_endpoint().port();
  a.close();
  std::vector<std::string> argv{XVFB_RUN, "-a"};
  add_gl_driver_to_keep(argv);
  argv.insert(argv.end(),
              {CDP_CLIENT, "--connect", "ws://127.0.0.1:" + std::to_string(closed) + "/ws",
               "--role", "inspector", "--room", "NOPE1", "--token", kToken, "--screenshot",
               (dir_->path() / "none.png").string(), "--frames", "20"});
  Child client(argv, dir_->path() / "none.out", dir_->path() / "none.err");
  EXPECT_EQ(client.wait(60s), 1);
  EXPECT_NE(client.err().find("no welcome"), std::string::npos) << client.err();
  EXPECT_NE(client.err().find("cannot connect"), std::string::npos) << client.err();
}

// The command line's errors come before any window: no Xvfb needed.
struct PlainRun {
  int code;
  std::string err;
};
PlainRun run_plain(const std::vector<std::string>& args) {
  TempDir d;
  std::vector<std::string> argv{CDP_CLIENT};
  argv.insert(argv.end(), args.begin(), args.end());
  Child c(argv, d.path() / "out", d.path() / "err");
  const int code = c.wait(60s);
  return {code, c.err() + c.out()};
}

TEST(ClientCommandLine, BadFlagsNameWhatIsWrong) {
  auto expect_error = [](const std::vector<std::string>& args,
                         const std::vector<std::string>& words) {
    const PlainRun r = run_plain(args);
    EXPECT_NE(r.code, 0) << args.front();
    for (const auto& w : words)
      EXPECT_NE(r.err.find(w), std::string::npos) << "missing \"" << w << "\" in: " << r.err;
  };
  expect_error({"--connect", "http://127.0.0.1:8080/ws", "--role", "hider"},
               {"--connect", "ws://", "http://127.0.0.1:8080/ws"});
  expect_error({"--connect", "ws://127.0.0.1:99999/ws", "--role", "hider"}, {"--connect", "99999"});
  expect_error({"--connect", "ws://127.0.0.1:8080/ws", "--role", "thief"}, {"--role", "thief"});
  expect_error({"--frobnicate"}, {"--frobnicate"});
  expect_error({"--replay", "x.sqlite", "--session", "1", "--open", "N,up"},
               {"--open", "\"up\" is not an action"});
  expect_error({"--replay", "x.sqlite", "--session", "1", "--what-if", "greedy"},
               {"--what-if", "greedy"});
  expect_error({}, {"--connect", "--replay"});
  expect_error({"--replay", "x.sqlite"}, {"--session"});
  expect_error({"--replay", "no-such-file.sqlite", "--session", "1"},
               {"no-such-file.sqlite", "does not exist"});
  expect_error({"--connect", "ws://127.0.0.1:8080/ws", "--role", "inspector"}, {"--token"});
  expect_error(
      {"--connect", "ws://127.0.0.1:8080/ws", "--role", "hider", "--screenshot", "shot.jpg"},
      {"--screenshot", ".png"});
  expect_error({"--connect", "ws://127.0.0.1:8080/ws", "--replay", "x.sqlite", "--session", "1"},
               {"--connect", "--replay"});
}

}  // namespace
