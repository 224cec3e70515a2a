// cdp-sim play: one game, printed as text frames.

#include <chrono>
#include <iostream>
#include <thread>

#include "cdp/game/match.hpp"
#include "cdp/hider/strategy.hpp"
#include "cdp/io/map_file.hpp"
#include "cdp/io/render.hpp"
#include "cdp/planning/random_exploration.hpp"
#include "commands.hpp"

namespace cdp::sim {

namespace {

std::string pose_text(const Pose& p) {
  return "[" + std::to_string(p.cell.row) + ", " + std::to_string(p.cell.col) + "] " + std::string(heading_name(p.heading));
}

void print_frame(const Match& m, const SimulatedHider& hider, std::optional<Action> ha, std::optional<Action> sa) {
  const MatchState& s = m.state();
  std::cout << "step " << s.step << "/" << m.step_limit() << "   hider " << pose_text(s.hider);
  if (ha) std::cout << " (" << action_name(*ha) << ")";
  std::cout << "   seeker " << pose_text(s.seeker);
  if (sa) std::cout << " (" << action_name(*sa) << ")";
  std::cout << "\n";
  std::cout << "hider sees seeker: " << (m.hider_sees_seeker() ? "yes" : "no")
            << "   seeker sees hider: " << (m.seeker_sees_hider() ? "yes" : "no")
            << "   hider: " << (hider.evading() ? "evading" : s.hider.cell == hider.strategy().spot().cell ? "hidden" : "on its way")
            << "\n";
  std::cout << ascii_frame(m.world(), s) << "\n";
}

}  // namespace

int play(const std::filesystem::path& map_file, const PlayOptions& o) {
  const auto world = World::build(load_map_file(map_file));
  const int k = find_strategy(*world, o.strategy);
  Rng rng(o.seed);
  Match match = Match::random_start(world, rng, o.step_limit);
  SimulatedHider hider(HiderStrategy(world, k));
  RandomExploration seeker(world);

  std::cout << "map " << world->map().name << ", hider strategy " << k << " (" << hider.strategy().name()
            << "), seeker " << seeker.name() << ", seed " << o.seed << "\n";
  std::cout << "legend: H hider, S seeker, : what the seeker sees, 0-9 hiding spots, # wall\n\n";
  if (!o.quiet) print_frame(match, hider, std::nullopt, std::nullopt);
  while (!match.over()) {
    const Action ha = hider.act(match.hider_observation());
    const Action sa = seeker.act(match.seeker_observation(), rng);
    match.step(ha, sa);
    if (!o.quiet) {
      if (o.delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(o.delay_ms));
      print_frame(match, hider, ha, sa);
    }
  }
  const MatchState& s = match.state();
  if (s.outcome == Outcome::Caught) {
    std::cout << "caught at step " << s.step << "\n";
  } else {
    std::cout << "escaped: not caught in " << s.step << " steps\n";
  }
  return 0;
}

}  // namespace cdp::sim
