#pragma once
// What several of the desktop client's tests share: a shipped map's environment (its world,
// policy bank and CDP map), built from the map's name.

#include <memory>
#include <string>

#include "cdp/inference/environment.hpp"
#include "cdp/io/map_file.hpp"

namespace cdp::client::test {

inline std::shared_ptr<const Environment> environment(const std::string& name) {
  return Environment::build(load_map_file(resolve_map(name, CDP_MAPS_DIR)));
}

}  // namespace cdp::client::test
