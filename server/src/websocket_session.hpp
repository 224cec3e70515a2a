#pragma once
// One WebSocket connection (Beast's chat-multi shape): it keeps itself alive with
// shared_from_this(), runs on its own strand (the socket's executor), and keeps a write queue
// with one async_write outstanding; a message for many recipients is shared by pointer.
//
// Limits: the largest message (read_message_max; a bigger one closes the connection with 1009),
// a token bucket of messages per second (a message over it gets `error` "rate_limited" and is
// dropped; too many drops in a window close the connection), the handshake and idle timeouts with
// pings (timeout::suggested for a server), and a cap on the write queue (a client that does not
// read is closed).
//
// Every input error is answered with an `error` and the connection carries on, except those of
// error_closes_connection() (a wrong or missing protocol version, a refused inspector), which are
// answered and then closed (1008). A text frame that is not UTF-8 never reaches the parser: Beast
// closes the connection with 1007.

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "connection_slot.hpp"
#include "session_names.hpp"

namespace cdp::server {

class Room;
class ServerState;

class WebsocketSession : public std::enable_shared_from_this<WebsocketSession> {
 public:
  WebsocketSession(boost::asio::ip::tcp::socket&& socket, std::shared_ptr<ServerState> state,
                   ConnectionSlot slot);

  // Accepts the upgrade request the HTTP session read.
  void run(boost::beast::http::request<boost::beast::http::string_body> request);

  // Any thread: queues a message for this client.
  void send(std::shared_ptr<const std::string> message);
  // Any thread: the room accepted this connection's hello.
  void joined(std::shared_ptr<Room> room, Role role);
  // Any thread: the room refused this connection's hello; the client may send another.
  void join_refused(ErrorCode code, std::string message);
  // Any thread: the hider came back on another connection with its resume token before this one
  // was seen to be gone; this one is told so and closed.
  void replaced(std::string message);

 private:
  void on_accept(boost::beast::error_code ec);
  void do_read();
  void on_read(boost::beast::error_code ec, std::size_t bytes);
  void handle(const std::string& text);
  void handle_hello(Hello hello);
  bool admit();  // the rate limit: may this message be handled?
  void reply(const nlohmann::json& message);
  // Sends the error; then closes, as refuse_and_close, when error_closes_connection(code).
  void refuse(ErrorCode code, std::string message);
  // Sends `message`, then closes once the write queue has drained.
  void refuse_and_close(ErrorCode code, std::string message);
  void queue(std::shared_ptr<const std::string> message);
  void on_write(boost::beast::error_code ec, std::size_t bytes);
  void on_closed();

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer buffer_;
  std::vector<std::shared_ptr<const std::string>> queue_;
  std::shared_ptr<ServerState> state_;
  std::shared_ptr<Room> room_;
  std::optional<Role> role_;
  bool hello_pending_ = false;  // a hello went to a room that has not answered yet
  bool closing_ = false;        // close once the queue has drained
  bool closed_ = false;
  std::string peer_;
  ConnectionSlot slot_;

  // The connection's token bucket (its address's is the slot's), and the drops in the current
  // window.
  TokenBucket bucket_{0, 0, {}};
  std::chrono::steady_clock::time_point window_start_;
  int window_drops_ = 0;
};

}  // namespace cdp::server
