// cdp-server-load: runs N rooms with simulated hiders at a step period, plus M spectators, against
// a cdp-server started as a child process, and reports how promptly the steps were broadcast
// (the server's GET /api/stats: from each step's deadline to its broadcast, after the log's
// commit), the planner overruns, the messages the spectators got, and the server's CPU use.
//
//   cdp-server-load --rooms 100 --spectators 100 --period-ms 200 --steps 100
//
// One line of results per run, as a Markdown table row, for docs/performance.md.

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
namespace fs = std::filesystem;
using nlohmann::json;
using tcp = net::ip::tcp;

// The token the server is started with, which makes rooms.
constexpr const char* kOperatorToken = "load-operator-token";

// The server as a child process; its first line of output names the port.
class ServerProcess {
 public:
  ServerProcess(const fs::path& binary, const fs::path& db, int planners) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    const std::string db_arg = db.string();
    const std::string planners_arg = std::to_string(planners);
    std::vector<std::string> args = {
        binary.string(), "--port", "0", "--db", db_arg, "--log-level", "warn", "--planners",
        planners_arg, "--operator-token", kOperatorToken,
        // All the load's clients are on 127.0.0.1, one address.
        "--max-connections-per-address", "1000000", "--requests-per-address", "1000000000",
        "--max-rooms", "100000", "--max-connections", "1000000"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, binary.c_str(), &actions, nullptr, argv.data(), environ) != 0) {
      throw std::runtime_error("cannot start " + binary.string());
    }
    posix_spawn_file_actions_destroy(&actions);
    close(out[1]);
    FILE* f = fdopen(out[0], "r");
    char line[512];
    while (std::fgets(line, sizeof line, f)) {
      const std::string s(line);
      const auto at = s.find("127.0.0.1:");
      if (at != std::string::npos) {
        port_ = static_cast<unsigned short>(std::stoi(s.substr(at + 10)));
        break;
      }
    }
    if (port_ == 0) throw std::runtime_error("the server did not say its port");
    // The server's later log lines are read and dropped, so that a full pipe never blocks it.
    drain_ = std::thread([f] {
      char buf[4096];
      while (std::fgets(buf, sizeof buf, f)) {
      }
      std::fclose(f);
    });
  }
  ~ServerProcess() {
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    if (drain_.joinable()) drain_.join();
  }
  unsigned short port() const { return port_; }
  // The CPU time the server has used so far, in seconds.
  double cpu_seconds() const {
    std::ifstream in("/proc/" + std::to_string(pid_) + "/stat");
    std::string stat((std::istreambuf_iterator<char>(in)), {});
    std::istringstream fields(stat.substr(stat.rfind(')') + 2));
    std::string f;
    long utime = 0;
    long stime = 0;
    for (int i = 3; i <= 15 && fields >> f; ++i) {
      if (i == 14) utime = std::stol(f);
      if (i == 15) stime = std::stol(f);
    }
    return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
  }

 private:
  pid_t pid_ = 0;
  unsigned short port_ = 0;
  std::thread drain_;
};

json http_json(unsigned short port, http::verb verb, const std::string& target,
               const std::string& body = "") {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  http::request<http::string_body> req{verb, target, 11};
  req.set(http::field::host, "127.0.0.1");
  req.set(http::field::authorization, std::string("Bearer ") + kOperatorToken);
  req.keep_alive(false);
  req.body() = body;
  req.prepare_payload();
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(stream, buffer, res);
  return json::parse(res.body());
}

// One spectator: hello, then reads until `end`.
class Spectator : public std::enable_shared_from_this<Spectator> {
 public:
  Spectator(net::io_context& ioc, std::string room, std::atomic<long>& messages,
            std::atomic<int>& done)
      : ws_(net::make_strand(ioc)), room_(std::move(room)), messages_(messages), done_(done) {}

  void start(unsigned short port) {
    beast::get_lowest_layer(ws_).connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
    ws_.handshake("127.0.0.1:" + std::to_string(port), "/ws");
    ws_.write(net::buffer(
        json{{"type", "hello"}, {"version", 1}, {"role", "spectator"}, {"room", room_}}.dump()));
    read();
  }

 private:
  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        ++self->done_;
        return;
      }
      ++self->messages_;
      const bool end = beast::buffers_to_string(self->buffer_.data()).find("\"type\":\"end\"") !=
                       std::string::npos;
      self->buffer_.consume(self->buffer_.size());
      if (end) {
        ++self->done_;
        return;
      }
      self->read();
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  std::string room_;
  std::atomic<long>& messages_;
  std::atomic<int>& done_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cdp-server-load: N rooms with simulated hiders plus M spectators against a cdp-server"};
  int rooms = 10;
  int spectators = 10;
  int period_ms = 200;
  int steps = 100;
  int planners = 2;
  std::string map = "small-dense-room";
  std::string method = "cdp";
  std::string server = (fs::read_symlink("/proc/self/exe").parent_path() / "cdp-server").string();
  app.add_option("--rooms", rooms, "Rooms, each with a simulated hider")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--spectators", spectators, "Spectators, spread over the rooms")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  app.add_option("--period-ms", period_ms, "Step period")
      ->check(CLI::Range(1, 60000))
      ->capture_default_str();
  app.add_option("--steps", steps, "Step limit of each game")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--planners", planners, "The server's planning threads")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--map", map, "The map of every room")->capture_default_str();
  app.add_option("--method", method, "The seeker: cdp, distance, random")->capture_default_str();
  app.add_option("--server", server, "The cdp-server binary")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    const fs::path dir = fs::temp_directory_path() / ("cdp-load-" + std::to_string(getpid()));
    fs::create_directories(dir);
    ServerProcess proc(server, dir / "sessions.sqlite", planners);
    const unsigned short port = proc.port();
    const json maps = http_json(port, http::verb::get, "/api/maps");
    int strategies = 1;
    for (const auto& m : maps) {
      if (m.at("name") == map) strategies = static_cast<int>(m.at("strategies").size());
    }

    const double cpu0 = proc.cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::string> codes;
    for (int i = 0; i < rooms; ++i) {
      const json r = http_json(port, http::verb::post, "/api/rooms",
                               json{{"map", map},
                                    {"method", method},
                                    {"hider", "simulated"},
                                    {"strategy", std::to_string(i % strategies)},
                                    {"step_period_ms", period_ms},
                                    {"step_limit", steps},
                                    {"seed", 1000 + i}}
                                   .dump());
      codes.push_back(r.at("code"));
    }
    net::io_context ioc;
    std::atomic<long> messages{0};
    std::atomic<int> done{0};
    for (int i = 0; i < spectators; ++i) {
      std::make_shared<Spectator>(ioc, codes[static_cast<std::size_t>(i) % codes.size()], messages,
                                  done)
          ->start(port);
    }
    std::thread client([&] { ioc.run(); });
    // Wait for every room to end.
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      const json r = http_json(port, http::verb::get, "/api/rooms");
      int ended = 0;
      for (const auto& room : r) ended += room.at("status") == "ended";
      if (ended == rooms) break;
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = proc.cpu_seconds() - cpu0;
    const json stats = http_json(port, http::verb::get, "/api/stats").at("timed_steps");
    client.join();
    std::printf(
        "| rooms | spectators | period | steps broadcast | p50 | p90 | p99 | max | overruns | "
        "server CPU |\n");
    std::printf("| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
    std::printf(
        "| %d | %d | %d ms | %lld | %.2f ms | %.2f ms | %.2f ms | %.2f ms | %lld | %.0f%% of one "
        "core |\n",
        rooms, spectators, period_ms, stats.at("steps").get<long long>(),
        stats.at("p50_ms").get<double>(), stats.at("p90_ms").get<double>(),
        stats.at("p99_ms").get<double>(), stats.at("max_ms").get<double>(),
        stats.at("overruns").get<long long>(), 100.0 * cpu / wall);
    std::printf("(%ld messages to the spectators; %.1f s)\n", messages.load(), wall);
    fs::remove_all(dir);
  } catch (const std::exception& e) {
    std::cerr << "cdp-server-load: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
