#pragma once
// The subcommands of cdp-sim, one function each, so main.cpp only wires the command line.

#include <cstdint>
#include <filesystem>
#include <string>

namespace cdp::sim {

struct PlayOptions {
  std::string map;
  std::string strategy = "0";
  std::string method = "random";
  std::uint64_t seed = 1;
  int step_limit = 100;
  int delay_ms = 0;
  bool quiet = false;  // print only the outcome
};

int play(const std::filesystem::path& map_file, const PlayOptions& options);

}  // namespace cdp::sim
