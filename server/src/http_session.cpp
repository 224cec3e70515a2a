#include "http_session.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <nlohmann/json.hpp>

#include "percent_decode.hpp"
#include "room.hpp"
#include "server_state.hpp"
#include "session_names.hpp"
#include "study_runner.hpp"
#include "websocket_session.hpp"

namespace cdp::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

bool under(const fs::path& root, const fs::path& p) {
  auto r = root.begin();
  auto q = p.begin();
  for (; r != root.end(); ++r, ++q) {
    if (r->empty()) continue;  // a trailing separator
    if (q == p.end() || *r != *q) return false;
  }
  return true;
}

const char* mime_type(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".html" || ext == ".htm") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".wasm") return "application/wasm";
  // The web client's fonts and sound cues (assets/), bundled by Vite.
  if (ext == ".ttf") return "font/ttf";
  if (ext == ".woff2") return "font/woff2";
  if (ext == ".wav") return "audio/wav";
  if (ext == ".txt" || ext == ".md") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

http::response<http::string_body> json_response(const http::request<http::string_body>& req,
                                                http::status status, const json& body) {
  http::response<http::string_body> res{status, req.version()};
  res.set(http::field::server, "cdp-server");
  res.set(http::field::content_type, "application/json");
  res.set(http::field::cache_control, "no-store");
  res.keep_alive(req.keep_alive());
  res.body() = body.dump();
  res.prepare_payload();
  return res;
}

http::response<http::string_body> error_response(const http::request<http::string_body>& req,
                                                 http::status status, ErrorCode code,
                                                 std::string message) {
  return json_response(req, status, error_message(code, std::move(message)));
}

// The answer to a request that could not be read, or nothing when there is nobody to answer (the
// client went away, or was silent past the deadline). The parser stops at the first fault, so the
// rest of the connection cannot be read either: the answer closes it.
struct ReadRefusal {
  http::status status;
  std::string message;
};
std::optional<ReadRefusal> read_refusal(beast::error_code ec, const Limits& limits) {
  if (ec == http::error::body_limit)
    return ReadRefusal{
        http::status::payload_too_large,
        "the request body is over " + std::to_string(limits.max_http_body) + " bytes"};
  if (ec == http::error::header_limit)
    return ReadRefusal{http::status::request_header_fields_too_large,
                       "the request line and headers are over " +
                           std::to_string(limits.max_http_header) + " bytes"};
  // Every other fault of Beast's parser is in what the client sent: a bad request line, header,
  // Content-Length or chunk. The ends of a connection (end_of_stream, partial_message,
  // short_read) are not faults of the request and get no answer.
  const bool ended = ec == http::error::end_of_stream || ec == http::error::partial_message ||
                     ec == http::error::short_read;
  if (ec.category() == http::make_error_code(http::error::bad_method).category() && !ended)
    return ReadRefusal{http::status::bad_request, "the request could not be read: " + ec.message()};
  return std::nullopt;
}

// Does the request carry the operator token, as "Authorization: Bearer TOKEN"?
bool operator_authorized(const http::request<http::string_body>& req, const ServerState& state) {
  const auto it = req.find(http::field::authorization);
  if (it == req.end()) return false;
  const beast::string_view value = it->value();
  constexpr beast::string_view kScheme = "Bearer ";  // the scheme's name is case-blind (RFC 9110)
  if (value.size() <= kScheme.size() || !beast::iequals(value.substr(0, kScheme.size()), kScheme))
    return false;
  const beast::string_view token = value.substr(kScheme.size());
  return state.inspector_token_matches(std::string_view(token.data(), token.size()));
}

bool expected_end(beast::error_code ec) {
  return ec == http::error::end_of_stream || ec == net::error::operation_aborted ||
         ec == beast::error::timeout || ec == net::error::connection_reset || ec == net::error::eof;
}

// After an answer that closes a connection, shut for sending: what the client still sends is read
// and dropped until it closes too, or the stream's deadline. Closing with unread bytes would send
// a reset, which can make the client lose the answer before it reads it. `owner` owns `stream`.
void read_and_drop(
    beast::tcp_stream& stream, std::shared_ptr<void> owner,
    std::shared_ptr<std::array<char, 4096>> scratch = std::make_shared<std::array<char, 4096>>()) {
  auto& buffer = *scratch;
  stream.async_read_some(net::buffer(buffer),
                         [&stream, owner = std::move(owner), scratch = std::move(scratch)](
                             beast::error_code ec, std::size_t) mutable {
                           if (!ec) read_and_drop(stream, std::move(owner), std::move(scratch));
                         });
}

// The answer to a connection over the limit. The request is not read: the answer is the same
// whatever it asks, and reading it would hold the descriptor for as long as the client takes.
class BusyRefusal : public std::enable_shared_from_this<BusyRefusal> {
 public:
  BusyRefusal(net::ip::tcp::socket&& socket, std::string message) : stream_(std::move(socket)) {
    res_.result(http::status::service_unavailable);
    res_.version(11);
    res_.set(http::field::server, "cdp-server");
    res_.set(http::field::content_type, "application/json");
    res_.set(http::field::cache_control, "no-store");
    res_.set(http::field::retry_after, "1");
    res_.keep_alive(false);
    res_.body() = error_message(ErrorCode::ServerBusy, std::move(message)).dump();
    res_.prepare_payload();
  }

  void run() {
    // One deadline for the answer and the drain: a client that neither reads nor closes holds
    // the descriptor no longer than this.
    stream_.expires_after(std::chrono::seconds(2));
    http::async_write(stream_, res_,
                      beast::bind_front_handler(&BusyRefusal::on_write, shared_from_this()));
  }

 private:
  void on_write(beast::error_code ec, std::size_t) {
    if (ec) return;  // the socket closes with this object
    stream_.socket().shutdown(net::ip::tcp::socket::shutdown_send, ec);
    read_and_drop(stream_, shared_from_this());
  }

  beast::tcp_stream stream_;
  http::response<http::string_body> res_;
};

}  // namespace

void refuse_busy(net::ip::tcp::socket&& socket, std::string message) {
  std::make_shared<BusyRefusal>(std::move(socket), std::move(message))->run();
}

std::optional<fs::path> resolve_static_path(const fs::path& root, std::string_view target) {
  const std::string_view path = target.substr(0, target.find_first_of("?#"));
  if (path.empty() || path.front() != '/') return std::nullopt;
  const auto decoded = percent_decode(path);
  if (!decoded) return std::nullopt;
  if (decoded->find('\0') != std::string::npos || decoded->find('\\') != std::string::npos)
    return std::nullopt;
  std::string_view rest = *decoded;
  fs::path relative;
  while (!rest.empty()) {
    const auto slash = rest.find('/');
    const std::string_view segment = rest.substr(0, slash);
    rest = slash == std::string_view::npos ? std::string_view{} : rest.substr(slash + 1);
    if (segment.empty() || segment == ".") continue;
    if (segment == "..") return std::nullopt;
    relative /= std::string(segment);
  }
  std::error_code ec;
  const fs::path canonical_root = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  fs::path p = canonical_root / relative;
  if (fs::is_directory(p, ec)) p /= "index.html";
  const fs::path real = fs::canonical(p, ec);  // the file must exist; links are followed
  if (ec || !under(canonical_root, real) || !fs::is_regular_file(real, ec)) return std::nullopt;
  return real;
}

HttpSession::HttpSession(net::ip::tcp::socket&& socket, std::shared_ptr<ServerState> state,
                         ConnectionSlot slot)
    : stream_(std::move(socket)), state_(std::move(state)), slot_(std::move(slot)) {}

void HttpSession::run() { do_read(); }

void HttpSession::do_read() {
  parser_.emplace();
  parser_->body_limit(state_->limits().max_http_body);
  parser_->header_limit(static_cast<std::uint32_t>(state_->limits().max_http_header));
  stream_.expires_after(state_->limits().http_timeout);
  http::async_read(stream_, buffer_, *parser_,
                   beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
}

void HttpSession::on_read(beast::error_code ec, std::size_t) {
  if (ec == http::error::end_of_stream) {
    stream_.socket().shutdown(net::ip::tcp::socket::shutdown_send, ec);
    return;
  }
  if (ec) {
    if (auto refusal = read_refusal(ec, state_->limits())) {
      spdlog::debug("http: refused: {}", refusal->message);
      http::request<http::string_body> req;
      req.keep_alive(false);  // what follows cannot be read: close after the answer
      return send(
          error_response(req, refusal->status, ErrorCode::BadRequest, std::move(refusal->message)));
    }
    if (!expected_end(ec)) spdlog::info("http: read: {}", ec.message());
    return;
  }
  // Every request, a WebSocket upgrade too, draws on the address's bucket.
  if (!slot_.take_request()) {
    auto res =
        error_response(parser_->get(), http::status::too_many_requests, ErrorCode::RateLimited,
                       "too many requests from your address; try again in a second");
    res.set(http::field::retry_after, "1");
    return send(std::move(res));
  }
  if (websocket::is_upgrade(parser_->get())) {
    auto req = parser_->release();
    const std::string_view target(req.target().data(), req.target().size());
    if (target.substr(0, target.find('?')) != "/ws") {
      return send(error_response(req, http::status::not_found, ErrorCode::NotFound,
                                 "the WebSocket is at /ws"));
    }
    std::make_shared<WebsocketSession>(stream_.release_socket(), state_, std::move(slot_))
        ->run(std::move(req));
    return;
  }
  handle(parser_->release());
}

void HttpSession::handle(http::request<http::string_body>&& req) {
  const std::string target(req.target());
  const std::string path = target.substr(0, target.find('?'));
  const auto method = req.method();
  spdlog::debug("http: {} {}", std::string(req.method_string()), target);

  if (path == "/healthz") {
    if (method != http::verb::get && method != http::verb::head) {
      return send(
          error_response(req, http::status::method_not_allowed, ErrorCode::BadRequest, "use GET"));
    }
    return send(
        json_response(req, http::status::ok, {{"status", "ok"}, {"protocol", kProtocolVersion}}));
  }
  if (path == "/api/maps") {
    if (method != http::verb::get)
      return send(
          error_response(req, http::status::method_not_allowed, ErrorCode::BadRequest, "use GET"));
    return send(json_response(req, http::status::ok, state_->maps_json()));
  }
  if (path == "/api/stats") {
    if (method != http::verb::get)
      return send(
          error_response(req, http::status::method_not_allowed, ErrorCode::BadRequest, "use GET"));
    return send(json_response(req, http::status::ok, state_->stats_json()));
  }
  if (path == "/api/rooms") {
    if (method == http::verb::get) {
      const bool with_methods = operator_authorized(req, *state_);
      return send(json_response(req, http::status::ok, state_->rooms_json(with_methods)));
    }
    if (method != http::verb::post) {
      return send(error_response(req, http::status::method_not_allowed, ErrorCode::BadRequest,
                                 "use GET or POST"));
    }
    if (!operator_authorized(req, *state_)) {
      auto res = error_response(req, http::status::unauthorized, ErrorCode::Unauthorized,
                                "making a room needs the operator token: send the header "
                                "\"Authorization: Bearer TOKEN\"");
      res.set(http::field::www_authenticate, "Bearer");
      return send(std::move(res));
    }
    const auto request = parse_room_request(req.body());
    if (!request)
      return send(json_response(req, http::status::bad_request, error_message(request.error())));
    const auto room = state_->create_room(request.value());
    if (!room) {
      const auto status = room.error().code == ErrorCode::ServerBusy
                              ? http::status::service_unavailable
                              : http::status::bad_request;
      return send(json_response(req, status, error_message(room.error())));
    }
    const RoomSetup& setup = room.value()->setup();
    const RoomInfo info{setup.code, setup.request, setup.strategy_name, setup.seed,
                        seeker_settings_of(setup.seeker)};
    return send(json_response(req, http::status::created, to_json(info)));
  }
  if (path == "/api/study" || path.rfind("/api/study/", 0) == 0) return answer_study(req, path);
  if (path.rfind("/api/", 0) == 0 || path == "/ws") {
    return send(error_response(req, http::status::not_found, ErrorCode::NotFound,
                               "no such endpoint: " + path));
  }

  // A static file of the web client.
  if (method != http::verb::get && method != http::verb::head) {
    return send(
        error_response(req, http::status::method_not_allowed, ErrorCode::BadRequest, "use GET"));
  }
  const auto& root = state_->config().web_root;
  const auto file = root ? resolve_static_path(*root, target) : std::nullopt;
  if (!file)
    return send(error_response(req, http::status::not_found, ErrorCode::NotFound, "not found"));
  http::file_body::value_type body;
  beast::error_code ec;
  body.open(file->c_str(), beast::file_mode::scan, ec);
  if (ec)
    return send(error_response(req, http::status::not_found, ErrorCode::NotFound, "not found"));
  const auto size = body.size();
  if (method == http::verb::head) {
    http::response<http::empty_body> res{http::status::ok, req.version()};
    res.set(http::field::server, "cdp-server");
    res.set(http::field::content_type, mime_type(*file));
    res.content_length(size);
    res.keep_alive(req.keep_alive());
    return send(std::move(res));
  }
  http::response<http::file_body> res{std::piecewise_construct, std::make_tuple(std::move(body)),
                                      std::make_tuple(http::status::ok, req.version())};
  res.set(http::field::server, "cdp-server");
  res.set(http::field::content_type, mime_type(*file));
  res.content_length(size);
  res.keep_alive(req.keep_alive());
  return send(std::move(res));
}

void HttpSession::answer_study(const http::request<http::string_body>& req,
                               const std::string& path) {
  StudyRunner* study = state_->study();
  if (!study)
    return send(error_response(req, http::status::not_found, ErrorCode::NotFound,
                               "this server runs no study (start it with --study FILE)"));
  if (!percent_decode(path))
    return send(error_response(req, http::status::bad_request, ErrorCode::BadRequest,
                               "the address has a bad percent escape"));
  const std::string target(req.target());
  const auto q = target.find('?');
  const std::string query = q == std::string::npos ? "" : target.substr(q + 1);
  // As sent: the study splits it at its slashes before it decodes a participant's ID.
  const auto answer = study->handle(std::string(req.method_string()), path, query, req.body(),
                                    operator_authorized(req, *state_));
  if (!answer.text)
    return send(json_response(req, static_cast<http::status>(answer.status), answer.body));
  // A download: the export's table as a file.
  http::response<http::string_body> res{static_cast<http::status>(answer.status), req.version()};
  res.set(http::field::server, "cdp-server");
  res.set(http::field::content_type, answer.content_type);
  res.set(http::field::cache_control, "no-store");
  res.set(http::field::content_disposition, "attachment; filename=\"" + answer.filename + "\"");
  res.keep_alive(req.keep_alive());
  res.body() = *answer.text;
  res.prepare_payload();
  return send(std::move(res));
}

template <typename Body>
void HttpSession::send(http::response<Body>&& res) {
  auto sp = std::make_shared<http::response<Body>>(std::move(res));
  response_ = sp;
  http::async_write(
      stream_, *sp,
      beast::bind_front_handler(&HttpSession::on_write, shared_from_this(), sp->need_eof()));
}

void HttpSession::on_write(bool close, beast::error_code ec, std::size_t) {
  if (ec) {
    if (!expected_end(ec)) spdlog::info("http: write: {}", ec.message());
    return;
  }
  response_.reset();
  if (close) {
    stream_.socket().shutdown(net::ip::tcp::socket::shutdown_send, ec);
    stream_.expires_after(std::chrono::seconds(2));  // the drain's deadline
    return read_and_drop(stream_, shared_from_this());
  }
  do_read();
}

}  // namespace cdp::server
