#pragma once
// The server tests' tools: a cdp-server started in-process on an ephemeral loopback port with a
// temporary database and web root, and small blocking Beast clients for HTTP and the WebSocket.

#include <gtest/gtest.h>

#include <array>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cdp/inference/environment.hpp"
#include "cdp/io/map_file.hpp"
#include "server.hpp"

namespace cdp::server::test {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

inline constexpr const char* kToken = "test-inspector-token";

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "cdp-server-test-XXXXXX").string();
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

inline void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// A server on 127.0.0.1, port 0, with the repo's maps, a fresh database and a web root holding
// index.html, app.js, font.ttf, cue.wav, sub/index.html, and a link to a file outside the root.
class TestServer {
 public:
  // Clients in tests send as fast as the loopback carries them: the rate limit is raised unless
  // a test sets its own.
  static Limits fast_limits() {
    Limits l;
    l.messages_per_second = 10000;
    l.burst = 10000;
    // Every test client is on 127.0.0.1: one address.
    l.per_address.max_connections = 100'000;
    l.per_address.requests_per_second = 1e6;
    l.per_address.burst = 1e6;
    return l;
  }
  // `configure` may change the config before the server starts (a study file, a log in a given
  // place, for a test that restarts the server on the same log).
  explicit TestServer(
      Limits limits = fast_limits(), SeekerConfig seeker = {},
      const std::function<void(ServerConfig&, const fs::path& dir)>& configure = {}) {
    ServerConfig config;
    config.seeker = seeker;
    config.port = 0;
    config.maps_dir = CDP_MAPS_DIR;
    config.db = dir_.path() / "sessions.sqlite";
    config.inspector_token = kToken;
    config.web_root = dir_.path() / "web";
    config.limits = limits;
    write_file(dir_.path() / "web" / "index.html", "<html>the lobby</html>");
    write_file(dir_.path() / "web" / "app.js", "console.log('app');");
    // The bundle's fonts and sound cues (from assets/), by their own types.
    write_file(dir_.path() / "web" / "font.ttf", "ttf");
    write_file(dir_.path() / "web" / "cue.wav", "RIFF");
    write_file(dir_.path() / "web" / "sub" / "index.html", "<html>sub</html>");
    write_file(dir_.path() / "secret.txt", "SECRET outside the web root");
    fs::create_symlink(dir_.path() / "secret.txt", dir_.path() / "web" / "link.txt");
    if (configure) configure(config, dir_.path());
    db_ = config.db;
    server_ = std::make_unique<Server>(std::move(config));
    server_->start();
  }
  ~TestServer() { server_->stop(); }

  unsigned short port() const { return server_->port(); }
  const fs::path& db() const { return db_; }
  const fs::path& dir() const { return dir_.path(); }
  Server& server() { return *server_; }

 private:
  TempDir dir_;
  fs::path db_;
  std::unique_ptr<Server> server_;
};

struct HttpResult {
  int status = 0;
  std::string body;
  std::string content_type;
  json body_json() const { return json::parse(body, nullptr, false); }
};

// One request on a fresh connection. The target is sent exactly as given; a token goes as
// "Authorization: Bearer TOKEN".
inline HttpResult http_request(unsigned short port, http::verb verb, const std::string& target,
                               const std::string& body = "",
                               std::optional<std::string> token = std::nullopt) {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  http::request<http::string_body> req{verb, target, 11};
  req.set(http::field::host, "127.0.0.1");
  req.keep_alive(false);
  if (token) req.set(http::field::authorization, "Bearer " + *token);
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
  return {static_cast<int>(res.result_int()), res.body(),
          std::string(res[http::field::content_type])};
}

// The bytes as given, on a fresh connection, and the answer as read until the server closes
// (an empty string when it closed without one).
inline std::string raw_http(unsigned short port, const std::string& bytes) {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.expires_after(10s);
  stream.connect(net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  net::write(stream, net::buffer(bytes));
  stream.socket().shutdown(net::ip::tcp::socket::shutdown_send);
  std::string answer;
  beast::error_code ec;
  std::array<char, 4096> chunk{};
  for (;;) {
    const std::size_t n = stream.read_some(net::buffer(chunk), ec);
    answer.append(chunk.data(), n);
    if (ec) break;
  }
  return answer;
}

// POST /api/rooms with the operator token.
inline json create_room(unsigned short port, const json& request) {
  const HttpResult r = http_request(port, http::verb::post, "/api/rooms", request.dump(), kToken);
  if (r.status != 201)
    throw std::runtime_error("POST /api/rooms gave " + std::to_string(r.status) + ": " + r.body);
  return r.body_json();
}

// A blocking WebSocket client; read() waits at most a timeout.
class WsClient {
 public:
  explicit WsClient(unsigned short port, const std::string& target = "/ws") : ws_(ioc_) {
    beast::get_lowest_layer(ws_).connect(
        net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
    ws_.handshake("127.0.0.1:" + std::to_string(port), target);
  }

  void send(const json& message) { send_text(message.dump()); }
  void send_text(const std::string& text) {
    ws_.text(true);
    ws_.write(net::buffer(text));
  }
  void send_binary(const std::string& data) {
    ws_.binary(true);
    ws_.write(net::buffer(data));
  }

  // The next message, or nullopt when the connection closed (the close reason is then in
  // close_reason()). Throws ReadTimeout when none came in time; the read stays pending, so the
  // client can wait again (a cancelled WebSocket read would spoil the stream).
  struct ReadTimeout : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  std::optional<json> next(std::chrono::milliseconds timeout = 10s) {
    if (closed_) return std::nullopt;
    if (!pending_) {
      pending_ = true;
      done_ = false;
      buffer_.clear();
      ws_.async_read(buffer_, [this](beast::error_code ec, std::size_t) {
        result_ = ec;
        done_ = true;
      });
    }
    ioc_.restart();
    ioc_.run_for(timeout);
    if (!done_) throw ReadTimeout("no message within " + std::to_string(timeout.count()) + " ms");
    pending_ = false;
    if (result_) {
      closed_ = true;
      return std::nullopt;
    }
    json j = json::parse(beast::buffers_to_string(buffer_.data()));
    received_.push_back(j);
    return j;
  }

  // The next message, which must come.
  json read(std::chrono::milliseconds timeout = 10s) {
    auto m = next(timeout);
    if (!m) throw std::runtime_error("the server closed the connection");
    return *m;
  }

  // Reads until a message of this type, and returns it.
  json read_until(const std::string& type, std::chrono::milliseconds timeout = 20s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) throw std::runtime_error("no " + type + " message in time");
      json m = read(left);
      if (m.value("type", "") == type) return m;
    }
  }

  // Waits for the server to close; true if it did within the timeout.
  bool closes(std::chrono::milliseconds timeout = 5s) {
    try {
      while (next(timeout)) {
      }
      return true;
    } catch (const ReadTimeout&) {
      return false;
    }
  }

  json hello(const std::string& role, const std::string& room,
             std::optional<std::string> token = std::nullopt) {
    json h = {{"type", "hello"}, {"version", kProtocolVersion}, {"role", role}, {"room", room}};
    if (token) h["token"] = *token;
    send(h);
    return read();
  }
  // A hider's hello with its resume token; the first answer.
  json resume(const std::string& room, const std::string& resume_token) {
    send({{"type", "hello"},
          {"version", kProtocolVersion},
          {"role", "hider"},
          {"room", room},
          {"resume", resume_token}});
    return read();
  }

  websocket::close_reason close_reason() const { return ws_.reason(); }
  bool is_closed() const { return closed_; }
  const std::vector<json>& received() const { return received_; }

 private:
  net::io_context ioc_;
  websocket::stream<beast::tcp_stream> ws_;
  std::vector<json> received_;
  bool closed_ = false;
  bool pending_ = false;
  bool done_ = false;
  beast::error_code result_;
  beast::flat_buffer buffer_;
};

// The engine's environments, built once per test program.
inline std::shared_ptr<const Environment> environment(const std::string& map) {
  static std::map<std::string, std::shared_ptr<const Environment>> cache;
  auto& env = cache[map];
  if (!env) env = Environment::build(load_map_file(fs::path(CDP_MAPS_DIR) / (map + ".yaml")));
  return env;
}

inline Pose pose_of(const json& j) {
  Pose p;
  p.cell = {j.at("row").get<int>(), j.at("col").get<int>()};
  const std::string h = j.at("heading").get<std::string>();
  for (int i = 0; i < kHeadingCount; ++i) {
    if (heading_name(static_cast<Heading>(i)) == h) p.heading = static_cast<Heading>(i);
  }
  return p;
}

}  // namespace cdp::server::test
