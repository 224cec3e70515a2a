// cdp-server: the game server (rooms, HTTP + WebSocket, the session log), and its export command.
//
//   cdp-server --port 8080 --bind 127.0.0.1 --maps DIR --db sessions.sqlite --inspector-token TOKEN
//   --web-root DIR cdp-server export --db FILE [--session N] --format csv|jsonl
//
// main only wires: the flags into a ServerConfig, the Server, the export command.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <iostream>
#include <optional>

#include "cdp/server/export_command.hpp"
#include "server.hpp"

#ifndef CDP_MAPS_DIR
#define CDP_MAPS_DIR "maps"
#endif

int main(int argc, char** argv) {
  CLI::App app{"cdp-server: hide-and-seek play sessions over HTTP and WebSocket, logged to SQLite"};
  cdp::server::ServerConfig config;
  config.maps_dir = CDP_MAPS_DIR;
  std::string maps = config.maps_dir.string();
  std::string db = "sessions.sqlite";
  std::string web_root;
  std::string log_level = "info";
  app.add_option("--port", config.port, "TCP port (0: any free port)")->capture_default_str();
  app.add_option("--bind", config.bind, "Address to listen on")->capture_default_str();
  app.add_option("--maps", maps, "Folder of map files")->capture_default_str();
  app.add_option("--db", db, "The session log (SQLite)")->capture_default_str();
  app.add_option("--inspector-token", config.inspector_token,
                 "The inspector's token (default: generated, printed)");
  app.add_option("--web-root", web_root,
                 "Folder of the web client's static files (default: none served)");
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

  CLI11_PARSE(app, argc, argv);

  if (export_cmd->parsed())
    return cdp::server::export_command(export_db, export_session, export_format, std::cout);

  spdlog::set_level(spdlog::level::from_str(log_level));
  config.limits.resume_window = std::chrono::seconds(resume_seconds);
  config.maps_dir = maps;
  config.db = db;
  if (!web_root.empty()) config.web_root = web_root;
  try {
    cdp::server::Server server(std::move(config));
    const auto& cfg = server.state().config();
    std::cout << "cdp-server: http://" << cfg.bind << ":" << server.port()
              << "/  (WebSocket at /ws)\n"
              << "inspector token: " << server.inspector_token() << "\n"
              << std::flush;
    server.run(/*handle_signals=*/true);
    server.stop();
  } catch (const std::exception& e) {
    std::cerr << "cdp-server: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
