// cdp-server: the game server (rooms, HTTP + WebSocket, the session log), and its export command.
//
//   cdp-server --port 8080 --bind 127.0.0.1 --maps DIR --db sessions.sqlite --operator-token TOKEN
//              [--web-root DIR] [--max-connections N] [--max-rooms N]
//              [--study study.yaml]
//   cdp-server export --db FILE [--session N] --format csv|jsonl
//   cdp-server export --db FILE --study NAME --table trials|steps|events|answers --format csv|jsonl
//
// main only wires: the flags into a ServerConfig, the Server, the export command.

#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <optional>

#include "cdp/session/study_report.hpp"
#include "room.hpp"
#include "server.hpp"
#include "session_names.hpp"
#include "study_runner.hpp"

#ifndef CDP_MAPS_DIR
#define CDP_MAPS_DIR "maps"
#endif
// The web client built with this server (client/web, built into the build's web/ folder).
#ifndef CDP_WEB_ROOT
#define CDP_WEB_ROOT ""
#endif

int main(int argc, char** argv) {
  CLI::App app{"cdp-server: hide-and-seek play sessions over HTTP and WebSocket, logged to SQLite"};
  cdp::server::ServerConfig config;
  config.maps_dir = CDP_MAPS_DIR;
  std::string maps = config.maps_dir.string();
  std::string db = "sessions.sqlite";
  std::string web_root = CDP_WEB_ROOT;
  std::string log_level = "info";
  app.add_option("--port", config.port, "TCP port (0: any free port)")->capture_default_str();
  app.add_option("--bind", config.bind, "Address to listen on")->capture_default_str();
  app.add_option("--maps", maps, "Folder of map files")->capture_default_str();
  app.add_option("--db", db, "The session log (SQLite)")->capture_default_str();
  app.add_option("--operator-token,--inspector-token", config.inspector_token,
                 "The operator's token, which makes rooms and opens the inspector (default: "
                 "generated, printed)");
  app.add_option("--web-root", web_root,
                 "Folder of the web client's static files (\"\": none served)")
      ->capture_default_str();
  app.add_option("--threads", config.io_threads, "Network threads")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--planners", config.planner_threads, "Planning worker threads")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  int resume_seconds = 60;
  app.add_option("--resume-seconds", resume_seconds,
                 "How long a room waits for a disconnected hider to rejoin")
      ->check(CLI::Range(0, 86400))
      ->capture_default_str();
  int keep_ended_seconds = 600;
  app.add_option("--keep-ended-seconds", keep_ended_seconds,
                 "How long an ended room stays listed and joinable before it is removed")
      ->check(CLI::Range(0, 7 * 86400))
      ->capture_default_str();
  app.add_option("--max-connections", config.limits.max_connections,
                 "Connections open at once (HTTP and WebSocket); one more is answered 503")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1'000'000}))
      ->capture_default_str();
  app.add_option("--max-connections-per-address", config.limits.per_address.max_connections,
                 "Connections open at once from one address; one more is answered 503")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1'000'000}))
      ->capture_default_str();
  double requests_per_address = config.limits.per_address.requests_per_second;
  app.add_option("--requests-per-address", requests_per_address,
                 "HTTP requests and WebSocket messages a second from one address, in bursts of "
                 "twice as many; over it: 429 or rate_limited")
      ->check(CLI::Range(1.0, 1e9))
      ->capture_default_str();
  app.add_option("--max-rooms", config.limits.max_rooms,
                 "Rooms held at once; one more is refused 503")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100'000}))
      ->capture_default_str();
  int waiting_room_seconds = 3600;
  app.add_option("--waiting-room-seconds", waiting_room_seconds,
                 "How long a room waits for its first hider before it is removed")
      ->check(CLI::Range(1, 30 * 86400))
      ->capture_default_str();
  std::string open_room;
  app.add_option("--open-room", open_room,
                 "Open a room on this map at the start (a person hider, the cdp seeker, lock-step) "
                 "and print its play and inspector addresses");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();

  auto* export_cmd =
      app.add_subcommand("export", "Write the session log's steps as CSV or JSON Lines to stdout");
  std::string export_db;
  std::optional<std::int64_t> export_session;
  std::string export_format = "csv";
  export_cmd->add_option("--db", export_db, "The session log (SQLite)")->required();
  export_cmd->add_option("--session", export_session, "Only this session's steps");
  export_cmd->add_option("--format", export_format, "csv or jsonl")->capture_default_str();
  std::string export_study;
  std::string export_table = "trials";
  export_cmd->add_option("--study", export_study, "A study's data instead (docs/study.md)")
      ->excludes("--session");
  export_cmd->add_option("--table", export_table, "With --study: trials, steps, events or answers")
      ->capture_default_str();
  auto* report_cmd = app.add_subcommand(
      "report", "A study's steps to catch per condition: a table, a CSV and a bar chart");
  std::string report_db, report_study, report_out = "study-report";
  report_cmd->add_option("--db", report_db, "The session log (SQLite)")->required();
  report_cmd->add_option("--study", report_study, "The study's name")->required();
  report_cmd->add_option("--out", report_out, "The folder to write to")->capture_default_str();
  std::string study;
  app.add_option("--study", study, "Run this human-subject study (a YAML file, docs/study.md)")
      ->check(CLI::ExistingFile);

  CLI11_PARSE(app, argc, argv);

  if (report_cmd->parsed())
    return cdp::session::study_report_command(report_db, report_study, report_out, std::cout);
  if (export_cmd->parsed() && !export_study.empty())
    return cdp::session::study_export_command(export_db, export_study, export_table, export_format,
                                              std::cout);
  if (export_cmd->parsed())
    return cdp::session::export_command(export_db, export_session, export_format, std::cout);

  spdlog::set_level(spdlog::level::from_str(log_level));
  config.limits.resume_window = std::chrono::seconds(resume_seconds);
  config.limits.ended_room_retention = std::chrono::seconds(keep_ended_seconds);
  config.limits.waiting_room_expiry = std::chrono::seconds(waiting_room_seconds);
  config.limits.per_address.requests_per_second = requests_per_address;
  config.limits.per_address.burst = 2 * requests_per_address;
  config.maps_dir = maps;
  config.db = db;
  if (!study.empty()) config.study = study;
  // Each connection holds a file descriptor, and so do the listener, the session log and a few
  // more: with fewer allowed, accepts fail (and back off) before the cap is reached.
  rlimit open_files{};
  constexpr std::size_t kOtherDescriptors = 32;
  if (getrlimit(RLIMIT_NOFILE, &open_files) == 0 && open_files.rlim_cur != RLIM_INFINITY &&
      open_files.rlim_cur < config.limits.max_connections + kOtherDescriptors) {
    spdlog::warn(
        "--max-connections {} needs about {} open files, but only {} are allowed (ulimit -n): "
        "past about {} connections accepts fail until one closes",
        config.limits.max_connections, config.limits.max_connections + kOtherDescriptors,
        static_cast<std::size_t>(open_files.rlim_cur),
        static_cast<std::size_t>(open_files.rlim_cur) > kOtherDescriptors
            ? static_cast<std::size_t>(open_files.rlim_cur) - kOtherDescriptors
            : 0);
  }
  if (!web_root.empty()) {
    // A web root that is not there would answer every page with 404; say so at the start.
    std::error_code ec;
    if (!std::filesystem::is_directory(web_root, ec)) {
      std::cerr << "cdp-server: --web-root " << web_root << " is not a folder\n";
      return 1;
    }
    config.web_root = web_root;
  }
  try {
    cdp::server::Server server(std::move(config));
    const auto& cfg = server.state().config();
    const std::string url = "http://" + cfg.bind + ":" + std::to_string(server.port()) + "/";
    std::cout << "cdp-server: " << url << "  (WebSocket at /ws)\n"
              << (cfg.web_root ? "web client: " + cfg.web_root->string() + "\n"
                               : std::string("web client: none (no --web-root)\n"))
              << "operator token: " << server.inspector_token()
              << "  (makes rooms and opens the inspector)\n"
              << "lobby:   " << url << "?token=" << server.inspector_token() << "\n";
    if (const auto* runner = server.state().study()) {
      std::cout << "study " << runner->plan().name << ": participants open " << url << "study/?"
                << runner->plan().participant_param << "=ID\n";
    }
    if (!open_room.empty()) {
      cdp::session::RoomRequest request;
      request.map = open_room;
      const auto room = server.state().create_room(request);
      if (!room) {
        std::cerr << "cdp-server: --open-room: " << room.error().message << "\n";
        return 1;
      }
      const std::string& code = room.value()->code();
      std::cout << "room " << code << " on " << open_room << ":\n"
                << "  play:    " << url << "play/?room=" << code << "\n"
                << "  inspect: " << url << "inspect/?room=" << code
                << "&token=" << server.inspector_token() << "\n";
    }
    std::cout << std::flush;
    server.run(/*handle_signals=*/true);
    server.stop();
  } catch (const std::exception& e) {
    std::cerr << "cdp-server: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
