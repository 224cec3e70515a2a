#pragma once
// What the session library's tests share: a shipped map's environment (its world, policy bank and
// CDP map) by name, built once per test program.

#include <map>
#include <memory>
#include <string>

#include "cdp/inference/environment.hpp"
#include "cdp/io/map_file.hpp"

namespace cdp::session::test {

inline std::shared_ptr<const Environment> environment(const std::string& name) {
  static std::map<std::string, std::shared_ptr<const Environment>> cache;
  auto& env = cache[name];
  if (!env) env = Environment::build(load_map_file(resolve_map(name, CDP_MAPS_DIR)));
  return env;
}

}  // namespace cdp::session::test
