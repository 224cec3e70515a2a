#pragma once
// The policy bank P = {pi_1 ... pi_n}: every hider strategy of a map as a predictive model of
// the hider (paper, III "Problem Definition" and IV.A "Policy Bank").
//
// P(s | pi_i) is "computed empirically based on state visitation frequencies of the human when
// they are following the given policy" (Eq. 3). We gather the frequencies by rolling each
// strategy out from many random starts of both sides against the random-exploration seeker, so
// that the data holds evasions as well as the ways to each spot. A state s is the hider's pose
// (cell and heading): what the seeker observes, and the heading carries the hider's last move,
// which is what gives a strategy away at a Critical Decision Point.
//
// Counts are smoothed with a pseudo-count (additive smoothing), so that a state never seen
// under a strategy lowers that strategy's belief without zeroing it. The tables hold a row per
// state the rollouts reached, and one shared by every state they never reached (all of whose
// counts are 0): the rollouts reach a bounded number of states, so a large map's tables do not
// grow with its size.
//
// Departure from the paper: the paper clones each behaviour tree into an LSTM policy by
// behavioural cloning; our trees are deterministic and cheap, so the bank predicts actions with
// the trees themselves (exactly what the cloned policies approximate) and keeps the
// visitation tables for the belief.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "cdp/hider/strategy.hpp"
#include "cdp/util/rng.hpp"

namespace cdp {

struct PolicyBankConfig {
  // The rules the hider plays by (its evasion, the catch that ends a rollout): the bank's
  // strategies, and so the planner's model of the hider, follow them.
  Rules rules;
  int rollouts_per_strategy = 300;  // random starts per strategy
  int rollout_steps = 100;          // as long as a game
  double pseudo_count = 1.0;        // additive smoothing of every state's count
  std::uint64_t seed = 20240501;    // the bank is the same every time a map loads
};

class PolicyBank {
 public:
  using Table = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  PolicyBank(std::shared_ptr<const World> world, const PolicyBankConfig& config = {});

  int size() const { return static_cast<int>(strategies_.size()); }
  const World& world() const { return *world_; }
  const std::shared_ptr<const World>& world_ptr() const { return world_; }
  const HiderStrategy& strategy(int i) const { return strategies_[static_cast<std::size_t>(i)]; }
  const std::vector<HiderStrategy>& strategies() const { return strategies_; }
  const PolicyBankConfig& config() const { return config_; }
  const Rules& rules() const { return config_.rules; }

  // The row index of a hider pose in the tables: node * 8 + heading.
  int state_index(const Pose& p) const {
    return world_->node_of(p.cell) * kHeadingCount + static_cast<int>(p.heading);
  }

  // log P(s | pi_i) for every strategy i: one row of the visitation table.
  Eigen::VectorXd log_state_likelihood(const Pose& hider) const {
    return log_state_.row(row_of(state_index(hider))).transpose();
  }
  // log P(a | s, pi_i) for every strategy i, from the same rollouts: how often strategy i took
  // action a in state s (smoothed over the 9 actions).
  Eigen::VectorXd log_action_likelihood(const Pose& hider, Action a) const {
    return log_action_.row(row_of(state_index(hider)) * kActionCount + static_cast<int>(a))
        .transpose();
  }

  // What strategy i does on a node when it neither sees the seeker nor remembers one (Eq. 1's
  // input), precomputed from the trees.
  Action unseen_action(int strategy, int node) const {
    return unseen_[static_cast<std::size_t>(strategy) *
                       static_cast<std::size_t>(world_->node_count()) +
                   static_cast<std::size_t>(node)];
  }

  // The hider's evasive step (evasive_action) on node `hider` from a seeker it believes at node
  // `seeker` facing `heading`: the same for every strategy. A hider evades only from a seeker it
  // sees, or remembers while that pose still sees it, so from within the view range; the bank
  // keeps the step for every seeker cell whose row and column are within the range of the
  // hider's and within the range (the disk in a rectangle of (2R + 1)^2 cells per hider node,
  // R the range rounded down, each side cut to what the grid can hold), so that the planner
  // reads it instead of computing it; any other it computes.
  Action evasive_step(int hider, int seeker, Heading heading) const {
    if (evasion_reach_rows_ >= 0) {
      const Cell h = world_->cell_of(hider), s = world_->cell_of(seeker);
      const int dr = s.row - h.row + evasion_reach_rows_, dc = s.col - h.col + evasion_reach_cols_;
      if (dr >= 0 && dr <= 2 * evasion_reach_rows_ && dc >= 0 && dc <= 2 * evasion_reach_cols_) {
        const Action a = evasion_[evasion_index(hider, dr, dc, heading)];
        if (a != kNoEvasion) return a;
      }
    }
    return evasive_action(*world_, hider, seeker, heading);
  }
  // Raw visit counts, for inspection and tests: of a state (state_index) under strategy i, and
  // per strategy over all states.
  double visits(int state, int strategy) const { return visits_(row_of(state), strategy); }
  Eigen::RowVectorXd visit_totals() const { return visits_.colwise().sum(); }
  int state_count() const { return world_->node_count() * kHeadingCount; }
  // The states the rollouts reached (the tables' rows but the shared one).
  int reached_states() const { return static_cast<int>(visits_.rows()) - 1; }

 private:
  std::shared_ptr<const World> world_;
  PolicyBankConfig config_;
  std::vector<HiderStrategy> strategies_;
  // A state's row in the tables: its own when the rollouts reached it, else row 0, whose counts
  // are all 0.
  int row_of(int state) const { return row_of_state_[static_cast<std::size_t>(state)]; }
  std::vector<int> row_of_state_;
  Table visits_;      // per row, the times each strategy was in the state after a step
  Table log_state_;   // per row, log P(s | pi_i)
  Table log_action_;  // per row, 9 rows: log P(a | s, pi_i)
  std::vector<Action> unseen_;
  static constexpr Action kNoEvasion = static_cast<Action>(kActionCount);  // not in the table
  // The place in evasion_ of a hider node, a seeker cell (row and column in its rectangle) and a
  // heading.
  std::size_t evasion_index(int hider, int row, int col, Heading heading) const {
    const auto rows = static_cast<std::size_t>(2 * evasion_reach_rows_ + 1);
    const auto cols = static_cast<std::size_t>(2 * evasion_reach_cols_ + 1);
    return ((static_cast<std::size_t>(hider) * rows + static_cast<std::size_t>(row)) * cols +
            static_cast<std::size_t>(col)) *
               kHeadingCount +
           static_cast<std::size_t>(heading);
  }
  // The table's reach in rows and in columns: R, or less where the grid is smaller; -1 without
  // a table.
  int evasion_reach_rows_ = -1;
  int evasion_reach_cols_ = -1;
  std::vector<Action> evasion_;  // per hider node, seeker cell of its rectangle and heading
};

}  // namespace cdp
