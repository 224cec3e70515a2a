// The listener on its own, over a server state without a Server around it: it binds the port
// asked for (or one the system picks), hands every connection to an HTTP session of its own so
// that an idle client holds up no other, names the address when it cannot bind, and accepts
// nothing more once stopped. At the connection cap (through a whole server) it answers 503
// "server_busy" and takes connections again once one closes; out of file descriptors it backs
// off, logs a bounded number of lines with the count of failures, and serves again once some
// are free.

#include "listener.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "sanitizers.hpp"
#include "server_state.hpp"
#include "test_server.hpp"

namespace cdp::server::test {
namespace {

using tcp = net::ip::tcp;

// A server state over one shipped map and a fresh session log.
struct StateInDir {
  explicit StateInDir(Limits limits = {}) {
    fs::create_directories(dir.path() / "maps");
    fs::copy_file(fs::path(CDP_MAPS_DIR) / "small-dense-room.yaml",
                  dir.path() / "maps" / "small-dense-room.yaml");
    ServerConfig config;
    config.maps_dir = dir.path() / "maps";
    config.db = dir.path() / "sessions.sqlite";
    config.inspector_token = kToken;
    config.planner_threads = 1;
    config.limits = limits;
    state = std::make_shared<ServerState>(ioc, std::move(config));
  }
  TempDir dir;
  net::io_context ioc;
  std::shared_ptr<ServerState> state;
};

tcp::endpoint loopback(unsigned short port) { return {net::ip::make_address("127.0.0.1"), port}; }

// The message of the system_error a listener on `endpoint` throws, or "" when none is thrown.
std::string bind_error(StateInDir& s, const tcp::endpoint& endpoint,
                       boost::system::error_code& code) {
  try {
    Listener listener(s.ioc, endpoint, s.state);
  } catch (const boost::system::system_error& e) {
    code = e.code();
    return e.what();
  }
  return "";
}

TEST(Listener, AnIdleConnectionHoldsUpNoOther) {
  StateInDir s;
  const auto listener = std::make_shared<Listener>(s.ioc, loopback(0), s.state);
  const unsigned short port = listener->port();
  ASSERT_NE(port, 0);  // port 0 asks the system for one, and the listener says which
  listener->run();
  std::thread io([&] { s.ioc.run(); });

  // A client that connects and says nothing yet ...
  net::io_context client;
  beast::tcp_stream idle(client);
  idle.connect(loopback(port));
  // ... while others are answered on connections of their own.
  for (int i = 0; i < 3; ++i) {
    const HttpResult r = http_request(port, http::verb::get, "/healthz");
    EXPECT_EQ(r.status, 200);
  }
  // And the idle one is served too once it asks.
  http::request<http::empty_body> req{http::verb::get, "/api/maps", 11};
  req.set(http::field::host, "127.0.0.1");
  http::write(idle, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(idle, buffer, res);
  EXPECT_EQ(res.result_int(), 200u);
  EXPECT_EQ(json::parse(res.body()).at(0).at("name"), "small-dense-room");

  listener->stop();
  s.ioc.stop();
  io.join();
}

TEST(Listener, APortInUseIsAnErrorNamingTheAddress) {
  StateInDir s;
  const Listener first(s.ioc, loopback(0), s.state);
  boost::system::error_code code;
  const std::string message = bind_error(s, loopback(first.port()), code);
  EXPECT_EQ(code, boost::system::errc::address_in_use) << message;
  EXPECT_NE(message.find("cannot bind to 127.0.0.1:" + std::to_string(first.port())),
            std::string::npos)
      << message;
}

TEST(Listener, AnAddressNotOfThisMachineIsAnErrorNamingIt) {
  StateInDir s;
  boost::system::error_code code;
  // 192.0.2.1 is TEST-NET-1 (RFC 5737): never an address of this machine.
  const std::string message = bind_error(s, {net::ip::make_address("192.0.2.1"), 0}, code);
  EXPECT_EQ(code, boost::system::errc::address_not_available) << message;
  EXPECT_NE(message.find("cannot bind to 192.0.2.1:0"), std::string::npos) << message;
}

TEST(Listener, OnceStoppedItAcceptsNothingAndLeavesNoWork) {
  StateInDir s;
  const auto listener = std::make_shared<Listener>(s.ioc, loopback(0), s.state);
  const unsigned short port = listener->port();
  listener->run();
  listener->stop();
  // The io_context runs out of work: the accept was cancelled and not posted again.
  s.ioc.run();
  EXPECT_TRUE(s.ioc.stopped());
  net::io_context client;
  tcp::socket socket(client);
  boost::system::error_code ec;
  socket.connect(loopback(port), ec);
  EXPECT_EQ(ec, boost::asio::error::connection_refused) << ec.message();
}

// A client connection that asks nothing.
tcp::socket connect_idle(net::io_context& ioc, unsigned short port) {
  tcp::socket socket(ioc);
  socket.connect(loopback(port));
  return socket;
}

// GET /healthz on a fresh connection until it is answered 200 or `timeout` has passed; the last
// status (0: the connection failed).
int healthz_within(unsigned short port, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    try {
      status = http_request(port, http::verb::get, "/healthz").status;
    } catch (const std::exception&) {
      status = 0;
    }
    if (status == 200) break;
    std::this_thread::sleep_for(10ms);
  }
  return status;
}

// ---- accept errors --------------------------------------------------------------------------

TEST(LogThrottle, TheFirstEventIsLoggedThenOneLinePerIntervalWithTheCount) {
  LogThrottle throttle(5000ms);
  const auto t0 = LogThrottle::Clock::now();
  const auto first = throttle.event(t0);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->count, 1u);
  EXPECT_EQ(first->since_last, LogThrottle::Clock::duration::zero());
  EXPECT_FALSE(throttle.event(t0 + 1ms));
  EXPECT_FALSE(throttle.event(t0 + 4999ms));
  const auto second = throttle.event(t0 + 5000ms);
  ASSERT_TRUE(second);
  EXPECT_EQ(second->count, 3u);  // the two held back, and this one
  EXPECT_EQ(second->since_last, 5000ms);
  EXPECT_FALSE(throttle.event(t0 + 6000ms));
  const auto third = throttle.event(t0 + 60000ms);
  ASSERT_TRUE(third);
  EXPECT_EQ(third->count, 2u);
  EXPECT_EQ(third->since_last, 55000ms);
}

// The log lines written while it lives: spdlog's default logger is swapped for one that keeps
// them, and put back at the end.
class CapturedLog {
 public:
  CapturedLog() : previous_(spdlog::default_logger()) {
    auto logger = std::make_shared<spdlog::logger>("captured", sink_);
    logger->set_level(spdlog::level::info);
    spdlog::set_default_logger(std::move(logger));
  }
  ~CapturedLog() { spdlog::set_default_logger(previous_); }
  CapturedLog(const CapturedLog&) = delete;
  CapturedLog& operator=(const CapturedLog&) = delete;

  // The lines that start with `prefix`.
  std::vector<std::string> lines(const std::string& prefix) const {
    std::vector<std::string> out;
    for (auto& line : sink_->lines()) {
      if (line.rfind(prefix, 0) == 0) out.push_back(std::move(line));
    }
    return out;
  }

 private:
  class Sink : public spdlog::sinks::base_sink<std::mutex> {
   public:
    std::vector<std::string> lines() {
      std::lock_guard lock(mutex_);
      return lines_;
    }

   protected:
    void sink_it_(const spdlog::details::log_msg& msg) override {
      lines_.emplace_back(msg.payload.data(), msg.payload.size());
    }
    void flush_() override {}

   private:
    std::vector<std::string> lines_;
  };
  std::shared_ptr<Sink> sink_ = std::make_shared<Sink>();
  std::shared_ptr<spdlog::logger> previous_;
};

// Only `spare` more file descriptors to be had while it lives: the soft limit on open files is
// lowered to just over the highest one open, and the holes below it are filled (a process may
// have inherited a descriptor numbered far above the ones it uses). All put back at the end.
class ScarceDescriptors {
 public:
  explicit ScarceDescriptors(int spare) {
    if (getrlimit(RLIMIT_NOFILE, &saved_) != 0) throw std::runtime_error("getrlimit failed");
    int highest = 2;
    for (const auto& entry : fs::directory_iterator("/proc/self/fd"))
      highest = std::max(highest, std::stoi(entry.path().filename().string()));
    rlimit lowered = saved_;
    lowered.rlim_cur = static_cast<rlim_t>(highest + 1 + spare);
    if (setrlimit(RLIMIT_NOFILE, &lowered) != 0) throw std::runtime_error("setrlimit failed");
    for (;;) {
      const int fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
      if (fd < 0) break;
      fillers_.push_back(fd);
    }
    for (int i = 0; i < spare && !fillers_.empty(); ++i) {
      ::close(fillers_.back());
      fillers_.pop_back();
    }
  }
  ~ScarceDescriptors() {
    for (const int fd : fillers_) ::close(fd);
    setrlimit(RLIMIT_NOFILE, &saved_);
  }
  ScarceDescriptors(const ScarceDescriptors&) = delete;
  ScarceDescriptors& operator=(const ScarceDescriptors&) = delete;

 private:
  rlimit saved_{};
  std::vector<int> fillers_;
};

// Runs an io_context on a thread of its own while it lives.
class IoThread {
 public:
  explicit IoThread(net::io_context& ioc) : ioc_(ioc), thread_([&ioc] { ioc.run(); }) {}
  ~IoThread() {
    ioc_.stop();
    thread_.join();
  }
  IoThread(const IoThread&) = delete;
  IoThread& operator=(const IoThread&) = delete;

 private:
  net::io_context& ioc_;
  std::thread thread_;
};

// The count in an accept error line: 1 for "accept: E; backing off ...", N for
// "accept: E (N times in the last S s); backing off ...".
std::size_t failures_in(const std::string& line) {
  const auto open = line.find(" (");
  const auto times = line.find(" times in the last ");
  if (open == std::string::npos || times == std::string::npos) return 1;
  return std::stoul(line.substr(open + 2, times - open - 2));
}

template <typename Predicate>
bool within(std::chrono::milliseconds timeout, Predicate done) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

TEST(Listener, OutOfDescriptorsItBacksOffLogsLittleAndServesOnceSomeAreFree) {
#if defined(CDP_UNDER_SANITIZERS)
  // The sanitizers' runtime opens a pipe of its own to check that memory is readable (UBSan's
  // vptr check, on every virtual call it has not seen): with no descriptor left, as this test
  // arranges, it reports the server's first log line as a call on an invalid object. The build
  // with the sanitizers (always ASan and UBSan together here) cannot run it.
  GTEST_SKIP() << "needs file descriptors that the sanitizers' runtime would also need";
#endif
  Limits limits;
  limits.accept_log_interval = 500ms;  // the defaults' 10 ms to 1 s back-off
  StateInDir s(limits);
  CapturedLog log;
  const auto listener = std::make_shared<Listener>(s.ioc, loopback(0), s.state);
  const unsigned short port = listener->port();

  // Connections left waiting in the backlog while the listener does not accept yet ...
  net::io_context client;
  std::vector<tcp::socket> waiting;
  for (int i = 0; i < 32; ++i) waiting.push_back(connect_idle(client, port));
  // ... and room for a few more descriptors only: it accepts some, then every accept fails
  // with EMFILE while the others still wait.
  std::optional<ScarceDescriptors> scarce(std::in_place, 4);
  const auto start = std::chrono::steady_clock::now();
  listener->run();
  IoThread io(s.ioc);

  // Bounded waits only: the second line of errors comes with its count, and the listener keeps
  // trying (the count) without logging every failure (the lines).
  const bool counted = within(10s, [&] {
    const auto lines = log.lines("accept: ");
    return lines.size() >= 2 && lines[1].find(" times in the last ") != std::string::npos;
  });
  const auto held = log.lines("accept: ");
  const double held_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(counted) << "no line with a count of failures; lines: "
                       << ::testing::PrintToString(held);
  ASSERT_FALSE(held.empty());
  EXPECT_EQ(held.front(), std::string("accept: ") + std::strerror(EMFILE) + "; backing off 10 ms");
  // One line per interval at most, and the first at once.
  EXPECT_LE(held.size(), static_cast<std::size_t>(held_s / 0.5) + 1)
      << ::testing::PrintToString(held);
  // The back-off: 10, 20, ... 640 ms, then 1 s each, so a stretch of T seconds holds at most
  // 1 + 7 + T failed accepts. Without it this is the number of accepts a core manages.
  std::size_t failures = 0;
  for (const auto& line : held) failures += failures_in(line);
  EXPECT_GE(failures, 2u);
  EXPECT_LE(failures, 8 + static_cast<std::size_t>(held_s) + 1) << ::testing::PrintToString(held);

  // The clients close: the sessions the listener made end, their descriptors are free again,
  // and the server answers, the limit still as low.
  waiting.clear();
  EXPECT_EQ(healthz_within(port, 10s), 200);
  EXPECT_TRUE(within(5s, [&] { return !log.lines("accept: accepting again after ").empty(); }))
      << ::testing::PrintToString(log.lines("accept: "));
  scarce.reset();
  listener->stop();
}

// ---- the connection cap ---------------------------------------------------------------------

Limits capped(std::size_t max_connections) {
  Limits limits = TestServer::fast_limits();
  limits.max_connections = max_connections;
  return limits;
}

TEST(Listener, AtTheCapANewConnectionIsAnswered503AndOneClosingMakesRoom) {
  TestServer server(capped(2));
  net::io_context client;
  tcp::socket a = connect_idle(client, server.port());
  tcp::socket b = connect_idle(client, server.port());

  // The third is answered at once, before it asks anything, and closed.
  beast::tcp_stream third(client);
  third.connect(loopback(server.port()));
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(third, buffer, res);
  EXPECT_EQ(res.result(), http::status::service_unavailable);
  EXPECT_EQ(res[http::field::content_type], "application/json");
  EXPECT_EQ(res[http::field::retry_after], "1");
  EXPECT_FALSE(res.keep_alive());
  const json body = json::parse(res.body(), nullptr, false);
  EXPECT_EQ(body.value("type", ""), "error") << res.body();
  EXPECT_EQ(body.value("code", ""), "server_busy") << res.body();
  EXPECT_NE(body.value("message", "").find("2 connections"), std::string::npos) << res.body();
  beast::error_code ec;
  http::read(third, buffer, res, ec);
  EXPECT_EQ(ec, http::error::end_of_stream) << ec.message();
  // A client that sends its request first gets the same answer, not a reset.
  EXPECT_EQ(http_request(server.port(), http::verb::get, "/healthz").status, 503);
  EXPECT_EQ(server.server().state().open_connections(), 2u);  // the refused ones count nothing

  // One closes: a new connection is served, and so is the idle one still open.
  a.close();
  EXPECT_EQ(healthz_within(server.port(), 10s), 200);
  http::request<http::empty_body> req{http::verb::get, "/healthz", 11};
  req.set(http::field::host, "127.0.0.1");
  http::write(b, req);
  http::response<http::string_body> res_b;
  http::read(b, buffer, res_b);
  EXPECT_EQ(res_b.result_int(), 200u);
}

TEST(Listener, AWebSocketKeepsItsConnectionsPlaceUntilItCloses) {
  TestServer server(capped(2));
  auto ws = std::make_unique<WsClient>(server.port());
  net::io_context client;
  tcp::socket idle = connect_idle(client, server.port());
  // The upgrade handed the HTTP session's place on to the WebSocket: the cap is reached.
  EXPECT_EQ(http_request(server.port(), http::verb::get, "/healthz").status, 503);
  ws.reset();
  EXPECT_EQ(healthz_within(server.port(), 10s), 200);
}

}  // namespace
}  // namespace cdp::server::test
