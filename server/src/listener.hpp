#pragma once
// Accepts TCP connections on one address and port and gives each to an HttpSession on a strand
// of its own (Beast's chat-multi shape).

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <memory>

namespace cdp::server {

class ServerState;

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

  boost::asio::io_context& ioc_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::shared_ptr<ServerState> state_;
  unsigned short port_ = 0;
};

}  // namespace cdp::server
