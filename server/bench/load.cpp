// cdp-server-load: runs N rooms with simulated hiders at a step period, plus M spectators, against
// a cdp-server started as a child process, and reports how promptly the steps were broadcast
// (the server's GET /api/stats: from each step's time on its room's schedule to its broadcast,
// after the log's commit), the steps late by more than a tenth of the period, the planner
// overruns, how much longer than scheduled the games took as their spectators saw them, the
// log's steps per commit, and the CPU of the server and of this generator.
//
//   cdp-server-load --rooms 1000 --spectators 1000 --period-ms 200 --steps 100
//   cdp-server-load --rooms 1000 --spectators 1000 --kill-after 12   # kill -9, then check the log
//
// The rooms are made by several threads at once, each room's spectators connect as soon as it is
// made, and the end is read from the server's counts (GET /api/stats), not from its room list.
//
// One line of results per run, as a Markdown table row, for docs/performance.md.

#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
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
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cdp/session/session_log.hpp"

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
  ServerProcess(const fs::path& binary, const fs::path& db, int planners, int threads) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    const std::string db_arg = db.string();
    const std::string planners_arg = std::to_string(planners);
    const std::string threads_arg = std::to_string(threads);
    std::vector<std::string> args = {
        binary.string(), "--port", "0", "--db", db_arg, "--log-level", "warn", "--planners",
        planners_arg, "--threads", threads_arg, "--operator-token", kOperatorToken,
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
  ~ServerProcess() { stop(SIGTERM); }
  // Stops the server with the signal (SIGKILL: as a crash would) and waits for it.
  void stop(int signal) {
    if (pid_ > 0) {
      kill(pid_, signal);
      int status = 0;
      waitpid(pid_, &status, 0);
      pid_ = 0;
    }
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

// What the spectators saw, per room: the highest step shown, when the first and the last state
// came, and the end's step. Shared by all spectators (one client thread).
struct Seen {
  int joined_step = -1;  // the state it was sent when it joined
  int first_step = -1;   // the first step after that, at `first`: sent as it was played
  int highest_step = -1;
  std::chrono::steady_clock::time_point first{};
  std::chrono::steady_clock::time_point ended{};
  int end_step = -1;
};

// One spectator: hello, then reads until `end` (or until the server is gone).
class Spectator : public std::enable_shared_from_this<Spectator> {
 public:
  // What it sees goes to `seen`, or is kept to itself when that is null.
  Spectator(net::io_context& ioc, std::string room, Seen* seen, std::atomic<long>& messages,
            std::atomic<int>& done)
      : ws_(net::make_strand(ioc)),
        room_(std::move(room)),
        seen_(seen ? *seen : own_),
        messages_(messages),
        done_(done) {}

  // Blocking connect and hello, then reads on the client's io_context.
  void start(unsigned short port) {
    beast::get_lowest_layer(ws_).connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
    ws_.handshake("127.0.0.1:" + std::to_string(port), "/ws");
    ws_.write(net::buffer(
        json{{"type", "hello"}, {"version", 1}, {"role", "spectator"}, {"room", room_}}.dump()));
    net::post(ws_.get_executor(), [self = shared_from_this()] { self->read(); });
  }

 private:
  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        ++self->done_;
        return;
      }
      ++self->messages_;
      const bool end = self->take(beast::buffers_to_string(self->buffer_.data()));
      self->buffer_.consume(self->buffer_.size());
      if (end) {
        ++self->done_;
        return;
      }
      self->read();
    });
  }

  // True at the end.
  bool take(const std::string& text) {
    const json m = json::parse(text, nullptr, false);
    if (m.is_discarded() || !m.is_object()) return false;
    const auto now = std::chrono::steady_clock::now();
    const std::string type = m.value("type", "");
    if (type == "state") {
      const int step = m.value("step", -1);
      if (seen_.joined_step < 0) {
        seen_.joined_step = step;
      } else if (seen_.first_step < 0 && step > seen_.joined_step) {
        seen_.first_step = step;
        seen_.first = now;
      }
      seen_.highest_step = std::max(seen_.highest_step, step);
    } else if (type == "end") {
      seen_.ended = now;
      seen_.end_step = m.value("step", -1);
      return true;
    }
    return false;
  }

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  std::string room_;
  Seen own_;
  Seen& seen_;
  std::atomic<long>& messages_;
  std::atomic<int>& done_;
};

// This process's CPU time so far, in seconds.
double own_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) / 1e6;
  };
  return seconds(u.ru_utime) + seconds(u.ru_stime);
}

// The rooms, made concurrently by `makers` threads; each room's spectators connect as soon as it
// is made, so that they see its first state.
struct Rooms {
  std::vector<std::string> codes;
  std::vector<Seen> seen;  // one per room, for its first spectator
};

struct Options {
  int rooms = 10;
  int spectators = 10;
  int period_ms = 200;
  int steps = 100;
  int planners = 2;
  int threads = 1;  // the server's default
  int makers = 8;
  double kill_after = 0;  // seconds; 0: let every game end
  std::string map = "small-dense-room";
  std::string method = "cdp";
  std::string server;
  std::string log_dir;
};

void make_rooms(const Options& o, unsigned short port, int strategies, net::io_context& ioc,
                Rooms& rooms, std::atomic<long>& messages, std::atomic<int>& done) {
  rooms.codes.resize(static_cast<std::size_t>(o.rooms));
  rooms.seen.resize(static_cast<std::size_t>(o.rooms));
  std::vector<std::thread> makers;
  std::atomic<int> next{0};
  std::mutex error_mutex;
  std::string error;
  for (int t = 0; t < o.makers; ++t) {
    makers.emplace_back([&] {
      for (int i = next++; i < o.rooms; i = next++) {
        try {
          const json r = http_json(port, http::verb::post, "/api/rooms",
                                   json{{"map", o.map},
                                        {"method", o.method},
                                        {"hider", "simulated"},
                                        {"strategy", std::to_string(i % strategies)},
                                        {"step_period_ms", o.period_ms},
                                        {"step_limit", o.steps},
                                        {"seed", 1000 + i}}
                                       .dump());
          const auto at = static_cast<std::size_t>(i);
          rooms.codes[at] = r.at("code");
          // Spectators k, k + rooms, ... watch room k; the first of them keeps what it saw.
          for (int k = i; k < o.spectators; k += o.rooms) {
            std::make_shared<Spectator>(ioc, rooms.codes[at], k == i ? &rooms.seen[at] : nullptr,
                                        messages, done)
                ->start(port);
          }
        } catch (const std::exception& e) {
          std::lock_guard lock(error_mutex);
          error = "room " + std::to_string(i) + ": " + e.what();
        }
      }
    });
  }
  for (auto& t : makers) t.join();
  if (!error.empty()) throw std::runtime_error(error);
}

// Waits until every room has ended, from the server's counts (GET /api/stats, which counts the
// rooms without listing them, but sorts its latency samples: asked every 2 s).
void wait_for_the_games(unsigned short port, int rooms) {
  for (;;) {
    std::this_thread::sleep_for(std::chrono::seconds(2));
    const json counts = http_json(port, http::verb::get, "/api/stats").at("rooms");
    if (counts.value("ended", 0) >= rooms) return;
  }
}

// How much longer than its schedule each game took, as its spectator saw it: from the first step
// it was sent as it was played (a spectator that joins is sent the latest state at once, which
// does not count) to the end, against a period per step. {median, largest} in ms.
std::pair<double, double> stretch_ms(const Rooms& rooms, int period_ms) {
  std::vector<double> over;
  for (const Seen& s : rooms.seen) {
    if (s.end_step < 0 || s.first_step < 0 || s.end_step <= s.first_step) continue;
    const double took = std::chrono::duration<double, std::milli>(s.ended - s.first).count();
    over.push_back(took - static_cast<double>(s.end_step - s.first_step) * period_ms);
  }
  if (over.empty()) return {0, 0};
  std::sort(over.begin(), over.end());
  return {over[over.size() / 2], over.back()};
}

// After a kill -9: every step a spectator was shown is in the log. Prints what it found; false
// when a shown step is missing.
bool check_the_log_after_a_kill(const fs::path& db, const Rooms& rooms) {
  cdp::session::SessionLog log(db);
  std::map<std::string, std::int64_t> session_of;
  for (const auto& s : log.sessions()) session_of[s.info.room] = s.id;
  long shown = 0;
  long logged = 0;
  int watched = 0;
  std::vector<std::string> missing;
  for (std::size_t i = 0; i < rooms.codes.size(); ++i) {
    const int seen = rooms.seen[i].highest_step;
    const auto it = session_of.find(rooms.codes[i]);
    int in_log = -1;
    if (it != session_of.end()) {
      const auto steps = log.steps(it->second);  // read once
      in_log = steps.empty() ? 0 : steps.back().step;
    }
    if (seen >= 0) {
      ++watched;
      shown += seen;
    }
    logged += std::max(0, in_log);
    if (seen > in_log) {
      missing.push_back(rooms.codes[i] + " (shown step " + std::to_string(seen) + ", logged " +
                        std::to_string(in_log) + ")");
    }
  }
  std::printf(
      "kill -9: %d rooms watched, %ld steps shown to their spectators, %ld steps in the log",
      watched, shown, logged);
  if (missing.empty()) {
    std::printf("; every step shown is in the log\n");
    return true;
  }
  std::printf("; %zu rooms showed steps the log lacks, e.g. %s\n", missing.size(),
              missing.front().c_str());
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cdp-server-load: N rooms with simulated hiders plus M spectators against a cdp-server"};
  Options o;
  o.server = (fs::read_symlink("/proc/self/exe").parent_path() / "cdp-server").string();
  app.add_option("--rooms", o.rooms, "Rooms, each with a simulated hider")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--spectators", o.spectators, "Spectators, spread over the rooms")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  app.add_option("--period-ms", o.period_ms, "Step period")
      ->check(CLI::Range(1, 60000))
      ->capture_default_str();
  app.add_option("--steps", o.steps, "Step limit of each game")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--planners", o.planners, "The server's planning threads")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--threads", o.threads, "The server's network threads")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--makers", o.makers, "Threads making the rooms at once")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--map", o.map, "The map of every room")->capture_default_str();
  app.add_option("--method", o.method, "The seeker: cdp, distance, random")->capture_default_str();
  app.add_option("--server", o.server, "The cdp-server binary")->capture_default_str();
  app.add_option("--log-dir", o.log_dir,
                 "Folder for the session log (default: the temporary folder); a disk or a tmpfs")
      ->check(CLI::ExistingDirectory);
  app.add_option("--kill-after", o.kill_after,
                 "Kill the server with SIGKILL this many seconds after the start, then check that "
                 "every step the spectators were shown is in the log")
      ->check(CLI::Range(0.0, 3600.0));
  CLI11_PARSE(app, argc, argv);

  try {
    const fs::path base = o.log_dir.empty() ? fs::temp_directory_path() : fs::path(o.log_dir);
    const fs::path dir = base / ("cdp-load-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path db = dir / "sessions.sqlite";
    ServerProcess proc(o.server, db, o.planners, o.threads);
    const unsigned short port = proc.port();
    int strategies = 1;
    for (const auto& m : http_json(port, http::verb::get, "/api/maps")) {
      if (m.at("name") == o.map) strategies = static_cast<int>(m.at("strategies").size());
    }

    const double cpu0 = proc.cpu_seconds();
    const double own0 = own_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    net::io_context ioc;
    auto work = net::make_work_guard(ioc);
    std::thread client([&] { ioc.run(); });
    std::atomic<long> messages{0};
    std::atomic<int> done{0};
    Rooms rooms;
    make_rooms(o, port, strategies, ioc, rooms, messages, done);
    const double made_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    json stats;
    if (o.kill_after > 0) {
      std::this_thread::sleep_until(t0 + std::chrono::duration<double>(o.kill_after));
      proc.stop(SIGKILL);
    } else if (o.spectators >= o.rooms) {
      // Every room is watched: its spectator's end says it is over.
      while (done.load() < o.spectators)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      stats = http_json(port, http::verb::get, "/api/stats");
    } else {
      wait_for_the_games(port, o.rooms);
      stats = http_json(port, http::verb::get, "/api/stats");
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = o.kill_after > 0 ? 0 : proc.cpu_seconds() - cpu0;
    const double own = own_cpu_seconds() - own0;
    // Every spectator has its end (or lost its server).
    for (int waited = 0; done.load() < o.spectators && waited < 300; ++waited)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    work.reset();
    ioc.stop();
    client.join();
    if (o.kill_after > 0) {
      const bool whole = check_the_log_after_a_kill(db, rooms);
      std::printf("(%d rooms made in %.1f s; killed at %.1f s)\n", o.rooms, made_s, wall);
      fs::remove_all(dir);
      return whole ? 0 : 1;
    }
    const json& t = stats.at("timed_steps");
    const json& log = stats.at("log");
    const auto [stretch_median, stretch_max] = stretch_ms(rooms, o.period_ms);
    std::printf(
        "| rooms | spectators | period | steps | p50 | p99 | max | late > 10%% | overruns | game "
        "stretch (median, max) | steps per commit | server CPU | load CPU |\n");
    std::printf(
        "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | "
        "---: "
        "|\n");
    std::printf(
        "| %d | %d | %d ms | %lld | %.2f ms | %.2f ms | %.2f ms | %lld | %lld | %.0f ms, %.0f ms | "
        "%.1f | %.0f%% | %.0f%% |\n",
        o.rooms, o.spectators, o.period_ms, t.at("steps").get<long long>(),
        t.at("p50_ms").get<double>(), t.at("p99_ms").get<double>(), t.at("max_ms").get<double>(),
        t.at("late").get<long long>(), t.at("overruns").get<long long>(), stretch_median,
        stretch_max, log.at("writes_per_commit").get<double>(), 100.0 * cpu / wall,
        100.0 * own / wall);
    std::printf(
        "(%ld messages to the spectators; %d rooms made in %.1f s; %.1f s in all; %lld commits, "
        "the largest of %lld writes, median %.2f ms)\n",
        messages.load(), o.rooms, made_s, wall, log.at("commits").get<long long>(),
        log.at("max_batch").get<long long>(), log.at("commit_p50_ms").get<double>());
    std::printf("GET /api/stats: %s\n", stats.dump().c_str());
    fs::remove_all(dir);
  } catch (const std::exception& e) {
    std::cerr << "cdp-server-load: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
