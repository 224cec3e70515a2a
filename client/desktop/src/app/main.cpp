// cdp-client: the desktop client of cdp-server (Dear ImGui, GLFW, OpenGL 3).
//
//   cdp-client --connect ws://127.0.0.1:8080/ws --role hider|inspector|spectator [--room R]
//              [--token T]
//   cdp-client --replay sessions.sqlite --session N [--step K] [--maps DIR] [--role hider]
//   either with --open N,NW (the planner debugger opens that node of the decision shown),
//   --what-if distance (and compares it with that method), --screenshot FILE.png --frames N
//   (render N frames, write the last, exit).
//
// main only reads the flags and wires the connection or the replay into the render loop.

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <optional>

#include "app/app.hpp"
#include "model/debugger_state.hpp"
#include "model/style.hpp"
#include "net/ws_url.hpp"

#ifndef CDP_MAPS_DIR
#define CDP_MAPS_DIR "maps"
#endif
#ifndef CDP_ASSETS_DIR
#define CDP_ASSETS_DIR "assets"
#endif

int main(int argc, char** argv) {
  using namespace cdp::client;
  CLI::App app{"cdp-client: play, inspect and replay hide-and-seek sessions of cdp-server"};
  std::string url, role_name = "inspector", db, maps = CDP_MAPS_DIR, screenshot;
  std::optional<std::string> room, token;
  std::optional<std::int64_t> session;
  AppOptions options;
  options.assets_dir = CDP_ASSETS_DIR;
  auto* connect = app.add_option("--connect", url, "The server's WebSocket, ws://HOST:PORT/ws")
                      ->check(CLI::Validator(
                          [](std::string& s) {
                            const auto u = parse_ws_url(s);
                            return std::holds_alternative<std::string>(u) ? std::get<std::string>(u)
                                                                          : std::string();
                          },
                          "URL"));
  auto* role =
      app.add_option("--role", role_name, "hider, inspector or spectator (in replay: whose view)")
          ->check(CLI::IsMember({"hider", "inspector", "spectator"}))
          ->capture_default_str();
  auto* room_opt =
      app.add_option("--room", room, "The room's code (default: the newest the role can join)");
  auto* token_opt = app.add_option("--token", token, "The inspector token the server printed");
  auto* replay =
      app.add_option("--replay", db, "A session log (SQLite) to replay, no server needed");
  auto* session_opt =
      app.add_option("--session", session, "The session to replay (cdp-server export lists them)");
  auto* step_opt = app.add_option("--step", options.replay_frame, "The replay's step shown first")
                       ->check(CLI::NonNegativeNumber);
  app.add_option("--maps", maps, "Folder of map files, for replay")->capture_default_str();
  auto* shot = app.add_option("--screenshot", screenshot,
                              "Render --frames frames, write the last as this PNG, exit");
  app.add_option("--frames", options.frames, "Frames to render before the screenshot")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--width", options.width, "Window width")
      ->check(CLI::Range(320, 8192))
      ->capture_default_str();
  app.add_option("--height", options.height, "Window height")
      ->check(CLI::Range(240, 8192))
      ->capture_default_str();
  std::string style_file;
  app.add_option("--style", style_file,
                 "Draw with this style file instead of the built-in assets/style.json "
                 "(assets/README.md says its fields)");
  app.add_option("--assets", options.assets_dir, "The assets folder the fonts are read from")
      ->capture_default_str();
  std::string open_path, what_if;
  app.add_option("--open", open_path,
                 "The planner debugger opens this node of the decision shown: its actions from "
                 "the root, e.g. N,NW,W");
  app.add_option("--what-if", what_if,
                 "The planner debugger plans the decision shown with this method too, beside "
                 "the room's")
      ->check(CLI::IsMember({"cdp", "distance", "cdp-watch"}));
  connect->excludes(replay);
  replay->excludes(connect);
  session_opt->needs(replay);
  step_opt->needs(replay);
  room_opt->needs(connect);
  token_opt->needs(connect);
  CLI11_PARSE(app, argc, argv);

  if (!connect->count() && !replay->count()) {
    std::cerr << "cdp-client: give --connect ws://HOST:PORT/ws (with --role) or --replay FILE "
                 "--session N; see --help\n";
    return 2;
  }
  if (replay->count() && !session) {
    std::cerr << "cdp-client: --replay needs --session N (the session's id in the log)\n";
    return 2;
  }
  if (!open_path.empty()) {
    const auto path = parse_action_path(open_path);
    if (const auto* error = std::get_if<std::string>(&path)) {
      std::cerr << "cdp-client: --open: " << *error << "\n";
      return 2;
    }
    options.open_node = std::get<std::vector<cdp::Action>>(path);
  }
  if (!what_if.empty()) options.what_if_method = what_if;
  if (shot->count()) {
    if (!screenshot.ends_with(".png")) {
      std::cerr << "cdp-client: --screenshot: \"" << screenshot << "\" must end in .png\n";
      return 2;
    }
    options.screenshot = screenshot;
  }

  if (!style_file.empty()) {
    try {
      use_style(load_style(style_file));
    } catch (const StyleError& e) {
      std::cerr << "cdp-client: --style: " << e.what() << "\n";
      return 2;
    }
  }

  try {
    if (replay->count()) {
      const Replay r(db, *session, maps);
      if (options.replay_frame >= r.frame_count()) {
        std::cerr << "cdp-client: --step " << options.replay_frame << ": session " << *session
                  << " has steps 0 to " << r.frame_count() - 1 << "\n";
        return 2;
      }
      options.replay_role = *cdp::session::parse_role(role_name);
      if (role->count() && role_name == "spectator")
        options.replay_role = cdp::session::Role::Hider;
      if (r.diverged_at())
        std::cerr << "cdp-client: the replay diverged from the log at " << r.divergence() << "\n";
      return run_app(options, nullptr, &r);
    }
    ConnectOptions c;
    c.url = std::get<WsUrl>(parse_ws_url(url));
    c.role = *cdp::session::parse_role(role_name);
    c.room = room;
    c.token = token;
    if (c.role == cdp::session::Role::Inspector && !c.token) {
      std::cerr << "cdp-client: --role inspector needs --token (the inspector token cdp-server "
                   "printed)\n";
      return 2;
    }
    Connection connection(c);
    return run_app(options, &connection, nullptr);
  } catch (const ReplayError& e) {
    std::cerr << "cdp-client: --replay " << db << ": " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "cdp-client: " << e.what() << "\n";
    return 1;
  }
}
