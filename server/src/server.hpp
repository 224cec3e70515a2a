#pragma once
// The whole server in one object: its io_contexts, one per network thread (rooms and connections
// are spread over them; the listener and the signals are on the first), the shared state (maps,
// rooms, session log, planners) and the listener. cdp-server's main() makes one and runs it; the
// tests make one in-process on an ephemeral port.

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <memory>
#include <thread>
#include <vector>

#include "server_state.hpp"

namespace cdp::server {

class Listener;

class Server {
 public:
  // Loads the maps, opens the session log and binds the port; throws std::runtime_error (or
  // boost::system::system_error) with a readable message when any of these fails.
  explicit Server(ServerConfig config);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  unsigned short port() const;
  ServerState& state() { return *state_; }
  const std::string& inspector_token() const { return state_->inspector_token(); }

  // Runs config.io_threads threads in the background and returns.
  void start();
  // Runs until stop() (or SIGINT/SIGTERM, when handle_signals), on this thread and
  // io_threads - 1 more.
  void run(bool handle_signals);
  // Stops everything and joins the threads; safe to call twice.
  void stop();

 private:
  void stop_contexts();

  using WorkGuard = boost::asio::executor_work_guard<boost::asio::io_context::executor_type>;
  std::vector<std::unique_ptr<boost::asio::io_context>> contexts_;
  std::vector<WorkGuard> idle_guards_;  // a context with no work yet keeps running
  std::shared_ptr<ServerState> state_;
  std::shared_ptr<Listener> listener_;
  std::vector<std::thread> threads_;
  bool stopped_ = false;
};

}  // namespace cdp::server
