#include "server.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/signal_set.hpp>
#include <random>

#include "listener.hpp"

namespace cdp::server {

namespace net = boost::asio;

namespace {
ServerConfig with_token(ServerConfig config) {
  if (config.inspector_token.empty()) config.inspector_token = generate_token();
  return config;
}
}  // namespace

Server::Server(ServerConfig config) : ioc_(std::max(1, config.io_threads)) {
  config = with_token(std::move(config));
  boost::system::error_code ec;
  const auto address = net::ip::make_address(config.bind, ec);
  if (ec) throw std::runtime_error("--bind: \"" + config.bind + "\" is not an IP address");
  const unsigned short port = config.port;
  state_ = std::make_shared<ServerState>(ioc_, std::move(config));
  listener_ = std::make_shared<Listener>(ioc_, net::ip::tcp::endpoint{address, port}, state_);
  listener_->run();
}

Server::~Server() { stop(); }

unsigned short Server::port() const { return listener_->port(); }

void Server::start() {
  const int n = std::max(1, state_->config().io_threads);
  for (int i = 0; i < n; ++i) threads_.emplace_back([this] { ioc_.run(); });
}

void Server::run(bool handle_signals) {
  net::signal_set signals(ioc_);
  if (handle_signals) {
    signals.add(SIGINT);
    signals.add(SIGTERM);
    signals.async_wait([this](boost::system::error_code ec, int sig) {
      if (ec) return;
      spdlog::info("signal {}: stopping", sig);
      ioc_.stop();
    });
  }
  const int n = std::max(1, state_->config().io_threads);
  for (int i = 1; i < n; ++i) threads_.emplace_back([this] { ioc_.run(); });
  ioc_.run();
  stop();
}

void Server::stop() {
  if (stopped_) return;
  stopped_ = true;
  ioc_.stop();
  for (auto& t : threads_) {
    if (t.joinable()) t.join();
  }
  threads_.clear();
  // The planners' work in flight finishes (its results are posted to the stopped io_context and
  // dropped with it) before the rooms and the log go.
  state_->stop_planners();
  state_->end_sessions();
}

}  // namespace cdp::server
