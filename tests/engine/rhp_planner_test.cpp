// The receding horizon planner (Alg. 1, Eq. 2): the literal tree search and the merged search
// give the same plans on every shipped map; plans make sense where the right move is obvious;
// the planner's hider model is the behaviour tree; the returned tree and the cost are as
// documented.

#include "cdp/planning/rhp_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <ostream>

#include "cdp/inference/environment.hpp"
#include "cdp/io/map_file.hpp"
#include "sanitizers.hpp"
#include "tiny_map.hpp"

namespace cdp {

// How gtest prints poses in its messages (found by argument-dependent lookup).
void PrintTo(const Pose& p, std::ostream* os) {
  *os << "(" << p.cell.row << "," << p.cell.col << " " << heading_name(p.heading) << ")";
}

namespace {

using testing::tiny_world;

#if defined(CDP_UNDER_SANITIZERS)
constexpr int kScale = 10;  // the sanitizer build runs the random checks on a tenth
#else
constexpr int kScale = 1;
#endif

// Each shipped map's environment, built once for the whole test program.
const Environment& shipped(const std::filesystem::path& file) {
  static std::map<std::filesystem::path, std::shared_ptr<const Environment>> cache;
  auto& env = cache[file];
  if (!env) env = Environment::build(load_map_file(file));
  return *env;
}

// The same maps under the paper's rule set (rules.hpp): unlimited view range, a catch on one
// cell only, a hider that stays at its spot whatever it sees.
const Environment& shipped_paper(const std::filesystem::path& file) {
  static std::map<std::filesystem::path, std::shared_ptr<const Environment>> cache;
  auto& env = cache[file];
  if (!env) {
    PolicyBankConfig c;
    c.rules = paper_rules();
    c.rollouts_per_strategy = 40;  // the tables the planner reads do not depend on the rollouts
    env = Environment::build(load_map_file(file), c);
  }
  return *env;
}

std::shared_ptr<const Environment> tiny_env(const std::vector<std::string>& rows,
                                            const std::vector<testing::TinySpot>& spots) {
  PolicyBankConfig c;
  c.rollouts_per_strategy = 20;
  c.rollout_steps = 30;
  auto env = std::make_shared<Environment>();
  env->world = tiny_world(rows, spots);
  env->bank = std::make_shared<const PolicyBank>(env->world, c);
  env->cdp = std::make_shared<const CdpMap>(*env->bank);
  return env;
}

Heading random_heading(Rng& rng) {
  return static_cast<Heading>(rng.uniform_int(0, kHeadingCount - 1));
}

Pose random_pose(const World& w, Rng& rng) {
  return {w.cell_of(static_cast<int>(rng.uniform_int(0, w.node_count() - 1))), random_heading(rng)};
}

struct Situation {
  Pose seeker, hider;
  Eigen::VectorXd belief;
  std::string kind;
};

std::string text(const Pose& p) {
  return "(" + std::to_string(p.cell.row) + "," + std::to_string(p.cell.col) + " " +
         std::string(heading_name(p.heading)) + ")";
}

// A random normalised belief: uniform, random, one strategy near 1, or some strategies at 0.
Eigen::VectorXd random_belief(int n, Rng& rng, std::string& kind) {
  Eigen::VectorXd b(n);
  switch (rng.uniform_int(0, 4)) {
    case 0:
      kind += " uniform";
      b.setConstant(1.0 / n);
      break;
    case 1:
    case 2:
      kind += " random";
      for (int i = 0; i < n; ++i) b(i) = rng.uniform01() + 1e-3;
      break;
    case 3: {
      kind += " near-one";
      const int k = static_cast<int>(rng.uniform_int(0, n - 1));
      const double rest = rng.uniform01() < 0.5 ? 1e-3 : 1e-9;
      b.setConstant(rest / (n - 1 > 0 ? n - 1 : 1));
      b(k) = 1 - rest;
      break;
    }
    default: {
      kind += " zeros";
      for (int i = 0; i < n; ++i) b(i) = rng.uniform01() < 0.4 ? 0.0 : rng.uniform01() + 1e-3;
      if (b.sum() == 0) b(static_cast<int>(rng.uniform_int(0, n - 1))) = 1;
      break;
    }
  }
  return b / b.sum();
}

// Seeker and hider on distinct playable cells: anywhere, the seeker in the hider's view, the
// hider in the seeker's view (as when the seeker plans in a game), or the two close together.
Situation random_situation(const World& w, int strategies, Rng& rng) {
  Situation s;
  s.hider = random_pose(w, rng);
  const int kind = static_cast<int>(rng.uniform_int(0, 3));
  std::vector<int> candidates;
  for (int v = 0; v < w.node_count(); ++v) {
    const Cell c = w.cell_of(v);
    if (c == s.hider.cell) continue;
    if (kind == 1 && !w.sees(s.hider, c)) continue;
    if ((kind == 2 || kind == 3) && w.distance(c, s.hider.cell) > (kind == 2 ? 8 : 3)) continue;
    candidates.push_back(v);
  }
  if (candidates.empty()) {  // nothing in view: anywhere
    for (int v = 0; v < w.node_count(); ++v) {
      if (w.cell_of(v) != s.hider.cell) candidates.push_back(v);
    }
  }
  s.seeker = {w.cell_of(candidates[static_cast<std::size_t>(
                  rng.uniform_int(0, static_cast<int>(candidates.size()) - 1))]),
              random_heading(rng)};
  s.kind = kind == 0   ? "anywhere"
           : kind == 1 ? "seeker-in-hider-view"
           : kind == 2 ? "hider-in-seeker-view"
                       : "close";
  if (kind == 2) {
    // Turn the seeker towards the hider when some heading sees it.
    for (int h = 0; h < kHeadingCount; ++h) {
      const Pose p{s.seeker.cell,
                   static_cast<Heading>((static_cast<int>(s.seeker.heading) + h) % kHeadingCount)};
      if (w.sees(p, s.hider.cell)) {
        s.seeker = p;
        break;
      }
    }
  }
  s.belief = random_belief(strategies, rng, s.kind);
  return s;
}

// The default configuration, or now and then one with other weights, radius, penalty, offset.
RhpConfig random_config(int horizon, bool influence, Rng& rng) {
  RhpConfig c;
  c.horizon = horizon;
  c.influence = influence;
  if (rng.uniform_int(0, 2) == 0) {
    const double lambdas[] = {0.0, 0.5, 1.0, 2.0};
    c.lambda_cdp = lambdas[rng.uniform_int(0, 3)];
    c.lambda_task = lambdas[rng.uniform_int(1, 3)];
    c.cdp_radius = static_cast<int>(rng.uniform_int(0, 20));
    c.approach_distance = static_cast<int>(rng.uniform_int(0, 4));
    c.cone_penalty = static_cast<int>(rng.uniform_int(0, 10));
    c.cost_offset =
        rng.uniform_int(0, 3) == 0 ? 0.0 : 0.25 * static_cast<double>(rng.uniform_int(1, 8));
    c.alternatives = static_cast<int>(rng.uniform_int(0, 8));
  }
  return c;
}

void expect_same_parts(const CostParts& a, const CostParts& b, const std::string& what) {
  EXPECT_EQ(a.cdp_distance, b.cdp_distance) << what;
  EXPECT_EQ(a.task, b.task) << what;
  EXPECT_EQ(a.cone_steps, b.cone_steps) << what;
  EXPECT_EQ(a.end_depth, b.end_depth) << what;
  EXPECT_EQ(a.caught, b.caught) << what;
  EXPECT_DOUBLE_EQ(a.value, b.value) << what;
  EXPECT_EQ(a.watch_steps, b.watch_steps) << what;
  EXPECT_EQ(a.entropy, b.entropy) << what;
  EXPECT_EQ(a.intercept, b.intercept) << what;
}

// The tree and the merged search agree on everything the plan says. Returns false (after
// reporting) on the first difference, so that one bad situation does not flood the log.
bool same_plan(const Plan& t, const Plan& m) {
  const int failures =
      ::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count();
  EXPECT_EQ(t.action, m.action);
  EXPECT_EQ(t.strategy, m.strategy);
  EXPECT_DOUBLE_EQ(t.cost, m.cost);
  EXPECT_EQ(t.queue, m.queue);
  EXPECT_EQ(t.critical_in_radius, m.critical_in_radius);
  EXPECT_EQ(t.strategies.size(), m.strategies.size());
  for (std::size_t i = 0; i < std::min(t.strategies.size(), m.strategies.size()); ++i) {
    const std::string what = "strategy " + std::to_string(i);
    EXPECT_EQ(t.strategies[i].actions, m.strategies[i].actions) << what;
    EXPECT_DOUBLE_EQ(t.strategies[i].cost, m.strategies[i].cost) << what;
    expect_same_parts(t.strategies[i].parts, m.strategies[i].parts, what);
    EXPECT_EQ(t.strategies[i].seeker, m.strategies[i].seeker) << what;
    EXPECT_EQ(t.strategies[i].hider, m.strategies[i].hider) << what;
  }
  // The returned tree (the chosen branch and the best alternatives) is the same too.
  EXPECT_EQ(t.tree.size(), m.tree.size());
  for (std::size_t k = 0; k < std::min(t.tree.size(), m.tree.size()); ++k) {
    const std::string what = "tree node " + std::to_string(k);
    EXPECT_EQ(t.tree[k].parent, m.tree[k].parent) << what;
    EXPECT_EQ(t.tree[k].depth, m.tree[k].depth) << what;
    EXPECT_EQ(t.tree[k].action, m.tree[k].action) << what;
    EXPECT_EQ(t.tree[k].seeker, m.tree[k].seeker) << what;
    EXPECT_EQ(t.tree[k].hider, m.tree[k].hider) << what;
    EXPECT_EQ(t.tree[k].chosen, m.tree[k].chosen) << what;
    EXPECT_DOUBLE_EQ(t.tree[k].cost, m.tree[k].cost) << what;
    expect_same_parts(t.tree[k].parts, m.tree[k].parts, what);
    EXPECT_EQ(t.tree[k].watched, m.tree[k].watched) << what;
    EXPECT_DOUBLE_EQ(t.tree[k].entropy_after, m.tree[k].entropy_after) << what;
  }
  EXPECT_GT(t.expanded, 0);
  EXPECT_GT(m.expanded, 0);
  return ::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count() ==
         failures;
}

struct MapFile {
  std::filesystem::path path;
};
void PrintTo(const MapFile& f, std::ostream* os) { *os << f.path.stem().string(); }
std::vector<MapFile> map_files() {
  std::vector<MapFile> out;
  for (const auto& f : list_map_files(CDP_MAPS_DIR)) out.push_back({f});
  return out;
}

class TreeAndMerged : public ::testing::TestWithParam<MapFile> {};

// (a) On every shipped map, 2000 random situations for each horizon D = 1..4, each planned with
// and without influence (the cdp and the distance seekers): the same plan from both searches.
TEST_P(TreeAndMerged, SamePlanOnRandomSituations) {
  const Environment& env = shipped(GetParam().path);
  const World& w = *env.world;
  const int n = env.bank->size();
  std::uint64_t seed = 1469598103934665603ULL;  // FNV-1a of the map's name: one stream per map
  for (char ch : GetParam().path.stem().string())
    seed = (seed ^ static_cast<unsigned char>(ch)) * 1099511628211ULL;
  Rng rng(seed);
  const int situations = 2000 / kScale;
  int compared = 0, caught = 0, evaded = 0, with_cdps = 0;
  for (int D = 1; D <= 4; ++D) {
    for (int k = 0; k < situations; ++k) {
      const Situation s = random_situation(w, n, rng);
      for (bool influence : {true, false}) {
        const RhpConfig config = random_config(D, influence, rng);
        const RhpPlanner planner(*env.bank, *env.cdp, config);
        const Plan t = planner.search_tree(s.seeker, s.hider, s.belief);
        const Plan m = planner.search_merged(s.seeker, s.hider, s.belief);
        ASSERT_TRUE(same_plan(t, m))
            << "D " << D << " influence " << influence << " situation " << k << " (" << s.kind
            << "): seeker " << text(s.seeker) << " hider " << text(s.hider);
        ++compared;
        caught += t.strategies[static_cast<std::size_t>(t.strategy)].parts.caught;
        evaded += w.sees(s.hider, s.seeker.cell);
        with_cdps += !t.critical_in_radius.empty();
      }
    }
  }
  EXPECT_EQ(compared, 2 * 4 * situations);
  // The situations cover catches, evasions and CDPs in reach, or the agreement proves little.
  EXPECT_GT(caught, compared / 50);
  EXPECT_GT(evaded, compared / 10);
  EXPECT_GT(with_cdps, compared / 10);
}

std::string test_name(const ::testing::TestParamInfo<MapFile>& p) {
  std::string name = p.param.path.stem().string();
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}
INSTANTIATE_TEST_SUITE_P(ShippedMaps, TreeAndMerged, ::testing::ValuesIn(map_files()), test_name);

// (a) Under the paper's rules the planner's model of the hider changes (no catch on a swap, a
// hider at its spot stays, sight bounded by walls only), and the merged search must still give
// the literal tree's plan. A third of the situations put the hider on its spot with the seeker
// in its view: the one place where the evasion rule decides.
TEST_P(TreeAndMerged, SamePlanUnderThePapersRules) {
  const Environment& env = shipped_paper(GetParam().path);
  const World& w = *env.world;
  const int n = env.bank->size();
  std::uint64_t seed = 0x9a9e5ULL;
  for (char ch : GetParam().path.stem().string())
    seed = (seed ^ static_cast<unsigned char>(ch)) * 1099511628211ULL;
  Rng rng(seed);
  int compared = 0, at_spot = 0, swaps = 0;
  for (int D = 1; D <= 4; ++D) {
    for (int k = 0; k < 500 / kScale; ++k) {
      Situation s = random_situation(w, n, rng);
      if (k % 3 == 0) {
        // The hider on a spot, the seeker somewhere it sees (when it sees any other cell).
        const int i = static_cast<int>(rng.uniform_int(0, n - 1));
        s.hider.cell = env.bank->strategy(i).spot().cell;
        std::vector<int> seen;
        for (int v = 0; v < w.node_count(); ++v) {
          if (w.cell_of(v) != s.hider.cell && w.sees(s.hider, w.cell_of(v))) seen.push_back(v);
        }
        if (!seen.empty()) {
          s.seeker.cell = w.cell_of(seen[static_cast<std::size_t>(
              rng.uniform_int(0, static_cast<int>(seen.size()) - 1))]);
        }
        if (s.seeker.cell == s.hider.cell) continue;
        at_spot += w.sees(s.hider, s.seeker.cell);
      }
      swaps += w.distance(s.hider.cell, s.seeker.cell) == 1;
      for (bool influence : {true, false}) {
        const RhpPlanner planner(*env.bank, *env.cdp, random_config(D, influence, rng));
        ASSERT_TRUE(same_plan(planner.search_tree(s.seeker, s.hider, s.belief),
                              planner.search_merged(s.seeker, s.hider, s.belief)))
            << "D " << D << " influence " << influence << " situation " << k << " (" << s.kind
            << "): seeker " << text(s.seeker) << " hider " << text(s.hider);
        ++compared;
      }
    }
  }
  // The rules were exercised (a tenth of the situations under the sanitizers).
  EXPECT_GT(at_spot, 20 / kScale);
  EXPECT_GT(swaps, 20 / kScale);
  EXPECT_GT(compared, 1000 / kScale);
}

// (a) The paper's horizon D = 5, and D = 6, on every shipped map with random configurations: the
// merged search's merge rules (a hider keyed by its chain of unseen moves rather than by its
// memory, the seeker's heading dropped where no sighting can follow) merge the most at long
// horizons, so they are held to the literal tree there too.
TEST_P(TreeAndMerged, SamePlanAtHorizonsFiveAndSix) {
  const Environment& env = shipped(GetParam().path);
  const World& w = *env.world;
  const int n = env.bank->size();
  std::uint64_t seed = 0x5eed5eedULL;
  for (char ch : GetParam().path.stem().string())
    seed = (seed ^ static_cast<unsigned char>(ch)) * 1099511628211ULL;
  Rng rng(seed);
  for (int D : {5, 6}) {
    const int situations = D == 5 ? 40 / kScale : 4 / kScale + 1;
    for (int k = 0; k < situations; ++k) {
      const Situation s = random_situation(w, n, rng);
      for (bool influence : {true, false}) {
        const RhpConfig config = random_config(D, influence, rng);
        const RhpPlanner planner(*env.bank, *env.cdp, config);
        ASSERT_TRUE(same_plan(planner.search_tree(s.seeker, s.hider, s.belief),
                              planner.search_merged(s.seeker, s.hider, s.belief)))
            << "D " << D << " influence " << influence << " situation " << k << " (" << s.kind
            << "): seeker " << text(s.seeker) << " hider " << text(s.hider);
      }
    }
  }
}

// (a) cdp-watch: its own search (an exact-state dynamic programme) against the literal tree with
// the same terms, on every shipped map under both rule sets, at D = 1..5, with random weights
// of the watch term, and beliefs that now and then pass the interception threshold.
TEST_P(TreeAndMerged, SamePlanWithTheWatchTerms) {
  std::uint64_t seed = 0x3a7c4ULL;
  for (char ch : GetParam().path.stem().string())
    seed = (seed ^ static_cast<unsigned char>(ch)) * 1099511628211ULL;
  Rng rng(seed);
  int compared = 0, watched = 0, intercepted = 0;
  for (const Environment* env : {&shipped(GetParam().path), &shipped_paper(GetParam().path)}) {
    const World& w = *env->world;
    for (int D = 1; D <= 5; ++D) {
      for (int k = 0; k < (D == 5 ? 20 : 150) / kScale + 1; ++k) {
        const Situation s = random_situation(w, env->bank->size(), rng);
        RhpConfig config = random_config(D, true, rng);
        config.watch = true;
        const double weights[] = {0.0, 0.5, 1.0, 3.0, 16.0};
        config.lambda_watch = weights[rng.uniform_int(0, 4)];
        config.intercept_belief = rng.uniform_int(0, 1) == 0 ? 0.9 : 0.5;
        const RhpPlanner planner(*env->bank, *env->cdp, config);
        const Plan t = planner.search_tree(s.seeker, s.hider, s.belief);
        const Plan m = planner.search_merged(s.seeker, s.hider, s.belief);
        ASSERT_TRUE(same_plan(t, m))
            << "D " << D << " situation " << k << " (" << s.kind << "): seeker " << text(s.seeker)
            << " hider " << text(s.hider);
        ++compared;
        for (const StrategyPlan& sp : t.strategies) {
          watched += sp.parts.watch_steps > 0;
          intercepted += sp.parts.intercept;
        }
      }
    }
  }
  // The terms were exercised: branches with watched steps, and intercepting ones.
  EXPECT_GT(compared, 0);
  EXPECT_GT(watched, compared / 10);
  EXPECT_GT(intercepted, compared / 20);
}

// A map too large for the table of all pairs of distances keeps rows on demand, and its leaves
// search their own (rhp_merged.hpp, (7)): the same bank, the same plans. Forced here on every
// shipped map, under both rule sets, at D = 3 and 5.
TEST_P(TreeAndMerged, SamePlanWithRowsOnDemand) {
  Rng rng(0x0d15);
  for (const bool paper : {false, true}) {
    const Environment& full = paper ? shipped_paper(GetParam().path) : shipped(GetParam().path);
    Map map = load_map_file(GetParam().path);
    map.field_of_view = full.world->map().field_of_view;
    const auto world = World::build(map, 0);
    ASSERT_FALSE(world->distances().all_pairs());
    const auto bank = std::make_shared<const PolicyBank>(world, full.bank->config());
    const CdpMap cdp(*bank);
    ASSERT_EQ(cdp.critical_nodes(), full.cdp->critical_nodes());
    for (int k = 0; k < 30 / kScale + 2; ++k) {
      const Situation s = random_situation(*world, bank->size(), rng);
      ASSERT_EQ(bank->log_state_likelihood(s.hider), full.bank->log_state_likelihood(s.hider));
      for (int D : {3, 5}) {
        const RhpConfig config = random_config(D, k % 2 == 0, rng);
        const Plan a =
            RhpPlanner(*full.bank, *full.cdp, config).search_merged(s.seeker, s.hider, s.belief);
        const Plan b = RhpPlanner(*bank, cdp, config).search_merged(s.seeker, s.hider, s.belief);
        ASSERT_TRUE(same_plan(a, b)) << "paper " << paper << " D " << D << " situation " << k;
        ASSERT_EQ(a.critical_in_radius, b.critical_in_radius);
      }
    }
  }
}

// (a) The paper's horizon, D = 5, on a few hundred situations of one map.
TEST(TreeAndMergedAtThePapersHorizon, SamePlanOnTheSmallRoom) {
  const Environment& env = shipped(std::string(CDP_MAPS_DIR) + "/small-dense-room.yaml");
  Rng rng(55);
  const int situations = 300 / kScale;
  for (int k = 0; k < situations; ++k) {
    const Situation s = random_situation(*env.world, env.bank->size(), rng);
    for (bool influence : {true, false}) {
      RhpConfig config;
      config.horizon = 5;
      config.influence = influence;
      const RhpPlanner planner(*env.bank, *env.cdp, config);
      ASSERT_TRUE(same_plan(planner.search_tree(s.seeker, s.hider, s.belief),
                            planner.search_merged(s.seeker, s.hider, s.belief)))
          << "influence " << influence << " situation " << k << " (" << s.kind << ")";
    }
  }
}

// What every plan must satisfy, checked against the documented cost (Eq. 2 and the choices in
// rhp_planner.hpp) by walking the plan's own branches with the behaviour trees.
void check_plan_semantics(const Environment& env, const RhpConfig& config, const Situation& s,
                          const Plan& plan) {
  const World& w = *env.world;
  const int n = env.bank->size();
  ASSERT_EQ(static_cast<int>(plan.strategies.size()), n);
  // The CDPs in reach: those within the radius of the hider's cell, with influence only.
  std::vector<int> in_radius;
  if (config.influence) {
    for (int c : env.cdp->critical_nodes()) {
      if (w.distances().between(w.node_of(s.hider.cell), c) <= config.cdp_radius)
        in_radius.push_back(c);
    }
  }
  ASSERT_EQ(plan.critical_in_radius, in_radius);
  const auto to_crit = [&](Cell c) {
    int best = std::numeric_limits<int>::max();
    for (int v : in_radius)
      best = std::min(best, static_cast<int>(w.distances().between(w.node_of(c), v)));
    return best;
  };
  double best_cost = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const StrategyPlan& sp = plan.strategies[static_cast<std::size_t>(i)];
    const CostParts& p = sp.parts;
    ASSERT_GE(p.end_depth, 1);
    ASSERT_LE(p.end_depth, config.horizon);
    ASSERT_EQ(static_cast<int>(sp.actions.size()), p.end_depth) << "strategy " << i;
    ASSERT_EQ(static_cast<int>(sp.seeker.size()), p.end_depth + 1);
    ASSERT_EQ(static_cast<int>(sp.hider.size()), p.end_depth + 1);
    if (p.end_depth < config.horizon) {
      ASSERT_TRUE(p.caught) << "a branch ends early only with a catch";
    }
    // Walk the branch: the seeker's actions, the hider's behaviour tree.
    Pose seeker = s.seeker, hider = s.hider;
    HiderMemory memory;
    int cone_steps = 0;
    bool caught = false;
    ASSERT_EQ(sp.seeker[0], seeker);
    ASSERT_EQ(sp.hider[0], hider);
    for (int d = 0; d < p.end_depth; ++d) {
      const Action a = sp.actions[static_cast<std::size_t>(d)];
      ASSERT_TRUE(w.grid().is_legal(seeker.cell, a));
      const Action ha = env.bank->strategy(i).act(
          {hider, w.sees(hider, seeker.cell) ? std::optional<Pose>(seeker) : std::nullopt, d},
          memory);
      const Pose s1 = Grid::apply(seeker, a), h1 = Grid::apply(hider, ha);
      ASSERT_FALSE(caught) << "the branch goes on after a catch";
      caught = s1.cell == h1.cell || (s1.cell == hider.cell && h1.cell == seeker.cell);
      if (!caught && config.influence && !in_radius.empty() &&
          to_crit(h1.cell) <= config.approach_distance && w.sees(h1, s1.cell)) {
        ++cone_steps;
      }
      seeker = s1;
      hider = h1;
      ASSERT_EQ(sp.seeker[static_cast<std::size_t>(d) + 1], seeker);
      ASSERT_EQ(sp.hider[static_cast<std::size_t>(d) + 1], hider);
    }
    ASSERT_EQ(caught, p.caught) << "strategy " << i;
    if (caught) {
      EXPECT_EQ(p.value, 0.0);
    } else {
      EXPECT_EQ(p.end_depth, config.horizon);
      EXPECT_EQ(p.cone_steps, cone_steps) << "strategy " << i;
      EXPECT_EQ(p.cdp_distance, config.influence && !in_radius.empty() ? to_crit(hider.cell) : 0);
      EXPECT_EQ(p.task, w.distance(seeker.cell, hider.cell) + config.cone_penalty * cone_steps);
      EXPECT_DOUBLE_EQ(p.value, config.lambda_cdp * p.cdp_distance + config.lambda_task * p.task);
    }
    // Eq. 2 with the offset: (value + offset) / bel.
    const double bel = s.belief(i);
    if (bel > 0) {
      EXPECT_DOUBLE_EQ(sp.cost, (p.value + config.cost_offset) / bel);
    } else {
      EXPECT_EQ(sp.cost, std::numeric_limits<double>::infinity());
    }
    best_cost = std::min(best_cost, sp.cost);
  }
  // Alg. 1, line 25: the strategy of least cost, the first of equals.
  for (int i = 0; i < plan.strategy; ++i)
    EXPECT_GT(plan.strategies[static_cast<std::size_t>(i)].cost, best_cost);
  const StrategyPlan& chosen = plan.strategies[static_cast<std::size_t>(plan.strategy)];
  EXPECT_EQ(chosen.cost, best_cost);
  EXPECT_EQ(plan.cost, chosen.cost);
  EXPECT_EQ(plan.action, chosen.actions.front());
  EXPECT_EQ(plan.queue, std::vector<Action>(chosen.actions.begin() + 1, chosen.actions.end()));
}

TEST(RhpPlanner, PlansHaveTheDocumentedCost) {
  for (const auto& file : list_map_files(CDP_MAPS_DIR)) {
    SCOPED_TRACE(file.stem().string());
    const Environment& env = shipped(file);
    Rng rng(8);
    for (int k = 0; k < 300 / kScale; ++k) {
      const Situation s = random_situation(*env.world, env.bank->size(), rng);
      const RhpConfig config =
          random_config(static_cast<int>(rng.uniform_int(1, 4)), rng.uniform_int(0, 1) == 1, rng);
      const RhpPlanner planner(*env.bank, *env.cdp, config);
      SCOPED_TRACE("situation " + std::to_string(k) + " (" + s.kind + ")");
      check_plan_semantics(env, config, s, planner.search_merged(s.seeker, s.hider, s.belief));
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

// (b) Situations where the right move is obvious. An open room, the hider at its spot facing
// west, so that it does not see a seeker east of it and stays put.
const std::vector<std::string> kRoom{
    "..............", "..............", "..............", "..............",
    "..............", "..............", "..............",
};

TEST(RhpPlanner, AStillHiderOneCellAwayIsCaughtAtOnce) {
  // Two strategies: "here" (the hider's spot, (3,6)), and "away" at (6,0), which walks off west.
  const auto env = tiny_env(kRoom, {{"here", 3, 6}, {"away", 6, 0}});
  const Pose hider{{3, 6}, Heading::W};
  const Pose seeker{{3, 7}, Heading::W};
  ASSERT_FALSE(env->world->sees(hider, seeker.cell));
  for (bool influence : {true, false}) {
    for (int D : {1, 2, 5}) {
      SCOPED_TRACE("D " + std::to_string(D) + " influence " + std::to_string(influence));
      RhpConfig c;
      c.horizon = D;
      c.influence = influence;
      const RhpPlanner planner(*env->bank, *env->cdp, c);
      const Plan plan = planner.search_merged(seeker, hider, Eigen::Vector2d(0.5, 0.5));
      EXPECT_EQ(plan.action, Action::W);  // onto the hider
      EXPECT_EQ(plan.strategy, 0);
      EXPECT_TRUE(plan.queue.empty());
      const StrategyPlan& here = plan.strategies[0];
      EXPECT_TRUE(here.parts.caught);
      EXPECT_EQ(here.parts.end_depth, 1);  // not a later catch, as after a stay
      EXPECT_EQ(here.actions, std::vector<Action>{Action::W});
      EXPECT_DOUBLE_EQ(plan.cost, c.cost_offset / 0.5);
      EXPECT_FALSE(plan.strategies[1].parts.caught);  // the other walks away
      check_plan_semantics(*env, c, {seeker, hider, Eigen::Vector2d(0.5, 0.5), ""}, plan);
    }
  }
}

TEST(RhpPlanner, AStillHiderTwoCellsAwayIsCaughtAtTheSecondStep) {
  const auto env = tiny_env(kRoom, {{"here", 3, 6}});
  const Pose hider{{3, 6}, Heading::W};
  const Pose seeker{{3, 8}, Heading::W};
  for (int D : {2, 3, 5}) {
    SCOPED_TRACE("D " + std::to_string(D));
    RhpConfig c;
    c.horizon = D;
    const RhpPlanner planner(*env->bank, *env->cdp, c);
    const Plan plan = planner.search_merged(seeker, hider, Eigen::VectorXd::Ones(1));
    const StrategyPlan& sp = plan.strategies[0];
    EXPECT_TRUE(sp.parts.caught);
    EXPECT_EQ(sp.parts.end_depth, 2);
    // The first move closes in; the second lands on the hider. Of the three ways (NW, W, SW
    // first), the first in action order: NW, then SW.
    EXPECT_EQ(env->world->distance(Grid::apply(seeker, plan.action).cell, hider.cell), 1);
    EXPECT_EQ(plan.action, Action::NW);
    EXPECT_EQ(plan.queue, std::vector<Action>{Action::SW});
    EXPECT_EQ(sp.seeker.back().cell, hider.cell);
  }
  // With one step to look ahead no catch is in sight, and the seeker closes in (the distance
  // after one step is 1: value 1).
  RhpConfig c1;
  c1.horizon = 1;
  const Plan one =
      RhpPlanner(*env->bank, *env->cdp, c1).search_merged(seeker, hider, Eigen::VectorXd::Ones(1));
  EXPECT_FALSE(one.strategies[0].parts.caught);
  EXPECT_EQ(env->world->distance(Grid::apply(seeker, one.action).cell, hider.cell), 1);
  EXPECT_DOUBLE_EQ(one.strategies[0].parts.value, 1.0);
}

TEST(RhpPlanner, APredictedCatchUnderAnUnlikelyStrategyDoesNotWinOutright) {
  // The hider at spot "here"; the belief says 99.9% "away". The catch under "here" costs
  // offset / 0.001 = 1000; following "away" costs (value + 1) / 0.999, far less.
  const auto env = tiny_env(kRoom, {{"here", 3, 6}, {"away", 6, 0}});
  const Pose hider{{3, 6}, Heading::W}, seeker{{3, 7}, Heading::W};
  const Eigen::Vector2d belief(0.001, 0.999);
  RhpConfig c;
  c.horizon = 3;
  const Plan plan = RhpPlanner(*env->bank, *env->cdp, c).search_merged(seeker, hider, belief);
  EXPECT_EQ(plan.strategy, 1);
  EXPECT_DOUBLE_EQ(plan.strategies[0].cost, 1.0 / 0.001);
  EXPECT_LT(plan.cost, 20.0);
  // Without the offset 0 / bel is 0 for every bel, and the unlikely catch wins.
  c.cost_offset = 0;
  const Plan bare = RhpPlanner(*env->bank, *env->cdp, c).search_merged(seeker, hider, belief);
  EXPECT_EQ(bare.strategy, 0);
  EXPECT_EQ(bare.action, Action::W);
  EXPECT_EQ(bare.cost, 0.0);
}

TEST(RhpPlanner, TheDistanceBaselineClosesInOnThePredictedHider) {
  // The hider walks east along row 3 to its spot at (3,13), its back to the seeker, who follows.
  const auto env = tiny_env(kRoom, {{"east", 3, 13}});
  const Pose hider{{3, 5}, Heading::E}, seeker{{3, 1}, Heading::E};
  for (int D : {1, 2, 3, 4, 5}) {
    SCOPED_TRACE("D " + std::to_string(D));
    RhpConfig c;
    c.horizon = D;
    c.influence = false;
    const Plan plan =
        RhpPlanner(*env->bank, *env->cdp, c).search_merged(seeker, hider, Eigen::VectorXd::Ones(1));
    const StrategyPlan& sp = plan.strategies[0];
    // The hider's predicted way: straight east, one cell a step.
    for (int d = 0; d <= D; ++d)
      EXPECT_EQ(sp.hider[static_cast<std::size_t>(d)], (Pose{{3, 5 + d}, Heading::E}));
    const Cell end = sp.hider.back().cell;
    // The first action reduces the distance to the predicted hider, and every step after it.
    EXPECT_EQ(env->world->distance(Grid::apply(seeker, plan.action).cell, end),
              env->world->distance(seeker.cell, end) - 1);
    for (int d = 0; d < D; ++d) {
      EXPECT_EQ(env->world->distance(sp.seeker[static_cast<std::size_t>(d) + 1].cell, end),
                env->world->distance(sp.seeker[static_cast<std::size_t>(d)].cell, end) - 1);
    }
    // The distance stays 4 (both move one cell a step), and that is the whole cost.
    EXPECT_EQ(sp.parts.task, 4);
    EXPECT_EQ(sp.parts.cdp_distance, 0);
    EXPECT_EQ(sp.parts.cone_steps, 0);
    EXPECT_DOUBLE_EQ(plan.cost, 4 + c.cost_offset);
    EXPECT_EQ(plan.action, Action::E);
  }
}

TEST(RhpPlanner, TheDistanceBaselineHeadsForTheHidersPredictedEnd) {
  // The hider walks south from (0,7) to its spot at (6,7), where it is at (4,7) after 4 steps;
  // the seeker at (0,0) closes in on that end: 7 steps away, 3 after its 4 moves.
  const auto env = tiny_env(kRoom, {{"south", 6, 7}});
  const Pose hider{{0, 7}, Heading::S}, seeker{{0, 0}, Heading::E};
  RhpConfig c;
  c.horizon = 4;
  c.influence = false;
  const Plan plan =
      RhpPlanner(*env->bank, *env->cdp, c).search_merged(seeker, hider, Eigen::VectorXd::Ones(1));
  const StrategyPlan& sp = plan.strategies[0];
  EXPECT_EQ(sp.hider.back(), (Pose{{4, 7}, Heading::S}));
  const Cell end = sp.hider.back().cell;
  EXPECT_EQ(env->world->distance(Grid::apply(seeker, plan.action).cell, end),
            env->world->distance(seeker.cell, end) - 1);
  EXPECT_EQ(sp.parts.task, 3);
  EXPECT_EQ(env->world->distance(sp.seeker.back().cell, end), 3);
  // E and SE both close in; E comes first in action order.
  EXPECT_EQ(plan.action, Action::E);
}

TEST(RhpPlanner, ABeliefConcentratedOnAStrategyChoosesIt) {
  for (const auto& file : list_map_files(CDP_MAPS_DIR)) {
    SCOPED_TRACE(file.stem().string());
    const Environment& env = shipped(file);
    const int n = env.bank->size();
    Rng rng(21);
    for (int trial = 0; trial < 40 / kScale + 2; ++trial) {
      const Situation s = random_situation(*env.world, n, rng);
      for (bool influence : {true, false}) {
        RhpConfig c;
        c.horizon = 3;
        c.influence = influence;
        const RhpPlanner planner(*env.bank, *env.cdp, c);
        for (int k = 0; k < n; ++k) {
          Eigen::VectorXd b = Eigen::VectorXd::Constant(n, 1e-3 / (n - 1));
          b(k) = 1 - 1e-3;
          EXPECT_EQ(planner.search_merged(s.seeker, s.hider, b).strategy, k) << "trial " << trial;
          EXPECT_EQ(planner.search_tree(s.seeker, s.hider, b).strategy, k) << "trial " << trial;
        }
      }
    }
  }
}

// (c) The merged search's hider model is the behaviour tree.
TEST(RhpPlanner, PredictIsTheBehaviourTree) {
  for (const auto& file : list_map_files(CDP_MAPS_DIR)) {
    SCOPED_TRACE(file.stem().string());
    const Environment& env = shipped(file);
    const World& w = *env.world;
    const RhpPlanner planner(*env.bank, *env.cdp);
    Rng rng(4);
    int seen = 0, remembered = 0, kept = 0, forgotten = 0;
    for (int k = 0; k < 20000 / kScale; ++k) {
      const Situation s = random_situation(w, env.bank->size(), rng);
      std::optional<Pose> estimate;
      switch (rng.uniform_int(0, 2)) {
        case 0:
          break;
        case 1:
          estimate = random_pose(w, rng);
          break;
        default:
          // An estimate whose cone holds the hider, so that the hider keeps evading.
          for (int tries = 0; tries < 200 && !estimate; ++tries) {
            const Pose e = random_pose(w, rng);
            if (w.distance(e.cell, s.hider.cell) <= 8 && w.sees(e, s.hider.cell)) estimate = e;
          }
      }
      const int i = static_cast<int>(rng.uniform_int(0, env.bank->size() - 1));
      HiderMemory memory{estimate};
      const bool sees = w.sees(s.hider, s.seeker.cell);
      const Action a = env.bank->strategy(i).act(
          {s.hider, sees ? std::optional<Pose>(s.seeker) : std::nullopt, 0}, memory);
      const PredictedHider expected{Grid::apply(s.hider, a), memory.seeker_estimate};
      const PredictedHider got = planner.predict(i, {s.hider, estimate}, s.seeker);
      ASSERT_EQ(got, expected) << "strategy " << i << " hider " << text(s.hider) << " seeker "
                               << text(s.seeker) << (estimate ? " with an estimate" : "");
      seen += sees;
      remembered += estimate.has_value();
      kept += estimate && !sees && memory.seeker_estimate.has_value();
      forgotten += estimate && !memory.seeker_estimate.has_value();
    }
    // Every branch of the tree was exercised.
    EXPECT_GT(seen, 0);
    EXPECT_GT(remembered, 0);
    EXPECT_GT(kept, 0);
    EXPECT_GT(forgotten, 0);
  }
}

// (d) The returned tree: the chosen path and the best alternatives.
TEST(RhpPlanner, TheReturnedTreeIsBoundedAndHoldsTheChosenPath) {
  for (const auto& file : list_map_files(CDP_MAPS_DIR)) {
    SCOPED_TRACE(file.stem().string());
    const Environment& env = shipped(file);
    const World& w = *env.world;
    const int n = env.bank->size();
    Rng rng(13);
    for (int k = 0; k < 200 / kScale; ++k) {
      const Situation s = random_situation(w, n, rng);
      RhpConfig c =
          random_config(static_cast<int>(rng.uniform_int(1, 5)), rng.uniform_int(0, 1) == 1, rng);
      c.alternatives = static_cast<int>(rng.uniform_int(0, 9));
      const RhpPlanner planner(*env.bank, *env.cdp, c);
      for (const Plan& plan : {planner.search_merged(s.seeker, s.hider, s.belief),
                               planner.search_tree(s.seeker, s.hider, s.belief)}) {
        SCOPED_TRACE("situation " + std::to_string(k) + " D " + std::to_string(c.horizon) +
                     " alternatives " + std::to_string(c.alternatives));
        const auto& tree = plan.tree;
        ASSERT_FALSE(tree.empty());
        ASSERT_LE(tree.size(), static_cast<std::size_t>((c.alternatives + 1) * c.horizon + 1));
        // The root: depth 0, no parent, the current poses, on the chosen path.
        EXPECT_EQ(tree[0].parent, -1);
        EXPECT_EQ(tree[0].depth, 0);
        EXPECT_EQ(tree[0].seeker, s.seeker);
        EXPECT_EQ(tree[0].hider, std::vector<Pose>(static_cast<std::size_t>(n), s.hider));
        EXPECT_TRUE(tree[0].chosen);
        EXPECT_DOUBLE_EQ(tree[0].cost, plan.cost);
        std::vector<Action> chosen_path;
        std::vector<Action> firsts;
        std::vector<std::vector<PredictedHider>> predicted(tree.size());
        predicted[0].assign(static_cast<std::size_t>(n), PredictedHider{s.hider, std::nullopt});
        for (std::size_t j = 1; j < tree.size(); ++j) {
          const PlanNode& node = tree[j];
          ASSERT_GE(node.parent, 0);
          ASSERT_LT(node.parent, static_cast<int>(j));
          const PlanNode& parent = tree[static_cast<std::size_t>(node.parent)];
          EXPECT_EQ(node.depth, parent.depth + 1);
          EXPECT_LE(node.depth, c.horizon);
          ASSERT_TRUE(w.grid().is_legal(parent.seeker.cell, node.action));
          EXPECT_EQ(node.seeker, Grid::apply(parent.seeker, node.action));
          ASSERT_EQ(static_cast<int>(node.hider.size()), n);
          // Each strategy's hider, predicted one step on from the parent's poses.
          predicted[j].resize(static_cast<std::size_t>(n));
          for (int i = 0; i < n; ++i) {
            const auto u = static_cast<std::size_t>(i);
            predicted[j][u] = planner.predict(
                i, predicted[static_cast<std::size_t>(node.parent)][u], parent.seeker);
            EXPECT_EQ(node.hider[u], predicted[j][u].pose) << "node " << j << " strategy " << i;
          }
          if (node.chosen) {
            EXPECT_TRUE(parent.chosen);
            chosen_path.push_back(node.action);
          }
          if (node.depth == 1) firsts.push_back(node.action);
        }
        std::vector<Action> expected{plan.action};
        expected.insert(expected.end(), plan.queue.begin(), plan.queue.end());
        EXPECT_EQ(chosen_path, expected);
        // The first actions are distinct, the chosen one first, then the alternatives best first.
        ASSERT_FALSE(firsts.empty());
        EXPECT_EQ(firsts.front(), plan.action);
        EXPECT_LE(static_cast<int>(firsts.size()), c.alternatives + 1);
        for (std::size_t a = 0; a < firsts.size(); ++a) {
          for (std::size_t b = a + 1; b < firsts.size(); ++b) EXPECT_NE(firsts[a], firsts[b]);
        }
        double previous = -1;
        for (const PlanNode& node : tree) {
          if (node.depth != 1) continue;
          EXPECT_GE(node.cost, previous);
          previous = node.cost;
        }
        // The chosen path's nodes carry the chosen strategy's hider, as in its StrategyPlan.
        const StrategyPlan& sp = plan.strategies[static_cast<std::size_t>(plan.strategy)];
        int d = 0;
        for (const PlanNode& node : tree) {
          if (!node.chosen) continue;
          EXPECT_EQ(node.seeker, sp.seeker[static_cast<std::size_t>(d)]);
          EXPECT_EQ(node.hider[static_cast<std::size_t>(plan.strategy)],
                    sp.hider[static_cast<std::size_t>(d)]);
          ++d;
        }
        EXPECT_EQ(d, static_cast<int>(sp.actions.size()) + 1);
      }
    }
  }
}

TEST(RhpPlanner, TheTreeKeepsAllFirstActionsWhenAskedAndNoneButTheChosenWithZero) {
  const auto env = tiny_env(kRoom, {{"east", 3, 13}, {"west", 3, 0}});
  // Far apart: no catch within 3 steps; in the open: all 9 first actions legal.
  const Pose hider{{3, 10}, Heading::E}, seeker{{1, 1}, Heading::S};
  for (int alternatives : {0, 1, 3, 8, 20}) {
    RhpConfig c;
    c.horizon = 3;
    c.alternatives = alternatives;
    const Plan plan = RhpPlanner(*env->bank, *env->cdp, c)
                          .search_merged(seeker, hider, Eigen::Vector2d(0.5, 0.5));
    EXPECT_EQ(plan.tree.size(), static_cast<std::size_t>((std::min(alternatives, 8) + 1) * 3 + 1));
  }
}

// (e) Eq. 2 divides by the belief.
TEST(RhpPlanner, TheCostIsDividedByTheBelief) {
  for (const auto& file : list_map_files(CDP_MAPS_DIR)) {
    SCOPED_TRACE(file.stem().string());
    const Environment& env = shipped(file);
    const int n = env.bank->size();
    Rng rng(17);
    for (int k = 0; k < 100 / kScale; ++k) {
      Situation s = random_situation(*env.world, n, rng);
      for (int i = 0; i < n; ++i) s.belief(i) = 0.05 + rng.uniform01();
      s.belief /= s.belief.sum();
      RhpConfig c =
          random_config(static_cast<int>(rng.uniform_int(1, 4)), rng.uniform_int(0, 1) == 1, rng);
      const RhpPlanner planner(*env.bank, *env.cdp, c);
      const Plan before = planner.search_merged(s.seeker, s.hider, s.belief);
      const int j = static_cast<int>(rng.uniform_int(0, n - 1));
      Eigen::VectorXd doubled = s.belief;
      doubled(j) *= 2;  // not normalised again: the planner takes the belief as given
      const Plan after = planner.search_merged(s.seeker, s.hider, doubled);
      for (int i = 0; i < n; ++i) {
        const StrategyPlan &b = before.strategies[static_cast<std::size_t>(i)],
                           &a = after.strategies[static_cast<std::size_t>(i)];
        // The search does not depend on the belief; only the division does.
        EXPECT_EQ(a.actions, b.actions);
        expect_same_parts(a.parts, b.parts, "strategy " + std::to_string(i));
        EXPECT_DOUBLE_EQ(b.cost, (b.parts.value + c.cost_offset) / s.belief(i));
        EXPECT_DOUBLE_EQ(a.cost, i == j ? b.cost / 2 : b.cost);
      }
    }
  }
}

TEST(RhpPlanner, RejectsBadConfigsAndInputs) {
  const auto env = tiny_env(kRoom, {{"east", 3, 13}, {"west", 3, 0}});
  const auto with = [](auto change) {
    RhpConfig c;
    change(c);
    return c;
  };
  const auto make = [&](const RhpConfig& c) { return RhpPlanner(*env->bank, *env->cdp, c); };
  EXPECT_THROW(make(with([](auto& c) { c.horizon = 0; })), std::invalid_argument);
  EXPECT_THROW(make(with([](auto& c) { c.cdp_radius = -1; })), std::invalid_argument);
  EXPECT_THROW(make(with([](auto& c) { c.approach_distance = -1; })), std::invalid_argument);
  EXPECT_THROW(make(with([](auto& c) { c.cone_penalty = -1; })), std::invalid_argument);
  EXPECT_THROW(make(with([](auto& c) { c.alternatives = -1; })), std::invalid_argument);
  EXPECT_THROW(make(with([](auto& c) { c.lambda_cdp = -1; })), std::invalid_argument);
  EXPECT_THROW(make(with([](auto& c) { c.lambda_task = -0.5; })), std::invalid_argument);
  EXPECT_THROW(make(with([](auto& c) { c.cost_offset = -1; })), std::invalid_argument);
  EXPECT_THROW(make(with([](auto& c) { c.lambda_cdp = std::numeric_limits<double>::quiet_NaN(); })),
               std::invalid_argument);
  EXPECT_NO_THROW(make(with([](auto& c) {
    c.horizon = 1;
    c.cost_offset = 0;
    c.alternatives = 0;
  })));
  // A CDP map of another world.
  const auto other = tiny_env({"....", "...."}, {{"a", 0, 0}});
  EXPECT_THROW(RhpPlanner(*env->bank, *other->cdp), std::invalid_argument);
  // A belief of the wrong size.
  const RhpPlanner planner(*env->bank, *env->cdp);
  const Pose h{{3, 6}, Heading::E}, s{{1, 2}, Heading::S};
  EXPECT_THROW(planner.search_merged(s, h, Eigen::VectorXd::Ones(3)), std::invalid_argument);
  EXPECT_THROW(planner.search_tree(s, h, Eigen::VectorXd::Ones(1)), std::invalid_argument);
  // cdp-watch's settings, checked only when it is on; and the belief's size in its search.
  const auto watch = [&](auto change) {
    return with([&](auto& c) {
      c.watch = true;
      change(c);
    });
  };
  EXPECT_THROW(make(watch([](auto& c) { c.lambda_watch = -1; })), std::invalid_argument);
  EXPECT_THROW(
      make(watch([](auto& c) { c.lambda_watch = std::numeric_limits<double>::infinity(); })),
      std::invalid_argument);
  EXPECT_THROW(make(watch([](auto& c) { c.intercept_belief = 0; })), std::invalid_argument);
  EXPECT_THROW(make(watch([](auto& c) { c.intercept_belief = 1.5; })), std::invalid_argument);
  EXPECT_THROW(make(watch([](auto& c) { c.horizon = 92; })), std::invalid_argument);
  EXPECT_NO_THROW(make(with([](auto& c) { c.lambda_watch = -1; })));  // off: not read
  EXPECT_NO_THROW(make(watch([](auto& c) { c.intercept_belief = 1; })));
  const RhpPlanner watching(*env->bank, *env->cdp, watch([](auto&) {}));
  EXPECT_THROW(watching.search_merged(s, h, Eigen::VectorXd::Ones(3)), std::invalid_argument);
  EXPECT_THROW(watching.search_tree(s, h, Eigen::VectorXd::Ones(1)), std::invalid_argument);
}

}  // namespace
}  // namespace cdp
