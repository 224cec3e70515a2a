#pragma once
// What every session of one server shares: the maps (each environment built once, on first use,
// and shared read-only by its rooms), the rooms by code, the session log, the worker pool the
// seekers plan on, the inspector token and the limits. Thread-safe.

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/thread_pool.hpp>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "cdp/inference/environment.hpp"
#include "cdp/planning/seekers.hpp"
#include "connection_slot.hpp"
#include "log_writer.hpp"
#include "session_names.hpp"
#include "step_stats.hpp"

namespace cdp::server {

class Room;
class LogHold;
class StudyRunner;

// A random token of 32 hex digits from std::random_device: the inspector's, a hider's resume token.
std::string generate_token();

struct Limits {
  std::size_t max_message_bytes = 16 * 1024;  // per WebSocket message
  double messages_per_second = 20;            // the token bucket's rate ...
  double burst = 40;                          // ... and its size
  int max_drops = 100;                        // drops in one window that close the connection
  std::chrono::milliseconds drop_window{5000};
  std::size_t max_queue = 1024;  // queued outgoing messages before a slow client is closed
  std::size_t max_http_body = 64 * 1024;
  std::size_t max_http_header = 8 * 1024;  // the request line and the headers together
  std::chrono::seconds http_timeout{30};
  std::optional<std::chrono::milliseconds> ws_handshake_timeout;  // default: timeout::suggested
  std::optional<std::chrono::milliseconds> ws_idle_timeout;       // default: timeout::suggested
  // How long a room waits, paused, for a hider who disconnected mid-game to rejoin with its
  // resume token; after that the session ends as abandoned.
  std::chrono::milliseconds resume_window{60'000};
  // How long an ended room stays (for a late spectator or inspector to see the outcome, for the
  // lobby's list) before it is removed and its memory freed; its session stays in the log.
  std::chrono::milliseconds ended_room_retention{10 * 60'000};
  // How long a room made for a person stays listed and joinable while no hider has joined it.
  // Long enough for a researcher who makes the room before the participant arrives; rooms that
  // are never played do not pile up.
  std::chrono::milliseconds waiting_room_expiry{60 * 60'000};
  // Rooms held at once (waiting, running, paused and ended ones not yet removed); one more is
  // refused 503 "server_busy". About 30 KB each while waiting.
  std::size_t max_rooms = 1000;
  // Connections open at once (HTTP and WebSocket); one more is answered 503 "server_busy" and
  // closed. Sized for a lab: a few rooms, their spectators and inspectors, and the lobby's pages.
  std::size_t max_connections = 512;
  // What one address may open and ask (rate_limits.hpp): connections at once, and a bucket of
  // HTTP requests and WebSocket messages together, shared by all its connections and kept while
  // it refills, so that a client that reconnects gets no fresh burst. Over them: 503 server_busy
  // for a connection, 429 or `rate_limited` for a request. Sized for a lab where a few people
  // may share one address behind a router.
  AddressLimits per_address;
  // After a failed accept (most often out of file descriptors, which stays so until a connection
  // closes) the listener waits before it tries again: the first wait, doubled on every failure in
  // a row up to the longest. And it logs accept errors (and refusals at the cap) at most once per
  // interval, with how many there were.
  std::chrono::milliseconds accept_retry_first{10};
  std::chrono::milliseconds accept_retry_max{1000};
  std::chrono::milliseconds accept_log_interval{5000};
};

struct ServerConfig {
  std::string bind = "127.0.0.1";
  unsigned short port = 8080;  // 0: an ephemeral port (see Server::port)
  std::filesystem::path maps_dir;
  std::filesystem::path db = "sessions.sqlite";
  // The operator's token: it makes rooms (POST /api/rooms) and opens the inspector. Empty: one is
  // generated.
  std::string inspector_token;
  std::optional<std::filesystem::path> web_root;
  // Network threads, each with its own io_context. One by default: on the project's 2-core
  // machines a second one measured worse tails at 1000-3000 rooms (docs/performance.md), for the
  // planners and the log's writer use the other core; more cores, more threads.
  int io_threads = 1;
  int planner_threads = 2;
  Limits limits;
  SeekerConfig seeker;  // the seeker's settings in every room (method aside)
  // A human-subject study to run (docs/study.md), checked against the maps at the start.
  std::optional<std::filesystem::path> study;
};

class ServerState : public std::enable_shared_from_this<ServerState> {
 public:
  // Loads the maps (a bad file is logged and skipped), opens the session log and, when no other
  // cdp-server is using the log, closes the sessions an interrupted run left open (the rule is in
  // server_state.cpp); throws std::runtime_error when the maps folder holds no map or the log
  // cannot be opened.
  // The rooms and the connections are spread over `contexts`, one per network thread (each new
  // one on the next context in turn, where it stays): a room and its connections never share a
  // scheduler's lock with the other thread's. One context serves everything on it.
  ServerState(std::vector<boost::asio::io_context*> contexts, ServerConfig config);
  ServerState(boost::asio::io_context& ioc, ServerConfig config)
      : ServerState(std::vector<boost::asio::io_context*>{&ioc}, std::move(config)) {}
  ~ServerState();
  ServerState(const ServerState&) = delete;
  ServerState& operator=(const ServerState&) = delete;

  const ServerConfig& config() const { return config_; }
  const Limits& limits() const { return config_.limits; }
  const std::string& inspector_token() const { return config_.inspector_token; }
  bool inspector_token_matches(std::string_view token) const;

  // GET /api/maps, GET /api/rooms and GET /api/stats.
  nlohmann::json maps_json() const;
  // Also sweeps the ended rooms past their retention. The seekers' methods only for the
  // operator: a participant who opens the list must not learn their condition.
  nlohmann::json rooms_json(bool with_methods);
  nlohmann::json stats_json();

  // POST /api/rooms: checks the map and the strategy, builds the map's environment if it is the
  // first room on it, makes and starts the room. At limits().max_rooms it refuses with
  // ServerBusy. Whether the caller may make rooms (the operator token) is the caller's check.
  // A study's trial room logs its sessions with the study's name and the trial's number.
  Parsed<std::shared_ptr<Room>> create_room(const RoomRequest& request,
                                            const std::string& study = "",
                                            std::optional<int> trial = std::nullopt);
  // The hiding spots' names of a map (its strategies, in the belief's order), none without it.
  std::optional<std::vector<std::string>> map_strategies(const std::string& name) const;
  // The study this server runs, or null.
  StudyRunner* study() { return study_.get(); }
  std::shared_ptr<Room> find_room(const std::string& code) const;
  // The context for a new room or connection: the next in turn (any thread).
  boost::asio::io_context& next_context();

  // A slot for a new connection from `address`, or ServerBusy saying why not: limits()
  // .max_connections are open already, or per_address.max_connections from that address.
  Parsed<ConnectionSlot> open_connection(const boost::asio::ip::address& address);
  std::size_t open_connections() const { return connections_->load(); }

  StepStats& stats() { return *stats_; }
  SessionLog& log() { return *log_; }
  std::shared_ptr<SessionLog> log_ptr() { return log_; }
  boost::asio::thread_pool& planners() { return planners_; }
  // Waits for the planners' work in flight; call after the io_context stopped.
  void stop_planners();
  // Ends every session in progress as abandoned and writes everything queued for the log; call
  // after stop_planners().
  void end_sessions();

 private:
  struct MapEntry {
    std::filesystem::path file;
    Map map;
    std::shared_ptr<const Environment> env;  // built on first use
  };
  std::shared_ptr<const Environment> environment(const std::string& name);
  std::string new_code();
  // Removes the rooms that ended longer ago than the retention, and those that waited for their
  // hider longer than the expiry; called with mutex_ held, on every room listing and creation,
  // so that a server that runs for weeks keeps only live rooms. Connections already in a removed
  // room stay in it until they leave; nobody new can join it.
  void sweep_rooms();
  // Whether a room is still kept: not ended longer ago than the retention, nor waiting for its
  // first hider longer than the expiry.
  enum class Keeping { Kept, EndedLongAgo, NobodyJoined };
  Keeping keeping(const Room& room, std::chrono::steady_clock::time_point now) const;

  std::vector<boost::asio::io_context*> contexts_;
  std::atomic<std::size_t> next_context_{0};
  ServerConfig config_;
  // Declared before the log, so that it is let go only after this server's log is closed.
  std::unique_ptr<LogHold> hold_;
  std::shared_ptr<SessionLog> log_;
  std::shared_ptr<LogWriter> writer_;  // every room's writes to log_
  std::shared_ptr<StepStats> stats_ = std::make_shared<StepStats>();
  boost::asio::thread_pool planners_;
  mutable std::mutex mutex_;
  std::map<std::string, MapEntry> maps_;
  std::map<std::string, std::shared_ptr<Room>> rooms_;
  std::mutex env_mutex_;
  std::mt19937_64 code_rng_;
  std::shared_ptr<std::atomic<std::size_t>> connections_ =
      std::make_shared<std::atomic<std::size_t>>(0);
  AddressBook addresses_{config_.limits.per_address};
  std::unique_ptr<StudyRunner> study_;  // after everything it uses
};

}  // namespace cdp::server
