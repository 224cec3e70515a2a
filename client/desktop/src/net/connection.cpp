#include "net/connection.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <nlohmann/json.hpp>

namespace cdp::client {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;
using namespace std::chrono_literals;

RoomPick pick_room(const std::string& rooms_json, Role role) {
  const json rooms = json::parse(rooms_json, nullptr, false);
  if (rooms.is_discarded() || !rooms.is_array())
    return {std::nullopt, "GET /api/rooms did not answer a JSON array"};
  std::optional<std::string> newest, fitting;
  for (const json& r : rooms) {
    if (!r.is_object() || !r.contains("code") || !r["code"].is_string()) continue;
    const std::string code = r["code"].get<std::string>();
    const std::string status = r.value("status", "");
    const std::string hider = r.value("hider", "");
    newest = code;
    if (role == Role::Hider) {
      if (status == "waiting" && hider == "person") fitting = code;
    } else if (status == "running" || status == "paused") {
      fitting = code;
    }
  }
  if (fitting) return {fitting, ""};
  if (role == Role::Hider)
    return {std::nullopt,
            "no room waits for a person hider: make one with POST /api/rooms, or pass --room"};
  if (newest) return {newest, ""};
  return {std::nullopt, "the server has no rooms: make one with POST /api/rooms, or pass --room"};
}

struct Connection::Impl {
  explicit Impl(ConnectOptions o) : options(std::move(o)), ws(net::make_strand(ioc)) {
    snapshot.role = options.role;
    snapshot.connection = "connecting to " + options.url.text();
  }

  ConnectOptions options;
  net::io_context ioc;
  websocket::stream<beast::tcp_stream> ws;
  beast::flat_buffer buffer;
  std::deque<std::string> outbox;  // only the network thread touches it
  bool writing = false;
  bool open = false;
  std::thread thread;

  std::mutex mutex;
  Snapshot snapshot;  // guarded by mutex

  void set_connection(std::string text) {
    std::lock_guard lock(mutex);
    snapshot.connection = std::move(text);
    ++snapshot.version;
  }

  void run() {
    try {
      connect();
    } catch (const std::exception& e) {
      set_connection(std::string("closed: ") + e.what());
      return;
    }
    ioc.run();
  }

  std::string fetch_rooms(const tcp::resolver::results_type& endpoints) {
    beast::tcp_stream stream(ioc);
    stream.expires_after(5s);
    stream.connect(endpoints);
    http::request<http::empty_body> req{http::verb::get, "/api/rooms", 11};
    req.set(http::field::host, options.url.host);
    http::write(stream, req);
    beast::flat_buffer b;
    http::response<http::string_body> res;
    http::read(stream, b, res);
    beast::error_code ec;
    stream.socket().shutdown(tcp::socket::shutdown_both, ec);
    if (res.result() != http::status::ok)
      throw std::runtime_error("GET /api/rooms answered " + std::to_string(res.result_int()));
    return res.body();
  }

  void connect() {
    tcp::resolver resolver(ioc);
    beast::error_code ec;
    const auto endpoints = resolver.resolve(options.url.host, options.url.port, ec);
    if (ec) throw std::runtime_error("cannot resolve " + options.url.host + ": " + ec.message());
    std::string room;
    if (options.room) {
      room = *options.room;
    } else {
      const RoomPick pick = pick_room(fetch_rooms(endpoints), options.role);
      if (!pick.room) throw std::runtime_error(pick.why);
      room = *pick.room;
    }
    auto& layer = beast::get_lowest_layer(ws);
    layer.expires_after(5s);
    layer.connect(endpoints, ec);
    if (ec)
      throw std::runtime_error("cannot connect to " + options.url.text() + ": " + ec.message());
    ws.handshake(options.url.host + ":" + options.url.port, options.url.target, ec);
    if (ec)
      throw std::runtime_error("the WebSocket handshake with " + options.url.text() +
                               " failed: " + ec.message());
    layer.expires_never();
    ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::client));
    ws.read_message_max(8 << 20);  // an inspector's first messages carry a whole map
    session::Hello hello;
    hello.role = options.role;
    hello.room = room;
    hello.token = options.token;
    ws.text(true);
    ws.write(net::buffer(session::to_json(hello).dump()), ec);
    if (ec) throw std::runtime_error("sending hello failed: " + ec.message());
    open = true;
    {
      std::lock_guard lock(mutex);
      snapshot.connection = "connected to " + options.url.text() + ", room " + room;
      snapshot.room = room;
      ++snapshot.version;
    }
    read();
  }

  void read() {
    ws.async_read(buffer, [this](beast::error_code ec, std::size_t) {
      if (ec) {
        open = false;
        set_connection(ec == websocket::error::closed ? "closed by the server" + close_reason()
                                                      : "closed: " + ec.message());
        return;
      }
      const std::string text = beast::buffers_to_string(buffer.data());
      buffer.consume(buffer.size());
      const auto message = session::parse_server_message(text);
      {
        std::lock_guard lock(mutex);
        if (message) {
          apply_message(snapshot, message.value());
        } else {
          note_error(snapshot,
                     "a message from the server could not be read: " + message.error().message);
        }
      }
      read();
    });
  }

  std::string close_reason() const {
    const auto& r = ws.reason();
    if (r.code == websocket::close_code::none) return "";
    return " (code " + std::to_string(static_cast<int>(r.code)) +
           (r.reason.empty() ? "" : ": " + std::string(r.reason.c_str())) + ")";
  }

  void send(std::string text) {
    if (!open) return;
    outbox.push_back(std::move(text));
    if (!writing) write_next();
  }

  void write_next() {
    if (outbox.empty() || !open) {
      writing = false;
      return;
    }
    writing = true;
    ws.async_write(net::buffer(outbox.front()), [this](beast::error_code ec, std::size_t) {
      outbox.pop_front();
      if (ec) {
        open = false;
        writing = false;
        set_connection("closed: sending failed: " + ec.message());
        return;
      }
      write_next();
    });
  }

  void close() {
    net::post(ws.get_executor(), [this] {
      if (!open) {
        ioc.stop();
        return;
      }
      open = false;
      beast::get_lowest_layer(ws).expires_after(1s);
      ws.async_close(websocket::close_code::normal, [this](beast::error_code) { ioc.stop(); });
    });
  }
};

Connection::Connection(ConnectOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  impl_->thread = std::thread([this] { impl_->run(); });
}

Connection::~Connection() {
  impl_->close();
  impl_->thread.join();
}

Snapshot Connection::sync(std::vector<Request>& requests) {
  for (Request& r : requests) {
    std::string text = std::visit([](const auto& m) { return session::to_json(m).dump(); }, r);
    net::post(impl_->ws.get_executor(), [impl = impl_.get(), text = std::move(text)]() mutable {
      impl->send(std::move(text));
    });
    if (const auto* a = std::get_if<session::ActionInput>(&r)) {
      std::lock_guard lock(impl_->mutex);
      impl_->snapshot.action_sent_for_step = a->step;
    }
  }
  requests.clear();
  std::lock_guard lock(impl_->mutex);
  return impl_->snapshot;
}

}  // namespace cdp::client
