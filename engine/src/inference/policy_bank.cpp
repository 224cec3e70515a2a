#include "cdp/inference/policy_bank.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cdp/planning/random_exploration.hpp"

namespace cdp {

PolicyBank::PolicyBank(std::shared_ptr<const World> world, const PolicyBankConfig& config)
    : world_(std::move(world)), config_(config) {
  if (!world_) throw std::invalid_argument("PolicyBank: no world");
  if (config_.rollouts_per_strategy <= 0 || config_.rollout_steps <= 0 ||
      !(config_.pseudo_count > 0)) {
    throw std::invalid_argument("PolicyBank: rollouts, steps and pseudo-count must be positive");
  }
  strategies_ = make_strategies(world_, config_.rules.evasion);
  const int n = size();
  const int nodes = world_->node_count();
  if (n == 0 || nodes < 2)
    throw std::invalid_argument("PolicyBank: the map needs hiding spots and two playable cells");
  const int states = nodes * kHeadingCount;

  unseen_.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(nodes));
  for (int i = 0; i < n; ++i) {
    for (int v = 0; v < nodes; ++v) {
      unseen_[static_cast<std::size_t>(i) * static_cast<std::size_t>(nodes) +
              static_cast<std::size_t>(v)] =
          strategies_[static_cast<std::size_t>(i)].unseen_action(world_->cell_of(v));
    }
  }

  // evasive_step's table: a byte per (hider node, seeker cell of its square, heading), built
  // when it stays under 64 MiB (a view range of 8 gives 2 312 bytes a node); with a wider view
  // on a large map the steps are computed when asked. Only the cells within the range itself
  // (the disk inside the square: the hider sees no farther, nor is seen from farther) and in
  // line of sight one way or the other are filled (a seeker behind a wall may be a long way
  // round, whose distances would cost a search of the map); the others hold kNoEvasion, and are
  // computed if ever asked. A range wider than the grid (the paper's rules: unlimited) is cut to
  // the grid's rows and columns: the rectangle then holds the whole grid from every cell.
  constexpr std::size_t kMaxEvasionBytes = std::size_t{64} << 20;
  const double range = world_->map().field_of_view.range_cells;
  if (range >= 0) {
    const int reach_r =
        static_cast<int>(std::min<double>(std::floor(range), world_->grid().rows() - 1));
    const int reach_c =
        static_cast<int>(std::min<double>(std::floor(range), world_->grid().cols() - 1));
    const std::size_t entries = static_cast<std::size_t>(nodes) *
                                static_cast<std::size_t>(2 * reach_r + 1) *
                                static_cast<std::size_t>(2 * reach_c + 1) * kHeadingCount;
    if (entries <= kMaxEvasionBytes) {
      evasion_reach_rows_ = reach_r;
      evasion_reach_cols_ = reach_c;
      evasion_.assign(entries, kNoEvasion);
      for (int v = 0; v < nodes; ++v) {
        const Cell h = world_->cell_of(v);
        for (int r = 0; r <= 2 * reach_r; ++r) {
          for (int c = 0; c <= 2 * reach_c; ++c) {
            const double dr = r - reach_r, dc = c - reach_c;
            if (dr * dr + dc * dc > range * range) continue;
            const int seeker = world_->node_of(Cell{h.row + r - reach_r, h.col + c - reach_c});
            // Only where one of the two is in sight of the other: a hider evades a seeker it
            // sees, or remembers while that pose sees it. (The rest is computed if ever asked.)
            if (seeker < 0 || !(world_->visibility().in_sight(v, seeker) ||
                                world_->visibility().in_sight(seeker, v)))
              continue;
            const EvasionMoves moves = evasion_moves(*world_, v, seeker);
            for (int hd = 0; hd < kHeadingCount; ++hd) {
              evasion_[evasion_index(v, r, c, static_cast<Heading>(hd))] =
                  evasive_action(*world_, seeker, static_cast<Heading>(hd), moves);
            }
          }
        }
      }
    }
  }

  // The counts, a row per state reached (row 0 for every state never reached), grown as the
  // rollouts reach new states.
  row_of_state_.assign(static_cast<std::size_t>(states), 0);
  std::vector<double> visits(static_cast<std::size_t>(n), 0.0);
  std::vector<double> action_visits(static_cast<std::size_t>(n) * kActionCount, 0.0);
  const auto row = [&](int state) {
    int& r = row_of_state_[static_cast<std::size_t>(state)];
    if (r == 0) {
      r = static_cast<int>(visits.size() / static_cast<std::size_t>(n));
      visits.resize(visits.size() + static_cast<std::size_t>(n), 0.0);
      action_visits.resize(action_visits.size() + static_cast<std::size_t>(n) * kActionCount, 0.0);
    }
    return static_cast<std::size_t>(r);
  };
  Rng rng(config_.seed);
  for (int i = 0; i < n; ++i) {
    for (int r = 0; r < config_.rollouts_per_strategy; ++r) {
      // Both sides anywhere on the map, not only on the spawn cells: the model must know the
      // hider wherever a game may take it.
      const auto random_pose = [&] {
        return Pose{world_->cell_of(static_cast<int>(rng.uniform_int(0, nodes - 1))),
                    static_cast<Heading>(rng.uniform_int(0, kHeadingCount - 1))};
      };
      const Pose h = random_pose();
      Pose s = random_pose();
      for (int tries = 0;
           tries < 100 && (s.cell == h.cell || world_->sees(s, h.cell) || world_->sees(h, s.cell));
           ++tries) {
        s = random_pose();
      }
      if (s.cell == h.cell) continue;
      Match m(world_, h, s, config_.rollout_steps, config_.rules);
      SimulatedHider hider(strategies_[static_cast<std::size_t>(i)]);
      RandomExploration seeker(world_);
      while (!m.over()) {
        const Pose before = m.state().hider;
        const Action ha = hider.act(m.hider_observation());
        const Action sa = seeker.act(m.seeker_observation(), rng);
        m.step(ha, sa);
        const std::size_t from = row(state_index(before));
        const std::size_t to = row(state_index(m.state().hider));
        visits[to * static_cast<std::size_t>(n) + static_cast<std::size_t>(i)] += 1;
        action_visits[(from * kActionCount + static_cast<std::size_t>(ha)) *
                          static_cast<std::size_t>(n) +
                      static_cast<std::size_t>(i)] += 1;
      }
    }
  }
  const auto rows = static_cast<Eigen::Index>(visits.size() / static_cast<std::size_t>(n));
  visits_ = Eigen::Map<const Table>(visits.data(), rows, n);
  const Table action_table = Eigen::Map<const Table>(action_visits.data(), rows * kActionCount, n);

  const double a = config_.pseudo_count;
  const Eigen::RowVectorXd totals = visits_.colwise().sum();
  log_state_.resize(rows, n);
  for (int i = 0; i < n; ++i) {
    log_state_.col(i) = ((visits_.col(i).array() + a) / (totals(i) + a * states)).log().matrix();
  }
  log_action_.resize(action_table.rows(), n);
  for (Eigen::Index st = 0; st < rows; ++st) {
    const auto block = action_table.middleRows(st * kActionCount, kActionCount);
    const Eigen::RowVectorXd per_state = block.colwise().sum();
    for (int act = 0; act < kActionCount; ++act) {
      const Eigen::Index at = st * kActionCount + act;
      log_action_.row(at) =
          ((block.row(act).array() + a) / (per_state.array() + a * kActionCount)).log().matrix();
    }
  }
}

}  // namespace cdp
