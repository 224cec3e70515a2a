// cdp-sim play: one game, printed as text frames with the seeker's belief.

#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "cdp/io/map_file.hpp"
#include "cdp/io/render.hpp"
#include "cdp/study/episode.hpp"
#include "commands.hpp"

namespace cdp::sim {

namespace {

void print_belief(const PolicyBank& bank, const Belief& belief, int truth) {
  const Eigen::VectorXd p = belief.probabilities();
  for (int i = 0; i < bank.size(); ++i) {
    const int bar = static_cast<int>(p(i) * 30 + 0.5);
    std::printf("  %c %-22s %5.3f %s\n", i == truth ? '*' : ' ', bank.strategy(i).name().c_str(),
                p(i), std::string(static_cast<std::size_t>(bar), '#').c_str());
  }
}

}  // namespace

int play(const std::filesystem::path& map_file, const PlayOptions& o) {
  PolicyBankConfig bank;
  bank.rules = study_rules(o.study);
  const auto env = Environment::build(load_map_file(map_file), bank, o.method_options.theta);
  const World& world = *env->world;
  const int k = find_strategy(world, o.strategy);
  std::cout << "map " << world.map().name << ", hider strategy " << k << " ("
            << env->bank->strategy(k).name() << "), seeker " << o.method << ", seed " << o.seed
            << "\n";
  std::cout << "legend: H hider, S seeker, : what the seeker sees, 0-9 hiding spots, # wall; * the "
               "strategy the hider "
               "follows\n\n";

  SeekerConfig config = o.method_options.seeker;
  apply_method(o.method, config);
  const EpisodeObserver frame = [&](const Match& m, const SimulatedHider& hider,
                                    const SeekerController& seeker) {
    if (o.quiet) return;
    if (m.state().step > 0 && o.delay_ms > 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(o.delay_ms));
    const MatchState& s = m.state();
    std::cout << "step " << s.step << "/" << m.step_limit() << "   hider " << pose_text(s.hider)
              << "   seeker " << pose_text(s.seeker) << "\n";
    std::cout << "hider sees seeker: " << (m.hider_sees_seeker() ? "yes" : "no")
              << "   seeker sees hider: " << (m.seeker_sees_hider() ? "yes" : "no") << "   hider: "
              << (s.hider.cell == hider.strategy().spot().cell ? "hidden"
                  : hider.evading()                            ? "evading"
                                                               : "on its way")
              << "   seeker: " << seeker.last_mode() << "\n";
    std::cout << ascii_frame(world, s);
    if (seeker.belief()) print_belief(*env->bank, *seeker.belief(), hider.strategy_index());
    if (o.tree && seeker.last_plan() && seeker.belief()) {
      print_plan(*env, *seeker.last_plan(), seeker.belief()->probabilities(), config);
    }
    std::cout << std::endl;
  };
  const int step_limit = o.step_limit.value_or(world.map().step_limit.value_or(kPaperStepLimit));
  const EpisodeResult r = run_episode(*env, o.method, k, o.seed, o.method_options.seeker,
                                      episode_design(o.study, step_limit), frame);
  if (r.caught) {
    std::cout << "caught at step " << r.steps;
  } else {
    std::cout << "escaped: not caught in " << r.steps << " steps";
  }
  if (r.identified_step >= 0)
    std::cout << "; the true strategy led the belief from step " << r.identified_step;
  std::cout << "\n";
  return 0;
}

}  // namespace cdp::sim
