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

Server::Server(ServerConfig config) {
  config = with_token(std::move(config));
  std::vector<net::io_context*> contexts;
  for (int i = 0; i < std::max(1, config.io_threads); ++i) {
    contexts_.push_back(std::make_unique<net::io_context>(1));  // one thread runs each
    idle_guards_.push_back(net::make_work_guard(*contexts_.back()));
    contexts.push_back(contexts_.back().get());
  }
  boost::system::error_code ec;
  const auto address = net::ip::make_address(config.bind, ec);
  if (ec) throw std::runtime_error("--bind: \"" + config.bind + "\" is not an IP address");
  const unsigned short port = config.port;
  state_ = std::make_shared<ServerState>(std::move(contexts), std::move(config));
  listener_ =
      std::make_shared<Listener>(*contexts_[0], net::ip::tcp::endpoint{address, port}, state_);
  listener_->run();
}

Server::~Server() { stop(); }

unsigned short Server::port() const { return listener_->port(); }

void Server::start() {
  for (auto& c : contexts_) threads_.emplace_back([&ioc = *c] { ioc.run(); });
}

void Server::stop_contexts() {
  for (auto& c : contexts_) c->stop();
}

void Server::run(bool handle_signals) {
  net::signal_set signals(*contexts_[0]);
  if (handle_signals) {
    signals.add(SIGINT);
    signals.add(SIGTERM);
    signals.async_wait([this](boost::system::error_code ec, int sig) {
      if (ec) return;
      spdlog::info("signal {}: stopping", sig);
      stop_contexts();
    });
  }
  for (std::size_t i = 1; i < contexts_.size(); ++i)
    threads_.emplace_back([&ioc = *contexts_[i]] { ioc.run(); });
  contexts_[0]->run();
  stop();
}

void Server::stop() {
  if (stopped_) return;
  stopped_ = true;
  stop_contexts();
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
