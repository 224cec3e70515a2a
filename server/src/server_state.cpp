#include "server_state.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "cdp/io/map_file.hpp"
#include "room.hpp"
#include "study_runner.hpp"

namespace cdp::server {

namespace net = boost::asio;
using nlohmann::json;

std::string generate_token() {
  std::random_device rd;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string token;
  for (int i = 0; i < 32; ++i) token += kHex[rd() % 16];
  return token;
}

// Which server may close the sessions a crash left open. A session still open in the log is
// either being played by a live server or was left by one that died (kill -9, a crash, a power
// cut); the log cannot tell which, since it does not record which server writes a session. So
// every cdp-server holds a lock beside its log, <db>-server-lock, shared, for as long as it runs
// (several servers may write one log). At its start, before it opens a room, a server asks for
// the lock exclusive without waiting: it gets it only when no other live server holds the log,
// and then every open session was left by a run that is gone, and it closes them
// (SessionLog::close_interrupted). When another server holds the lock nothing is closed; what a
// dead run left open is closed at the next start that finds no other server. The kernel lets go
// of a dead process's lock, so a kill -9 leaves no stale lock behind, and the file stays (removing
// it could let two servers lock two different files of one name).
//
// flock(2), not fcntl: a POSIX lock belongs to the process and goes when any descriptor of its
// file is closed, and flock's locks are held per open file, so two servers in one process (the
// tests) exclude each other as two processes do. A lock on one machine is enough: SQLite's WAL,
// which the log uses, works only with every connection on one machine. And a file of its own,
// not the log: SQLite locks the log's bytes itself.
//
// Going from exclusive to shared is not atomic with flock: a server starting in between may get
// the exclusive lock, but finds nothing to close (this one closed it all), and this one opens no
// room before its shared lock is granted, which waits until the other's exclusive hold ends.
class LogHold {
 public:
  explicit LogHold(const std::filesystem::path& db)
      : file_(db.string() + "-server-lock"),
        fd_(::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ < 0) fail("cannot open");
  }
  ~LogHold() { ::close(fd_); }  // lets go of the lock
  LogHold(const LogHold&) = delete;
  LogHold& operator=(const LogHold&) = delete;

  // True when no other server holds the log; this one then holds it alone.
  bool try_exclusive() {
    if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return true;
    if (errno == EWOULDBLOCK) return false;
    fail("cannot lock");
  }
  // Holds it shared, as every running server does; waits while another is starting up.
  void share() {
    while (::flock(fd_, LOCK_SH) != 0) {
      if (errno != EINTR) fail("cannot lock");
    }
  }

 private:
  [[noreturn]] void fail(const char* what) const {
    throw std::runtime_error(std::string(what) + " " + file_ +
                             ", the session log's lock: " + std::strerror(errno));
  }
  std::string file_;
  int fd_;
};

ServerState::ServerState(std::vector<net::io_context*> contexts, ServerConfig config)
    : contexts_(std::move(contexts)),
      config_(std::move(config)),
      planners_(static_cast<std::size_t>(std::max(1, config_.planner_threads))),
      code_rng_(std::random_device{}()) {
  for (const auto& file : list_map_files(config_.maps_dir)) {
    try {
      Map map = load_map_file(file);
      const std::string name = map.name;
      maps_.emplace(name, MapEntry{file, std::move(map), nullptr});
    } catch (const std::exception& e) {
      spdlog::error("map {} skipped: {}", file.string(), e.what());
    }
  }
  if (maps_.empty())
    throw std::runtime_error("no map could be loaded from " + config_.maps_dir.string());
  log_ = std::make_shared<SessionLog>(config_.db);
  spdlog::info("{} maps from {}; session log {}", maps_.size(), config_.maps_dir.string(),
               config_.db.string());
  hold_ = std::make_unique<LogHold>(config_.db);
  if (hold_->try_exclusive()) {
    if (const int closed = log_->close_interrupted(); closed > 0)
      spdlog::warn("session log: closed {} sessions left open by an interrupted run", closed);
  } else {
    spdlog::info(
        "session log: another cdp-server is using {}; the sessions left open in it are not closed",
        config_.db.string());
  }
  hold_->share();
  writer_ = std::make_shared<LogWriter>(log_);
  if (config_.study) {
    auto plan = session::load_study_plan(*config_.study);
    session::check_study_maps(
        plan, [this](const std::string& m) { return map_strategies(m); }, config_.study->string());
    study_ = std::make_unique<StudyRunner>(std::move(plan), *this, config_.db);
    spdlog::info("study {}: {} conditions, {} trials each, from {}", study_->plan().name,
                 study_->plan().conditions.size(),
                 study_->plan().conditions.size() *
                     static_cast<std::size_t>(study_->plan().trials_per_condition),
                 config_.study->string());
  }
}

ServerState::~ServerState() { stop_planners(); }

void ServerState::stop_planners() {
  planners_.stop();
  planners_.join();
}

void ServerState::end_sessions() {
  std::vector<std::shared_ptr<Room>> rooms;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [code, room] : rooms_) rooms.push_back(room);
  }
  for (const auto& room : rooms) room->end_at_shutdown();
  writer_->stop();
}

bool ServerState::inspector_token_matches(std::string_view token) const {
  const std::string& want = config_.inspector_token;
  if (want.empty() || token.size() != want.size()) return false;
  unsigned char diff = 0;  // the same time whatever the first wrong character
  for (std::size_t i = 0; i < want.size(); ++i)
    diff |= static_cast<unsigned char>(want[i] ^ token[i]);
  return diff == 0;
}

json ServerState::maps_json() const {
  std::lock_guard lock(mutex_);
  json out = json::array();
  for (const auto& [name, entry] : maps_) out.push_back(map_summary_json(entry.map));
  return out;
}

ServerState::Keeping ServerState::keeping(const Room& room,
                                          std::chrono::steady_clock::time_point now) const {
  const RoomSummary summary = room.summary();
  if (summary.ended_at)
    return now - *summary.ended_at >= config_.limits.ended_room_retention ? Keeping::EndedLongAgo
                                                                          : Keeping::Kept;
  const bool expired = summary.status == room_status_name(RoomStatus::Waiting) &&
                       now - room.setup().created_at >= config_.limits.waiting_room_expiry;
  return expired ? Keeping::NobodyJoined : Keeping::Kept;
}

void ServerState::sweep_rooms() {
  const auto now = std::chrono::steady_clock::now();
  const auto removed = std::erase_if(rooms_, [&](const auto& entry) {
    const Keeping k = keeping(*entry.second, now);
    if (k == Keeping::NobodyJoined)
      spdlog::info(
          "room {}: no hider joined in {} s; removed", entry.first,
          std::chrono::duration_cast<std::chrono::seconds>(config_.limits.waiting_room_expiry)
              .count());
    return k != Keeping::Kept;
  });
  if (removed > 0) spdlog::debug("{} rooms removed", removed);
}

std::optional<std::vector<std::string>> ServerState::map_strategies(const std::string& name) const {
  std::lock_guard lock(mutex_);
  const auto it = maps_.find(name);
  if (it == maps_.end()) return std::nullopt;
  return map_summary_json(it->second.map).at("strategies").get<std::vector<std::string>>();
}

json ServerState::rooms_json(bool with_methods) {
  std::vector<std::shared_ptr<Room>> rooms;
  {
    std::lock_guard lock(mutex_);
    sweep_rooms();
    for (const auto& [code, room] : rooms_) rooms.push_back(room);
  }
  json out = json::array();
  for (const auto& room : rooms) {
    json listing = to_json(RoomListing(room->summary()));
    if (!with_methods) listing.erase("method");
    out.push_back(std::move(listing));
  }
  return out;
}

json ServerState::stats_json() {
  std::map<std::string, int> by_status;
  {
    std::lock_guard lock(mutex_);
    sweep_rooms();
    for (const auto& [code, room] : rooms_) ++by_status[room->summary().status];
  }
  return {{"timed_steps", stats_->summary()}, {"rooms", by_status}, {"log", writer_->stats()}};
}

std::shared_ptr<const Environment> ServerState::environment(const std::string& name) {
  std::lock_guard env_lock(env_mutex_);  // one build at a time; the rooms map stays free meanwhile
  const MapEntry* entry = nullptr;
  {
    std::lock_guard lock(mutex_);
    const auto it = maps_.find(name);
    if (it == maps_.end()) return nullptr;
    if (it->second.env) return it->second.env;
    entry = &it->second;
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto env = Environment::build(entry->map);
  spdlog::info(
      "map {}: world, policy bank and CDP map built in {:.0f} ms", name,
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  std::lock_guard lock(mutex_);
  maps_.at(name).env = env;
  return env;
}

std::string ServerState::new_code() {
  // Letters that cannot be misread for one another when said aloud or written down.
  static constexpr std::string_view kLetters = "ABCDEFGHJKLMNPQRSTUVWXYZ";
  for (;;) {
    std::string code;
    for (int i = 0; i < 5; ++i) code += kLetters[code_rng_() % kLetters.size()];
    if (!rooms_.contains(code)) return code;
  }
}

Parsed<std::shared_ptr<Room>> ServerState::create_room(const RoomRequest& request,
                                                       const std::string& study,
                                                       std::optional<int> trial) {
  {
    std::lock_guard lock(mutex_);
    if (!maps_.contains(request.map)) {
      std::string names;
      for (const auto& [name, entry] : maps_) names += (names.empty() ? "" : ", ") + name;
      return ProtocolError{ErrorCode::UnknownMap,
                           "there is no map \"" + request.map + "\" (maps: " + names + ")"};
    }
  }
  auto env = environment(request.map);
  RoomSetup setup;
  setup.request = request;
  // No step limit asked for: the map's own (an imported building's fits its size), else 100.
  if (request.step_limit < 1)
    setup.request.step_limit = env->world->map().step_limit.value_or(kPaperStepLimit);
  if (!request.strategy.empty()) {
    try {
      setup.strategy = find_strategy(*env->world, request.strategy);
      setup.strategy_name = env->bank->strategy(setup.strategy).name();
    } catch (const std::invalid_argument& e) {
      return ProtocolError{ErrorCode::BadField, std::string("field \"strategy\": ") + e.what()};
    }
  }
  setup.seed = request.seed ? *request.seed
                            : (static_cast<std::uint64_t>(std::random_device{}()) << 32) ^
                                  std::random_device{}();
  setup.seeker = config_.seeker;
  apply_seeker_settings(request.seeker, setup.seeker);
  apply_method(request.method, setup.seeker);  // the protocol accepted only known methods
  setup.resume_window = config_.limits.resume_window;
  setup.study = study;
  setup.trial = trial;
  std::shared_ptr<Room> room;
  {
    std::lock_guard lock(mutex_);
    sweep_rooms();
    if (rooms_.size() >= config_.limits.max_rooms) {
      return ProtocolError{ErrorCode::ServerBusy,
                           "the server holds " + std::to_string(rooms_.size()) +
                               " rooms, as many as it takes; try again once one has ended"};
    }
    setup.code = new_code();
    setup.created_at = std::chrono::steady_clock::now();
    try {
      room = std::make_shared<Room>(next_context(), planners_, env, writer_, stats_, setup);
    } catch (const std::exception& e) {
      return ProtocolError{ErrorCode::BadField,
                           std::string("the room could not be made: ") + e.what()};
    }
    rooms_.emplace(setup.code, room);
  }
  spdlog::info("room {} made: map {}, method {}, {} hider, seed {}{}", setup.code, request.map,
               request.method, hider_kind_name(request.hider), setup.seed,
               request.seed ? "" : " (drawn)");
  room->start();
  return room;
}

net::io_context& ServerState::next_context() {
  return *contexts_[next_context_.fetch_add(1, std::memory_order_relaxed) % contexts_.size()];
}

std::shared_ptr<Room> ServerState::find_room(const std::string& code) const {
  std::lock_guard lock(mutex_);
  const auto it = rooms_.find(code);
  // A room past its keeping is gone, though no listing or creation has swept it yet.
  if (it == rooms_.end() || keeping(*it->second, std::chrono::steady_clock::now()) != Keeping::Kept)
    return nullptr;
  return it->second;
}

Parsed<ConnectionSlot> ServerState::open_connection(const boost::asio::ip::address& address) {
  std::size_t open = connections_->load();
  do {
    if (open >= config_.limits.max_connections) {
      return ProtocolError{ErrorCode::ServerBusy,
                           "the server has " + std::to_string(config_.limits.max_connections) +
                               " connections open, as many as it takes; try again shortly"};
    }
  } while (!connections_->compare_exchange_weak(open, open + 1));
  auto per_address = addresses_.open(address);
  if (!per_address) {
    connections_->fetch_sub(1);
    return ProtocolError{ErrorCode::ServerBusy,
                         "your address has " +
                             std::to_string(config_.limits.per_address.max_connections) +
                             " connections open, as many as one address may; close one"};
  }
  return ConnectionSlot(connections_, std::move(*per_address));
}

}  // namespace cdp::server
