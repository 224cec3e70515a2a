#pragma once
// One HTTP connection (Beast's chat-multi shape): reads requests one at a time, answers the REST
// API and the web client's static files, and hands a WebSocket upgrade at /ws to a
// WebsocketSession.
//
//   GET  /healthz      {"status":"ok"}
//   GET  /api/maps     the maps: names, sizes, strategies
//   GET  /api/rooms    the rooms and their status
//   POST /api/rooms    make a room (RoomRequest as JSON); 201 with the room, 400 with an error
//   GET  /api/stats    how promptly the timed steps were broadcast (StepStats), rooms by status
//   GET|POST /api/study/...  the study's participants' flow and status (docs/study.md)
//   GET  /ws           the WebSocket (docs/protocol.md)
//   GET  anything else a file under the web root (index.html for a folder), else 404

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "connection_slot.hpp"

namespace cdp::server {

class ServerState;

// The file a request target names under `root`, or nullopt when it names none: the target's
// path is percent-decoded, a ".." segment (or a NUL, a backslash, a bad escape) is refused, a
// folder means its index.html, and the canonical path must lie under the canonical root (so a
// symbolic link out of the root is refused too). The file must exist and be a regular file.
std::optional<std::filesystem::path> resolve_static_path(const std::filesystem::path& root,
                                                         std::string_view target);

// Answers a connection the server has no room for (Limits::max_connections are open, or as many
// as one address may): 503 with the error body "server_busy" and `message`, written at once
// without reading the request, then closes it. It holds no ConnectionSlot, and its descriptor
// for a few seconds at most.
void refuse_busy(boost::asio::ip::tcp::socket&& socket, std::string message);

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(boost::asio::ip::tcp::socket&& socket, std::shared_ptr<ServerState> state,
              ConnectionSlot slot);
  void run();

 private:
  void do_read();
  void on_read(boost::beast::error_code ec, std::size_t bytes);
  void handle(boost::beast::http::request<boost::beast::http::string_body>&& req);
  // /api/study...: the study's answers (study_runner.hpp), 404 when the server runs none.
  void answer_study(const boost::beast::http::request<boost::beast::http::string_body>& req,
                    const std::string& path);
  template <typename Body>
  void send(boost::beast::http::response<Body>&& res);
  void on_write(bool close, boost::beast::error_code ec, std::size_t bytes);

  boost::beast::tcp_stream stream_;
  boost::beast::flat_buffer buffer_;
  std::shared_ptr<ServerState> state_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> parser_;
  std::shared_ptr<void> response_;  // the response being written, kept alive until written
  ConnectionSlot slot_;             // handed on to the WebSocket session on an upgrade
};

}  // namespace cdp::server
