#pragma once
// Accepts TCP connections on one address and port and gives each to an HttpSession on a strand
// of its own (Beast's chat-multi shape), as long as the server has fewer than
// Limits::max_connections open; one more is answered 503 "server_busy" and closed.
//
// A failed accept is tried again after a wait that doubles on every failure in a row, and accept
// errors are logged at most once per Limits::accept_log_interval with their count.

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <chrono>
#include <cstddef>
#include <memory>
#include <optional>

namespace cdp::server {

class ServerState;

// Counts events of one kind and lets one log line through per interval: the first event's at
// once, then one with the count of the events since the last line. Not thread-safe: the
// listener uses it on the acceptor's strand.
class LogThrottle {
 public:
  using Clock = std::chrono::steady_clock;
  explicit LogThrottle(std::chrono::milliseconds interval) : interval_(interval) {}

  struct Line {
    std::size_t count;           // the events since the last line, this one included
    Clock::duration since_last;  // how long ago the last line was; zero for the first
  };
  // Counts one event at `now`; the line to log for it, or nullopt when the last line is too
  // recent (the event is then counted into the next one).
  std::optional<Line> event(Clock::time_point now);

 private:
  std::chrono::milliseconds interval_;
  std::optional<Clock::time_point> last_line_;
  std::size_t unlogged_ = 0;
};

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  // Opens, binds and listens; throws boost::system::system_error naming the address when it
  // cannot (the port is taken, the address is not local, ...).
  Listener(boost::asio::io_context& ioc, const boost::asio::ip::tcp::endpoint& endpoint,
           std::shared_ptr<ServerState> state);

  void run();
  // The port bound, which is the one asked for or, for port 0, the one the system chose.
  unsigned short port() const { return port_; }
  // Stops accepting (any thread).
  void stop();

 private:
  void do_accept();
  void on_accept(boost::beast::error_code ec, boost::asio::ip::tcp::socket socket);
  void accept_failed(boost::beast::error_code ec);
  void on_retry(boost::beast::error_code ec);

  boost::asio::io_context& ioc_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::shared_ptr<ServerState> state_;
  unsigned short port_ = 0;
  // On the acceptor's strand, like everything below.
  boost::asio::steady_timer retry_timer_;
  std::chrono::milliseconds retry_delay_{0};  // the next wait; zero while accepts succeed
  std::size_t failures_in_a_row_ = 0;
  LogThrottle error_lines_;
  LogThrottle recovery_lines_;
  LogThrottle refusal_lines_;
};

}  // namespace cdp::server
