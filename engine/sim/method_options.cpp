// The method's settings on the command line, shared by play and experiment.

#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace cdp::sim {

void add_method_options(CLI::App& c, MethodOptions& o) {
  RhpConfig& r = o.seeker.rhp;
  BeliefConfig& b = o.seeker.belief;
  c.add_option("--horizon", r.horizon, "RHP horizon D (the paper: 5)")->check(CLI::Range(1, 12))->capture_default_str();
  c.add_option("--lambda-cdp", r.lambda_cdp, "Eq. 2's lambda1, the weight of the hider's distance to a CDP")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  c.add_option("--lambda-task", r.lambda_task, "Eq. 2's lambda2, the weight of C_task")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  c.add_option("--cdp-radius", r.cdp_radius, "CDPs count within this many steps of the hider")
      ->check(CLI::Range(0, 1000))->capture_default_str();
  c.add_option("--approach", r.approach_distance, "The hider approaches a CDP within this many steps of it")
      ->check(CLI::Range(0, 1000))->capture_default_str();
  c.add_option("--cone-penalty", r.cone_penalty, "C_task's penalty per predicted step in the hider's cone near a CDP")
      ->check(CLI::Range(0, 1000000))->capture_default_str();
  c.add_option("--theta", o.theta, "Eq. 1's divergence threshold (the paper: 4)")
      ->check(CLI::Range(1, kActionCount))->capture_default_str();
  c.add_option("--likelihood", o.likelihood, "The belief's likelihood: state (P(s|pi), the paper) or action (P(a|s,pi))")
      ->check(CLI::IsMember({"state", "action"}))->capture_default_str();
  c.add_option("--switching", b.switching, "Probability per step that the hider changes strategy (0: the paper)")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  c.add_option("--belief-floor", b.floor, "The least probability a strategy keeps after an update")
      ->check(CLI::Range(0.0, 0.1))->capture_default_str();
}

SeekerConfig seeker_config(const MethodOptions& o) {
  SeekerConfig c = o.seeker;
  c.belief.likelihood = o.likelihood == "action" ? Likelihood::Action : Likelihood::StateVisitation;
  return c;
}

}  // namespace cdp::sim
