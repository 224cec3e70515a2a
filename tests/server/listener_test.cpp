// The listener on its own, over a server state without a Server around it: it binds the port
// asked for (or one the system picks), hands every connection to an HTTP session of its own so
// that an idle client holds up no other, names the address when it cannot bind, and accepts
// nothing more once stopped.

#include "listener.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "server_state.hpp"
#include "test_server.hpp"

namespace cdp::server::test {
namespace {

using tcp = net::ip::tcp;

// A server state over one shipped map and a fresh session log.
struct StateInDir {
  StateInDir() {
    fs::create_directories(dir.path() / "maps");
    fs::copy_file(fs::path(CDP_MAPS_DIR) / "small-dense-room.yaml",
                  dir.path() / "maps" / "small-dense-room.yaml");
    ServerConfig config;
    config.maps_dir = dir.path() / "maps";
    config.db = dir.path() / "sessions.sqlite";
    config.inspector_token = kToken;
    config.planner_threads = 1;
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

}  // namespace
}  // namespace cdp::server::test
