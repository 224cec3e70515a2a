#pragma once
// One of the paper's environments, ready for play: the world, its policy bank and its CDP map
// (Alg. 1, lines 1-2: what is computed once, before any step). Built once per map and shared,
// read-only, by every game on it.

#include <filesystem>
#include <memory>

#include "cdp/inference/cdp_map.hpp"
#include "cdp/inference/policy_bank.hpp"

namespace cdp {

struct Environment {
  std::shared_ptr<const World> world;
  std::shared_ptr<const PolicyBank> bank;
  std::shared_ptr<const CdpMap> cdp;
  const Rules& rules() const { return bank->rules(); }

  // The world sees through the field of view the bank's rules give (view_under: the map's,
  // unless the rules replace it), so that visibility, the bank and the planner agree on it.
  static std::shared_ptr<const Environment> build(Map map, const PolicyBankConfig& bank_config = {},
                                                  int theta = kPaperTheta) {
    map.field_of_view = view_under(bank_config.rules, map.field_of_view);
    auto env = std::make_shared<Environment>();
    env->world = World::build(std::move(map));
    env->bank = std::make_shared<const PolicyBank>(env->world, bank_config);
    env->cdp = std::make_shared<const CdpMap>(*env->bank, theta);
    return env;
  }
};

}  // namespace cdp
