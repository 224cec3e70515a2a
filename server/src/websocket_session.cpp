#include "websocket_session.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <boost/asio/post.hpp>

#include "room.hpp"
#include "server_state.hpp"

namespace cdp::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using nlohmann::json;

namespace {

// The errors that end a connection in the ordinary way: not worth a log line above debug.
bool expected_end(beast::error_code ec) {
  return ec == net::error::operation_aborted || ec == websocket::error::closed ||
         ec == net::error::eof || ec == net::error::connection_reset ||
         ec == beast::error::timeout || ec == net::error::broken_pipe;
}

void fail(beast::error_code ec, const char* what, const std::string& peer) {
  if (expected_end(ec)) {
    spdlog::debug("ws {}: {}: {}", peer, what, ec.message());
    return;
  }
  spdlog::info("ws {}: {}: {}", peer, what, ec.message());
}

}  // namespace

WebsocketSession::WebsocketSession(net::ip::tcp::socket&& socket,
                                   std::shared_ptr<ServerState> state, ConnectionSlot slot)
    : ws_(std::move(socket)), state_(std::move(state)), slot_(std::move(slot)) {
  beast::error_code ec;
  const auto ep = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec);
  peer_ = ec ? std::string("?") : ep.address().to_string() + ":" + std::to_string(ep.port());
  const Limits& limits = state_->limits();
  window_start_ = RateClock::now();
  bucket_ = TokenBucket(limits.messages_per_second, limits.burst, window_start_);
}

void WebsocketSession::run(http::request<http::string_body> request) {
  // The HTTP session's timeout no longer applies: the WebSocket keeps its own.
  beast::get_lowest_layer(ws_).expires_never();
  auto timeouts = websocket::stream_base::timeout::suggested(beast::role_type::server);
  const Limits& limits = state_->limits();
  if (limits.ws_handshake_timeout) timeouts.handshake_timeout = *limits.ws_handshake_timeout;
  if (limits.ws_idle_timeout) timeouts.idle_timeout = *limits.ws_idle_timeout;
  ws_.set_option(timeouts);
  ws_.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& res) { res.set(http::field::server, "cdp-server"); }));
  ws_.read_message_max(limits.max_message_bytes);
  ws_.async_accept(request,
                   beast::bind_front_handler(&WebsocketSession::on_accept, shared_from_this()));
}

void WebsocketSession::on_accept(beast::error_code ec) {
  if (ec) return fail(ec, "accept", peer_);
  spdlog::debug("ws {}: open", peer_);
  do_read();
}

void WebsocketSession::do_read() {
  ws_.async_read(buffer_,
                 beast::bind_front_handler(&WebsocketSession::on_read, shared_from_this()));
}

void WebsocketSession::on_read(beast::error_code ec, std::size_t) {
  if (ec) {
    if (ec == websocket::error::message_too_big) {
      spdlog::info("ws {}: a message over {} bytes; closed", peer_,
                   state_->limits().max_message_bytes);
    } else {
      fail(ec, "read", peer_);
    }
    on_closed();
    return;
  }
  const bool text = ws_.got_text();
  std::string message = beast::buffers_to_string(buffer_.data());
  buffer_.consume(buffer_.size());
  if (closing_) {
    // Refused and closing: nothing more is handled.
  } else if (admit()) {
    if (!text) {
      refuse(ErrorCode::BadJson, "binary messages are not part of the protocol: send JSON text");
    } else {
      handle(message);
    }
  }
  // Reading goes on while closing: the read is what completes the close handshake and tells us
  // (with an error) that the connection is gone.
  do_read();
}

bool WebsocketSession::admit() {
  const Limits& limits = state_->limits();
  const auto now = RateClock::now();
  // The connection's own bucket first: a message it refuses costs its address nothing.
  const bool own = bucket_.take(now);
  if (own && slot_.take_request(now)) return true;
  if (now - window_start_ > limits.drop_window) {
    window_start_ = now;
    window_drops_ = 0;
  }
  ++window_drops_;
  if (window_drops_ > limits.max_drops) {
    if (!closing_) {
      spdlog::warn("ws {}: over {} messages dropped by the rate limit; closed", peer_,
                   limits.max_drops);
      refuse_and_close(ErrorCode::RateLimited, "too many messages: the connection is closed");
    }
    return false;
  }
  if (!own) {
    refuse(ErrorCode::RateLimited,
           "more than " + std::to_string(static_cast<int>(limits.messages_per_second)) +
               " messages a second: this message was dropped");
  } else {
    refuse(ErrorCode::RateLimited,
           "more than " + std::to_string(static_cast<int>(limits.per_address.requests_per_second)) +
               " requests a second from your address: this message was dropped");
  }
  return false;
}

void WebsocketSession::handle(const std::string& text) {
  auto parsed = parse_client_message(text);
  if (!parsed) {
    if (parsed.error().code == ErrorCode::Unauthorized)
      spdlog::warn("ws {}: an inspector hello with a token that is not a string", peer_);
    return refuse(parsed.error().code, parsed.error().message);
  }
  std::visit(
      [this](auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, Hello>) {
          handle_hello(std::move(m));
        } else if constexpr (std::is_same_v<T, Ping>) {
          reply(pong_message());
        } else if constexpr (std::is_same_v<T, ActionInput>) {
          if (!room_)
            return refuse(ErrorCode::NotJoined, "send hello and wait for welcome before an action");
          room_->submit(shared_from_this(), m, std::chrono::system_clock::now());
        } else if constexpr (std::is_same_v<T, Control>) {
          if (!room_)
            return refuse(ErrorCode::NotJoined, "send hello and wait for welcome before a control");
          if (role_ != Role::Inspector)
            return refuse(ErrorCode::Forbidden, "only an inspector controls the game");
          room_->control(shared_from_this(), m);
        } else if constexpr (std::is_same_v<T, Question> || std::is_same_v<T, Breakpoints>) {
          if (!room_)
            return refuse(ErrorCode::NotJoined,
                          "send hello and wait for welcome before a question");
          if (role_ != Role::Inspector)
            return refuse(ErrorCode::Forbidden, "only an inspector debugs the planner");
          if constexpr (std::is_same_v<T, Question>) {
            room_->question(shared_from_this(), std::move(m));
          } else {
            room_->set_breakpoints(std::move(m));
          }
        }
      },
      parsed.value());
}

void WebsocketSession::handle_hello(Hello hello) {
  if (room_ || hello_pending_)
    return refuse(ErrorCode::AlreadyJoined, "this connection has already sent hello");
  // The version was checked by parse_client_message (unsupported_version, then closed).
  if (hello.role == Role::Inspector && !state_->inspector_token_matches(hello.token.value_or(""))) {
    spdlog::warn("ws {}: an inspector hello with a wrong or missing token", peer_);
    return refuse(ErrorCode::Unauthorized, "the inspector needs the server's inspector token");
  }
  auto room = state_->find_room(hello.room);
  if (!room)
    return refuse(ErrorCode::UnknownRoom, "there is no room \"" + hello.room.substr(0, 64) + "\"");
  hello_pending_ = true;
  room->join(shared_from_this(), std::move(hello));
}

void WebsocketSession::joined(std::shared_ptr<Room> room, Role role) {
  net::post(ws_.get_executor(),
            [self = shared_from_this(), room = std::move(room), role]() mutable {
              self->room_ = std::move(room);
              self->role_ = role;
              self->hello_pending_ = false;
              if (self->closed_) self->room_->leave(self);
            });
}

void WebsocketSession::reply(const json& message) {
  queue(std::make_shared<const std::string>(message.dump()));
}

void WebsocketSession::refuse(ErrorCode code, std::string message) {
  reply(error_message(code, std::move(message)));
  if (error_closes_connection(code)) closing_ = true;
}

void WebsocketSession::refuse_and_close(ErrorCode code, std::string message) {
  reply(error_message(code, std::move(message)));
  closing_ = true;
}

void WebsocketSession::send(std::shared_ptr<const std::string> message) {
  net::post(ws_.get_executor(),
            [self = shared_from_this(), message = std::move(message)]() mutable {
              self->queue(std::move(message));
            });
}

void WebsocketSession::replaced(std::string message) {
  net::post(ws_.get_executor(),
            [self = shared_from_this(), message = std::move(message)]() mutable {
              self->refuse_and_close(ErrorCode::RoleTaken, std::move(message));
            });
}

void WebsocketSession::join_refused(ErrorCode code, std::string message) {
  net::post(ws_.get_executor(),
            [self = shared_from_this(), code, message = std::move(message)]() mutable {
              self->hello_pending_ = false;  // the client may try another room or role
              self->refuse(code, std::move(message));
            });
}

void WebsocketSession::queue(std::shared_ptr<const std::string> message) {
  if (closed_) return;
  if (queue_.size() >= state_->limits().max_queue) {
    spdlog::warn("ws {}: {} messages waiting to be written; the client is too slow and is closed",
                 peer_, queue_.size());
    closed_ = true;
    beast::get_lowest_layer(ws_).cancel();
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
    return;
  }
  queue_.push_back(std::move(message));
  if (queue_.size() > 1) return;  // a write is in flight; on_write takes the next
  ws_.text(true);
  ws_.async_write(net::buffer(*queue_.front()),
                  beast::bind_front_handler(&WebsocketSession::on_write, shared_from_this()));
}

void WebsocketSession::on_write(beast::error_code ec, std::size_t) {
  if (ec) {
    fail(ec, "write", peer_);
    queue_.clear();
    return;
  }
  queue_.erase(queue_.begin());
  if (!queue_.empty()) {
    ws_.text(true);
    ws_.async_write(net::buffer(*queue_.front()),
                    beast::bind_front_handler(&WebsocketSession::on_write, shared_from_this()));
    return;
  }
  if (closing_ && !closed_) {
    closed_ = true;
    ws_.async_close(websocket::close_code::policy_error,
                    [self = shared_from_this()](beast::error_code close_ec) {
                      if (close_ec) fail(close_ec, "close", self->peer_);
                    });
  }
}

void WebsocketSession::on_closed() {
  closed_ = true;  // the queue is left to drain: a write in flight still reads its front
  if (room_) room_->leave(shared_from_this());
}

}  // namespace cdp::server
