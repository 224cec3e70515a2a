#pragma once
// The window and the render loop. Each frame: poll events, take the frame's snapshot at the one
// sync point (live: from the network thread, handing over last frame's requests; replay: from
// the timeline), draw the role's panels, swap. In screenshot mode the loop renders a fixed
// number of frames and writes the last one to a PNG.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "net/connection.hpp"
#include "replay/replay.hpp"

namespace cdp::client {

struct AppOptions {
  int width = 1600;
  int height = 900;
  std::optional<std::filesystem::path> screenshot;  // write the last frame here, then exit
  int frames = 60;                                  // how many frames screenshot mode renders
  int replay_frame = 0;                             // the replay's first step shown
  Role replay_role = Role::Inspector;               // whose view the replay shows
  // The planner debugger's start (--open, --what-if): a node to open, a method to compare with.
  std::optional<std::vector<Action>> open_node;
  std::optional<std::string> what_if_method;
  std::filesystem::path assets_dir;  // where style.json's "fonts" are (main sets the source's)
};

// Runs until the window closes (or the screenshot is written); returns the exit code. Exactly
// one of connection and replay is given.
int run_app(const AppOptions& options, Connection* connection, const Replay* replay);

}  // namespace cdp::client
