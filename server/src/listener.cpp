#include "listener.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>

#include "http_session.hpp"
#include "server_state.hpp"

namespace cdp::server {

namespace net = boost::asio;
namespace beast = boost::beast;
using tcp = net::ip::tcp;
using namespace std::chrono_literals;

namespace {
void check(beast::error_code ec, const char* what, const tcp::endpoint& endpoint) {
  if (ec) {
    throw boost::system::system_error(ec, std::string(what) + " " + endpoint.address().to_string() +
                                              ":" + std::to_string(endpoint.port()));
  }
}

double seconds(LogThrottle::Clock::duration d) { return std::chrono::duration<double>(d).count(); }
}  // namespace

std::optional<LogThrottle::Line> LogThrottle::event(Clock::time_point now) {
  ++unlogged_;
  if (last_line_ && now - *last_line_ < interval_) return std::nullopt;
  const Line line{unlogged_, last_line_ ? now - *last_line_ : Clock::duration::zero()};
  last_line_ = now;
  unlogged_ = 0;
  return line;
}

Listener::Listener(net::io_context& ioc, const tcp::endpoint& endpoint,
                   std::shared_ptr<ServerState> state)
    : ioc_(ioc),
      acceptor_(net::make_strand(ioc)),
      state_(std::move(state)),
      retry_timer_(acceptor_.get_executor()),
      error_lines_(state_->limits().accept_log_interval),
      recovery_lines_(state_->limits().accept_log_interval),
      refusal_lines_(state_->limits().accept_log_interval) {
  beast::error_code ec;
  acceptor_.open(endpoint.protocol(), ec);
  check(ec, "cannot open", endpoint);
  acceptor_.set_option(net::socket_base::reuse_address(true), ec);
  check(ec, "cannot set reuse_address on", endpoint);
  acceptor_.bind(endpoint, ec);
  check(ec, "cannot bind to", endpoint);
  acceptor_.listen(net::socket_base::max_listen_connections, ec);
  check(ec, "cannot listen on", endpoint);
  port_ = acceptor_.local_endpoint().port();
}

void Listener::run() { do_accept(); }

void Listener::stop() {
  net::post(acceptor_.get_executor(), [self = shared_from_this()] {
    beast::error_code ec;
    self->acceptor_.close(ec);
    self->retry_timer_.cancel();
  });
}

void Listener::do_accept() {
  // Each connection on its own strand (its handlers never run concurrently), on the next of the
  // server's contexts.
  acceptor_.async_accept(net::make_strand(state_->next_context()),
                         beast::bind_front_handler(&Listener::on_accept, shared_from_this()));
}

void Listener::on_accept(beast::error_code ec, tcp::socket socket) {
  if (ec == net::error::operation_aborted) return;  // stopped
  if (ec) return accept_failed(ec);
  const auto now = LogThrottle::Clock::now();
  if (failures_in_a_row_ > 0) {
    if (recovery_lines_.event(now))
      spdlog::info("accept: accepting again after {} failures in a row", failures_in_a_row_);
    failures_in_a_row_ = 0;
  }
  // An accept that succeeds means that what failed (most often a file descriptor) is to be had
  // again: the next failure starts a stretch of its own, tried again soon, not after the longest
  // wait the last stretch reached.
  retry_delay_ = 0ms;
  beast::error_code peer_ec;
  const auto peer = socket.remote_endpoint(peer_ec);  // fails only for a peer gone already
  auto slot = state_->open_connection(peer_ec ? net::ip::address() : peer.address());
  if (slot) {
    std::make_shared<HttpSession>(std::move(socket), state_, std::move(slot.value()))->run();
  } else {
    if (const auto line = refusal_lines_.event(now)) {
      if (line->count == 1)
        spdlog::warn("connections: refusing with 503: {}", slot.error().message);
      else
        spdlog::warn("connections: refused {} with 503 in the last {:.1f} s; the latest: {}",
                     line->count, seconds(line->since_last), slot.error().message);
    }
    refuse_busy(std::move(socket), slot.error().message);
  }
  if (acceptor_.is_open()) do_accept();
}

void Listener::accept_failed(beast::error_code ec) {
  // Why wait: the failure an accept meets most (no file descriptor left, EMFILE or ENFILE) lasts
  // until a connection closes, and the connection left waiting in the backlog keeps the acceptor
  // ready, so an accept tried again at once fails again at once, as fast as a core can go, with
  // a log line each time. Waiting, longer on every failure in a row, keeps the server's time for
  // the connections it has; the longest wait bounds how late a freed descriptor is used.
  const Limits& limits = state_->limits();
  const auto first = std::max(limits.accept_retry_first, std::chrono::milliseconds(1));
  retry_delay_ = retry_delay_ == 0ms ? first : std::min(retry_delay_ * 2, limits.accept_retry_max);
  ++failures_in_a_row_;
  if (const auto line = error_lines_.event(LogThrottle::Clock::now())) {
    if (line->count == 1)
      spdlog::warn("accept: {}; backing off {} ms", ec.message(), retry_delay_.count());
    else
      spdlog::warn("accept: {} ({} times in the last {:.1f} s); backing off {} ms", ec.message(),
                   line->count, seconds(line->since_last), retry_delay_.count());
  }
  retry_timer_.expires_after(retry_delay_);
  retry_timer_.async_wait(beast::bind_front_handler(&Listener::on_retry, shared_from_this()));
}

void Listener::on_retry(beast::error_code ec) {
  if (ec || !acceptor_.is_open()) return;  // stopped
  do_accept();
}

}  // namespace cdp::server
