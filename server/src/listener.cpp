#include "listener.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>

#include "http_session.hpp"

namespace cdp::server {

namespace net = boost::asio;
namespace beast = boost::beast;
using tcp = net::ip::tcp;

namespace {
void check(beast::error_code ec, const char* what, const tcp::endpoint& endpoint) {
  if (ec) {
    throw boost::system::system_error(ec, std::string(what) + " " + endpoint.address().to_string() +
                                              ":" + std::to_string(endpoint.port()));
  }
}
}  // namespace

Listener::Listener(net::io_context& ioc, const tcp::endpoint& endpoint,
                   std::shared_ptr<ServerState> state)
    : ioc_(ioc), acceptor_(net::make_strand(ioc)), state_(std::move(state)) {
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
  });
}

void Listener::do_accept() {
  // Each connection on its own strand: its handlers never run concurrently.
  acceptor_.async_accept(net::make_strand(ioc_),
                         beast::bind_front_handler(&Listener::on_accept, shared_from_this()));
}

void Listener::on_accept(beast::error_code ec, tcp::socket socket) {
  if (ec == net::error::operation_aborted) return;  // stopped
  if (ec) {
    spdlog::warn("accept: {}", ec.message());  // e.g. out of file descriptors: keep listening
  } else {
    std::make_shared<HttpSession>(std::move(socket), state_)->run();
  }
  if (acceptor_.is_open()) do_accept();
}

}  // namespace cdp::server
