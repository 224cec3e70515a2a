// The desktop client's logic without a window: the snapshot the network thread builds, the RHP
// tree's outline, the heatmap's colours, the first-person ray cast, the hider's controls, the
// server URL and room choice, and replay of a session log (its indexing, and that it rebuilds
// the game and its plans exactly, or says where it cannot).

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <set>

#include "cdp/hider/strategy.hpp"
#include "cdp/inference/environment.hpp"
#include "cdp/io/map_file.hpp"
#include "cdp/session/session_log.hpp"
#include "logic/first_person.hpp"
#include "logic/heatmap.hpp"
#include "logic/hider_input.hpp"
#include "logic/tree_layout.hpp"
#include "logic/watch_view.hpp"
#include "model/snapshot.hpp"
#include "net/connection.hpp"
#include "net/ws_url.hpp"
#include "replay/replay.hpp"

namespace cdp::client {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using session::ServerMessage;

std::shared_ptr<const Environment> environment(const std::string& name) {
  return Environment::build(load_map_file(resolve_map(name, CDP_MAPS_DIR)));
}

ServerMessage parsed(const json& j) {
  auto p = session::parse_server_message(j.dump());
  if (!p) throw std::runtime_error(p.error().message);
  return p.value();
}

// ---- the snapshot -----------------------------------------------------------------------------

Snapshot inspector_snapshot(const Environment& env) {
  Snapshot s;
  session::WelcomeMessage w;
  w.role = Role::Inspector;
  w.room = "ROOM1";
  w.map = session::map_layout(env.world->map());
  w.status = "running";
  for (const auto& st : env.bank->strategies()) w.strategies.push_back(st.name());
  EXPECT_FALSE(apply_message(s, parsed(session::to_json(w))));
  return s;
}

session::InspectMessage inspect_at(const Environment& env, int step, double first_p) {
  session::InspectMessage m;
  m.step = step;
  m.hider = {env.world->cell_of(0), Heading::E};
  m.seeker = {env.world->cell_of(1), Heading::W};
  const int n = env.bank->size();
  for (int i = 0; i < n; ++i)
    m.belief.emplace_back(env.bank->strategy(i).name(), i == 0 ? first_p : (1 - first_p) / (n - 1));
  m.mode = "explore";
  m.status = "running";
  return m;
}

TEST(Snapshot, InspectorHistoryAndLatestPlan) {
  const auto env = environment("small-dense-room");
  Snapshot s = inspector_snapshot(*env);
  ASSERT_TRUE(s.map);
  EXPECT_EQ(s.map->rows, env->world->grid().rows());
  const auto v0 = s.version;
  EXPECT_FALSE(apply_message(s, parsed(session::to_json(inspect_at(*env, 0, 0.2)))));
  EXPECT_GT(s.version, v0);

  RhpPlanner planner(*env->bank, *env->cdp);
  const Eigen::VectorXd belief =
      Eigen::VectorXd::Constant(env->bank->size(), 1.0 / env->bank->size());
  const Plan plan = planner.search_merged({{12, 12}, Heading::N}, {{9, 9}, Heading::S}, belief);
  auto planned = inspect_at(*env, 1, 0.4);
  planned.mode = "plan";
  planned.plan = session::plan_view(plan, *env->bank);
  EXPECT_FALSE(apply_message(s, parsed(session::to_json(planned))));
  EXPECT_FALSE(apply_message(s, parsed(session::to_json(inspect_at(*env, 2, 0.6)))));
  ASSERT_EQ(s.history.size(), 3u);
  EXPECT_DOUBLE_EQ(s.history[2].belief[0], 0.6);
  // The latest plan stays shown, with the step it came from.
  ASSERT_TRUE(s.plan);
  EXPECT_EQ(s.plan_step, 1);
  EXPECT_EQ(s.plan->tree.size(), plan.tree.size());
  EXPECT_EQ(s.step(), 2);
  // A step seen again (a rejoin) replaces the history's tail instead of doubling it.
  EXPECT_FALSE(apply_message(s, parsed(session::to_json(inspect_at(*env, 2, 0.7)))));
  ASSERT_EQ(s.history.size(), 3u);
  EXPECT_DOUBLE_EQ(s.history[2].belief[0], 0.7);
}

TEST(Snapshot, RefusesWhatContradictsTheMap) {
  const auto env = environment("small-dense-room");
  Snapshot s = inspector_snapshot(*env);
  auto m = inspect_at(*env, 0, 0.5);
  m.seeker.cell = {400, 3};
  const auto before = s.inspect;
  const auto error = apply_message(s, parsed(session::to_json(m)));
  ASSERT_TRUE(error);
  EXPECT_NE(error->find("seeker"), std::string::npos) << *error;
  EXPECT_NE(error->find("[400,3]"), std::string::npos) << *error;
  EXPECT_FALSE(s.inspect);
  ASSERT_EQ(s.errors.size(), 1u);
  m = inspect_at(*env, 0, 0.5);
  m.belief.pop_back();
  EXPECT_TRUE(apply_message(s, parsed(session::to_json(m))));
  // A state before any welcome has no map to be drawn on.
  Snapshot fresh;
  session::StateMessage st;
  st.status = "running";
  EXPECT_TRUE(apply_message(fresh, parsed(session::to_json(st))));
}

TEST(Snapshot, HiderRemembersWhatItSawOfAHiddenMap) {
  const auto env = environment("small-dense-room");
  Snapshot s;
  session::WelcomeMessage w;
  w.role = Role::Hider;
  w.room = "R";
  w.map = session::map_layout(env->world->map(), false);
  w.show_map = false;
  w.status = "waiting";
  ASSERT_FALSE(apply_message(s, parsed(session::to_json(w))));
  EXPECT_FALSE(s.map->has_layout());
  EXPECT_EQ(s.symbol_at({3, 3}), ' ');
  session::StateMessage st;
  st.hider = {{3, 4}, Heading::N};
  st.view = {{3, 4}, {2, 4}};
  st.blocked_in_view = std::vector<std::pair<Cell, char>>{{{1, 4}, 'B'}, {{0, 4}, '#'}};
  st.status = "running";
  ASSERT_FALSE(apply_message(s, parsed(session::to_json(st))));
  EXPECT_EQ(s.symbol_at({1, 4}), 'B');
  EXPECT_EQ(s.symbol_at({0, 4}), '#');
  EXPECT_EQ(s.symbol_at({2, 4}), ' ');
  EXPECT_FALSE(s.state->seeker);  // nothing the server did not send
  EXPECT_EQ(s.symbol_at({-1, 0}), '#');
  session::StateMessage later = st;
  later.step = 1;
  later.blocked_in_view = std::vector<std::pair<Cell, char>>{};
  ASSERT_FALSE(apply_message(s, parsed(session::to_json(later))));
  EXPECT_EQ(s.symbol_at({1, 4}), 'B');  // remembered
}

TEST(Snapshot, EndAndErrorsAreKept) {
  Snapshot s;
  ASSERT_FALSE(apply_message(s, parsed(session::end_message("escaped", 100))));
  EXPECT_EQ(s.end->outcome, "escaped");
  EXPECT_EQ(s.status, "ended");
  for (int i = 0; i < 20; ++i)
    apply_message(s, parsed(session::error_message(session::ErrorCode::OutOfTurn,
                                                   "late " + std::to_string(i))));
  EXPECT_EQ(s.errors.size(), kMaxErrorsKept);
  EXPECT_NE(s.errors.back().find("late 19"), std::string::npos);
  EXPECT_NE(s.errors.back().find("out_of_turn"), std::string::npos);
}

// ---- the tree explorer's outline --------------------------------------------------------------

session::PlanView small_tree() {
  // root -> a (chosen, cost 2) -> a1 (chosen) ; root -> b (cost 1) -> b1 ; root -> c (cost 3)
  session::PlanView p;
  auto node = [&](int parent, int depth, double cost, bool chosen) {
    session::PlanNodeView n;
    n.parent = parent;
    n.depth = depth;
    n.cost = cost;
    n.chosen = chosen;
    p.tree.push_back(n);
  };
  node(-1, 0, 2, true);  // 0
  node(0, 1, 3, false);  // 1 c
  node(0, 1, 2, true);   // 2 a
  node(0, 1, 1, false);  // 3 b
  node(2, 2, 2, true);   // 4 a1
  node(3, 2, 1, false);  // 5 b1
  return p;
}

std::vector<int> nodes_of(const std::vector<TreeRow>& rows) {
  std::vector<int> out;
  for (const auto& r : rows) out.push_back(r.node);
  return out;
}

TEST(TreeLayout, ChosenPathFirstThenByCost) {
  const TreeLayout t(small_tree());
  EXPECT_EQ(t.chosen_path(), (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(t.children(0), (std::vector<int>{2, 3, 1}));
  const auto rows = t.rows(t.default_expanded());
  EXPECT_EQ(nodes_of(rows), (std::vector<int>{0, 2, 4, 3, 1}));
  EXPECT_EQ(rows[2].depth, 2);
  EXPECT_TRUE(rows[1].chosen);
  EXPECT_FALSE(rows[3].chosen);
  EXPECT_TRUE(rows[3].has_children);
  EXPECT_FALSE(rows[3].expanded);
  EXPECT_FALSE(rows[4].has_children);
}

TEST(TreeLayout, ExpandAndCollapse) {
  const TreeLayout t(small_tree());
  EXPECT_EQ(nodes_of(t.rows({})), (std::vector<int>{0}));
  EXPECT_EQ(nodes_of(t.rows({0})), (std::vector<int>{0, 2, 3, 1}));
  EXPECT_EQ(nodes_of(t.rows({0, 3})), (std::vector<int>{0, 2, 3, 5, 1}));
  // A collapsed parent hides its expanded children.
  EXPECT_EQ(nodes_of(t.rows({2, 3})), (std::vector<int>{0}));
  EXPECT_EQ(t.rows({}).front().expanded, false);
  EXPECT_TRUE(TreeLayout(session::PlanView{}).rows({0}).empty());
}

TEST(TreeLayout, ThePlannersTreeHasItsChosenPathToFullDepth) {
  const auto env = environment("small-dense-room");
  RhpPlanner planner(*env->bank, *env->cdp);
  const Eigen::VectorXd belief =
      Eigen::VectorXd::Constant(env->bank->size(), 1.0 / env->bank->size());
  const Plan plan = planner.search_merged({{12, 12}, Heading::N}, {{9, 9}, Heading::S}, belief);
  const auto view = session::parse_plan(session::to_json(session::plan_view(plan, *env->bank)));
  ASSERT_TRUE(view.ok());
  const TreeLayout t(view.value());
  ASSERT_FALSE(t.chosen_path().empty());
  const auto& last = view.value().tree[static_cast<std::size_t>(t.chosen_path().back())];
  EXPECT_EQ(last.depth, static_cast<int>(t.chosen_path().size()) - 1);
  EXPECT_EQ(view.value().tree[static_cast<std::size_t>(t.chosen_path()[1])].action, plan.action);
  std::set<int> all;
  for (int i = 0; i < t.size(); ++i) all.insert(i);
  EXPECT_EQ(t.rows(all).size(), plan.tree.size());
}

TEST(WatchView, ShownForCdpWatchOrAPlanWithWatchData) {
  // The cdp planner's plan, read back: no watch data, so a cdp or distance page shows none.
  const auto env = environment("small-dense-room");
  RhpPlanner planner(*env->bank, *env->cdp);
  const Eigen::VectorXd belief =
      Eigen::VectorXd::Constant(env->bank->size(), 1.0 / env->bank->size());
  Plan plan = planner.search_merged({{12, 12}, Heading::N}, {{9, 9}, Heading::S}, belief);
  auto view = [&] { return session::plan_view(plan, *env->bank); };
  EXPECT_FALSE(shows_watch(view(), std::string("cdp")));
  EXPECT_FALSE(shows_watch(view(), std::nullopt));
  EXPECT_TRUE(shows_watch(view(), std::string(kWatchMethod)));
  plan.tree.at(1).watched = true;
  EXPECT_TRUE(shows_watch(view(), std::string("cdp")));
  plan.tree.at(1).watched = false;
  plan.strategies.at(0).parts.intercept = true;
  EXPECT_TRUE(shows_watch(view(), std::nullopt));
}

TEST(WatchView, EntropyInNatsWithTwoDecimals) {
  EXPECT_EQ(milli_nats_text(1386), "1.39");
  EXPECT_EQ(milli_nats_text(0), "0.00");
  EXPECT_EQ(nats_text(0.6931), "0.69");
}

// ---- heatmap colours --------------------------------------------------------------------------

TEST(Heatmap, ClearAtZeroAndCdpsApartFromTheRest) {
  EXPECT_EQ(heat_colour(0, 10, 4).a, 0);
  const int theta = 4, top = 9;
  // Below theta: opacity and red grow with the divergence; a CDP is more opaque than any other.
  for (int d = 1; d < theta - 1; ++d) {
    EXPECT_LT(heat_colour(d, top, theta).a, heat_colour(d + 1, top, theta).a);
    EXPECT_LE(heat_colour(d, top, theta).r, heat_colour(d + 1, top, theta).r);
  }
  for (int d = theta; d <= top; ++d) {
    const Rgba c = heat_colour(d, top, theta);
    EXPECT_GT(c.a, heat_colour(theta - 1, top, theta).a) << d;
    EXPECT_GT(c.r, 200) << d;  // orange to red
    EXPECT_LT(c.b, 60) << d;
  }
  EXPECT_GT(heat_colour(theta - 1, top, theta).g, heat_colour(top, top, theta).g);  // yellow vs red
  // A map whose largest divergence is theta still shows its CDPs as CDPs.
  EXPECT_GT(heat_colour(4, 4, 4).r, 200);
  EXPECT_LT(heat_colour(3, 4, 4).a, heat_colour(4, 4, 4).a);
}

TEST(Heatmap, RampEndsAndPacking) {
  EXPECT_EQ(heat_ramp(0), (Rgba{30, 60, 200, 255}));
  EXPECT_EQ(heat_ramp(1), (Rgba{230, 40, 30, 255}));
  EXPECT_EQ(heat_ramp(-3), heat_ramp(0));
  EXPECT_EQ(heat_ramp(7), heat_ramp(1));
  EXPECT_EQ(pack(Rgba{1, 2, 3, 4}), 0x04030201u);
}

// ---- the first-person view --------------------------------------------------------------------

// A corridor: row 1 from column 1 to 8, a wall at column 9, an object 'B' at [1, 6] when asked.
SymbolAt corridor(bool with_object) {
  return [with_object](Cell c) {
    if (c.row != 1 || c.col < 1 || c.col > 8) return '#';
    if (with_object && c.col == 6) return 'B';
    return '.';
  };
}

TEST(FirstPerson, RaysStopAtWallsAndObjects) {
  const FieldOfView fov{90.0, 10.0};
  const auto hits = cast_view(corridor(false), {{1, 2}, Heading::E}, fov, 9);
  ASSERT_EQ(hits.size(), 9u);
  // The middle ray runs along the corridor: from the centre of column 2 to the face of column 9.
  EXPECT_TRUE(hits[4].hit);
  EXPECT_NEAR(hits[4].distance, 6.5, 1e-9);
  EXPECT_EQ(hits[4].symbol, '#');
  EXPECT_TRUE(hits[4].vertical_face);
  // The outer rays meet the corridor's side walls half a cell away, at 45 degrees.
  EXPECT_TRUE(hits[0].hit);
  EXPECT_LT(hits[0].distance, 1.0);
  EXPECT_FALSE(hits[0].vertical_face);
  const auto blocked = cast_view(corridor(true), {{1, 2}, Heading::E}, fov, 9);
  EXPECT_EQ(blocked[4].symbol, 'B');
  EXPECT_NEAR(blocked[4].distance, 3.5, 1e-9);
}

TEST(FirstPerson, NothingBeyondTheConesRange) {
  const FieldOfView short_fov{90.0, 3.0};
  const auto hits = cast_view(corridor(false), {{1, 2}, Heading::E}, short_fov, 9);
  EXPECT_FALSE(hits[4].hit);
  EXPECT_NEAR(hits[4].distance, 3.0, 1e-9);
  // Facing west the wall at column 0 is 1.5 cells away.
  const auto west = cast_view(corridor(false), {{1, 2}, Heading::W}, short_fov, 9);
  EXPECT_TRUE(west[4].hit);
  EXPECT_NEAR(west[4].distance, 1.5, 1e-9);
}

TEST(FirstPerson, SpriteOnlyInsideTheCone) {
  const FieldOfView fov{90.0, 8.0};
  const Pose hider{{5, 5}, Heading::N};
  const auto ahead = place_sprite(hider, {2, 5}, fov);
  ASSERT_TRUE(ahead);
  EXPECT_NEAR(ahead->x, 0.5, 1e-9);
  EXPECT_NEAR(ahead->distance, 3, 1e-9);
  const auto left = place_sprite(hider, {3, 4}, fov);  // north-west of the hider: left of centre
  ASSERT_TRUE(left);
  EXPECT_LT(left->x, 0.5);
  EXPECT_TRUE(place_sprite(hider, {3, 3}, fov));    // on the cone's edge (45 degrees)
  EXPECT_FALSE(place_sprite(hider, {5, 3}, fov));   // due west: outside
  EXPECT_FALSE(place_sprite(hider, {7, 5}, fov));   // behind
  EXPECT_FALSE(place_sprite(hider, {-5, 5}, fov));  // too far
}

// ---- the hider's controls ---------------------------------------------------------------------

TEST(HiderInput, StickPadAndRelativeMoves) {
  EXPECT_FALSE(action_from_stick(0.1, 0.2));
  EXPECT_EQ(action_from_stick(0, -1), Action::N);  // GLFW's y grows downwards
  EXPECT_EQ(action_from_stick(1, 0), Action::E);
  EXPECT_EQ(action_from_stick(0.7, -0.7), Action::NE);
  EXPECT_EQ(action_from_stick(-0.7, 0.7), Action::SW);
  EXPECT_EQ(action_from_stick(-1, 0.1), Action::W);
  EXPECT_EQ(action_from_pad(true, false, false, true), Action::NE);
  EXPECT_EQ(action_from_pad(false, true, false, false), Action::S);
  EXPECT_FALSE(action_from_pad(true, true, false, false));
  EXPECT_EQ(relative_move(Heading::N, 0), Action::N);
  EXPECT_EQ(relative_move(Heading::N, 2), Action::W);  // left of north
  EXPECT_EQ(relative_move(Heading::N, -2), Action::E);
  EXPECT_EQ(relative_move(Heading::E, 4), Action::W);   // back
  EXPECT_EQ(relative_move(Heading::SE, 1), Action::E);  // forward-left of south-east
  EXPECT_EQ(relative_move(Heading::E, -1), Action::SE);
}

// ---- the server's address and the room ----------------------------------------------------------

TEST(WsUrl, ReadsAndRefusesByName) {
  const auto u = parse_ws_url("ws://127.0.0.1:8080/ws");
  ASSERT_TRUE(std::holds_alternative<WsUrl>(u));
  EXPECT_EQ(std::get<WsUrl>(u).host, "127.0.0.1");
  EXPECT_EQ(std::get<WsUrl>(u).port, "8080");
  EXPECT_EQ(std::get<WsUrl>(u).target, "/ws");
  const auto d = parse_ws_url("ws://lab-pc");
  ASSERT_TRUE(std::holds_alternative<WsUrl>(d));
  EXPECT_EQ(std::get<WsUrl>(d).port, "80");
  EXPECT_EQ(std::get<WsUrl>(d).target, "/ws");
  const auto v6 = parse_ws_url("ws://[::1]:9000/ws");
  ASSERT_TRUE(std::holds_alternative<WsUrl>(v6));
  EXPECT_EQ(std::get<WsUrl>(v6).host, "::1");
  EXPECT_EQ(std::get<WsUrl>(v6).port, "9000");
  for (const char* bad :
       {"http://127.0.0.1:8080/ws", "wss://host/ws", "ws://", "ws://host:0/ws", "ws://host:99999",
        "ws://host:80x/ws", "ws://us@host/ws", "ws://ho st/ws", "127.0.0.1:8080"}) {
    const auto r = parse_ws_url(bad);
    ASSERT_TRUE(std::holds_alternative<std::string>(r)) << bad;
    EXPECT_NE(std::get<std::string>(r).find(std::string(bad).substr(0, 10)), std::string::npos)
        << std::get<std::string>(r);
  }
}

TEST(PickRoom, EachRoleItsRoom) {
  const std::string rooms = R"([
    {"code":"AAAAA","hider":"simulated","status":"ended"},
    {"code":"BBBBB","hider":"person","status":"waiting"},
    {"code":"CCCCC","hider":"simulated","status":"running"},
    {"code":"DDDDD","hider":"person","status":"running"}])";
  EXPECT_EQ(pick_room(rooms, Role::Inspector).room, "DDDDD");
  EXPECT_EQ(pick_room(rooms, Role::Hider).room, "BBBBB");
  EXPECT_EQ(
      pick_room(R"([{"code":"AAAAA","hider":"simulated","status":"ended"}])", Role::Inspector).room,
      "AAAAA");
  const RoomPick none =
      pick_room(R"([{"code":"AAAAA","hider":"simulated","status":"ended"}])", Role::Hider);
  EXPECT_FALSE(none.room);
  EXPECT_NE(none.why.find("--room"), std::string::npos);
  EXPECT_FALSE(pick_room("{}", Role::Inspector).room);
  EXPECT_FALSE(pick_room("[]", Role::Inspector).room);
}

// ---- replay -----------------------------------------------------------------------------------

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "cdp-client-test-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct LoggedGame {
  std::int64_t session = 0;
  int steps = 0;
  int planned_steps = 0;
  std::vector<std::vector<double>> beliefs;
};

// Plays one game as a room plays it (the same order of draws from one seeded generator: the
// start, then the seeker's choices; a simulated hider) and logs it as the room does.
LoggedGame play_and_log(session::SessionLog& log, const std::string& map, const std::string& method,
                        int strategy, std::uint64_t seed, int step_limit) {
  const auto env = environment(map);
  SeekerConfig config;
  config.rhp.influence = method == "cdp";
  Rng rng(seed);
  Match match = Match::random_start(env->world, rng, step_limit);
  auto seeker = make_seeker(method, *env->bank, *env->cdp, config);
  SimulatedHider hider(env->bank->strategy(strategy));
  session::SessionInfo info;
  info.room = "TEST1";
  info.map = map;
  info.method = method;
  info.hider_kind = "simulated";
  info.strategy_asked = env->bank->strategy(strategy).name();
  info.seed = seed;
  info.step_limit = step_limit;
  info.config_json = seeker_config_json(config);
  info.started_at = "2026-01-01T00:00:00.000Z";
  LoggedGame game;
  game.session = log.begin_session(info);
  while (!match.over()) {
    const Action s = seeker->act(match.seeker_observation(), rng);
    const Action h = hider.act(match.hider_observation());
    match.step(h, s);
    session::StepRecord r;
    r.step = match.state().step;
    r.hider_row = match.state().hider.cell.row;
    r.hider_col = match.state().hider.cell.col;
    r.hider_heading = static_cast<int>(match.state().hider.heading);
    r.seeker_row = match.state().seeker.cell.row;
    r.seeker_col = match.state().seeker.cell.col;
    r.seeker_heading = static_cast<int>(match.state().seeker.heading);
    r.hider_sees_seeker = match.hider_sees_seeker();
    r.seeker_sees_hider = match.seeker_sees_hider();
    r.hider_action = std::string(action_name(h));
    r.seeker_action = std::string(action_name(s));
    const Eigen::VectorXd p = seeker->belief()->probabilities();
    r.belief.assign(p.data(), p.data() + p.size());
    r.planning_ms = 1.5;
    r.seeker_mode = std::string(seeker->last_mode());
    game.planned_steps += r.seeker_mode == "plan" ? 1 : 0;
    game.beliefs.push_back(r.belief);
    log.append_step(game.session, r);
  }
  game.steps = match.state().step;
  log.end_session(game.session, std::string(outcome_name(match.state().outcome)), game.steps,
                  "2026-01-01T00:01:00.000Z");
  return game;
}

TEST(Replay, RebuildsTheGameAndItsPlans) {
  TempDir dir;
  const fs::path db = dir.path() / "sessions.sqlite";
  LoggedGame game;
  {
    session::SessionLog log(db);
    play_and_log(log, "small-dense-room", "distance", 1, 11, 60);
    game = play_and_log(log, "small-dense-room", "cdp", 2, 5, 100);
  }
  ASSERT_GT(game.planned_steps, 0) << "pick a seed where the seeker plans at least once";
  const Replay r(db, game.session, CDP_MAPS_DIR);
  EXPECT_FALSE(r.diverged_at()) << r.divergence();
  ASSERT_EQ(r.frame_count(), game.steps + 1);
  int plans = 0;
  for (int f = 1; f < r.frame_count(); ++f) {
    const ReplayStep& st = r.step(f);
    EXPECT_EQ(st.inspect.step, f);
    plans += st.plan ? 1 : 0;
    EXPECT_EQ(st.plan.has_value(), st.inspect.mode == "plan") << f;
    ASSERT_EQ(st.inspect.belief.size(), game.beliefs[static_cast<std::size_t>(f - 1)].size());
    EXPECT_DOUBLE_EQ(st.inspect.belief[0].second, game.beliefs[static_cast<std::size_t>(f - 1)][0]);
  }
  EXPECT_EQ(plans, game.planned_steps);
  EXPECT_EQ(r.step(0).inspect.mode, "start");
  EXPECT_NE(r.title().find("session " + std::to_string(game.session)), std::string::npos);

  // The snapshot at a frame: history up to it, the latest plan at or before it, the end only at
  // the last frame.
  const int mid = r.frame_count() / 2;
  const Snapshot s = r.snapshot(mid);
  EXPECT_EQ(s.role, Role::Inspector);
  EXPECT_EQ(s.history.size(), static_cast<std::size_t>(mid + 1));
  EXPECT_EQ(s.step(), mid);
  EXPECT_LE(s.plan_step, mid);
  EXPECT_FALSE(s.end);
  ASSERT_TRUE(s.cdp);
  EXPECT_TRUE(r.snapshot(r.frame_count() - 1).end);
  EXPECT_EQ(r.snapshot(-5).step(), 0);
  EXPECT_EQ(r.snapshot(100000).step(), game.steps);
}

TEST(Replay, TheHidersViewHoldsOnlyWhatTheHiderWasSent) {
  TempDir dir;
  const fs::path db = dir.path() / "sessions.sqlite";
  LoggedGame game;
  {
    session::SessionLog log(db);
    game = play_and_log(log, "small-dense-room", "cdp", 2, 5, 100);
  }
  const Replay r(db, game.session, CDP_MAPS_DIR);
  const auto env = environment("small-dense-room");
  int in_view = 0;
  for (int f = 0; f < r.frame_count(); ++f) {
    const Snapshot h = r.snapshot(f, Role::Hider);
    EXPECT_EQ(h.role, Role::Hider);
    EXPECT_FALSE(h.inspect);
    EXPECT_FALSE(h.plan);
    EXPECT_FALSE(h.cdp);
    EXPECT_TRUE(h.history.empty());
    ASSERT_TRUE(h.state);
    const InspectMessage& truth = r.step(f).inspect;
    EXPECT_EQ(h.state->hider, truth.hider);
    // The seeker exactly when the hider saw it, as the server's state carries it.
    EXPECT_EQ(h.state->seeker.has_value(), env->world->sees(truth.hider, truth.seeker.cell)) << f;
    if (f > 0) {
      EXPECT_EQ(h.state->seeker.has_value(), truth.hider_sees_seeker) << f;
    }
    if (h.state->seeker) {
      EXPECT_EQ(*h.state->seeker, truth.seeker);
      ++in_view;
    }
    for (const Cell& c : h.state->view) EXPECT_TRUE(env->world->playable(c));
    EXPECT_FALSE(h.state->view.empty());
  }
  EXPECT_GT(in_view, 0) << "pick a game in which the hider sees the seeker";
}

TEST(Replay, ClampsTheTimeline) {
  EXPECT_EQ(Replay::clamp_frame(-1, 10), 0);
  EXPECT_EQ(Replay::clamp_frame(3, 10), 3);
  EXPECT_EQ(Replay::clamp_frame(10, 10), 9);
  EXPECT_EQ(Replay::clamp_frame(5, 0), 0);
}

TEST(Replay, SaysWhereALogDiffersFromItsReplay) {
  TempDir dir;
  const fs::path db = dir.path() / "sessions.sqlite";
  LoggedGame game;
  {
    session::SessionLog log(db);
    game = play_and_log(log, "small-dense-room", "cdp", 2, 5, 100);
  }
  ASSERT_GE(game.steps, 4);
  {
    // The log says the game was played with another seed: the replayed start differs.
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(db.string().c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, "UPDATE sessions SET seed = '6'", nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(raw);
  }
  const Replay r(db, game.session, CDP_MAPS_DIR);
  ASSERT_TRUE(r.diverged_at());
  EXPECT_NE(r.divergence().find("step"), std::string::npos);
  // The logged values are still shown, without plans from the divergence on.
  EXPECT_EQ(r.frame_count(), game.steps + 1);
  for (int f = *r.diverged_at(); f < r.frame_count(); ++f) EXPECT_FALSE(r.step(f).plan);
}

TEST(Replay, BadInputNamesWhatIsWrong) {
  TempDir dir;
  const fs::path db = dir.path() / "sessions.sqlite";
  auto message_of = [&](const fs::path& file, std::int64_t session) {
    try {
      Replay r(file, session, CDP_MAPS_DIR);
    } catch (const ReplayError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message_of(dir.path() / "none.sqlite", 1).find("does not exist"), std::string::npos);
  {
    session::SessionLog log(db);
    play_and_log(log, "small-dense-room", "random", 0, 3, 10);
  }
  const std::string m = message_of(db, 42);
  EXPECT_NE(m.find("no session 42"), std::string::npos) << m;
  EXPECT_NE(m.find("it has 1"), std::string::npos) << m;
  EXPECT_THROW(parse_seeker_config("{}"), ReplayError);
  try {
    parse_seeker_config(R"({"rhp":{"horizon":5},"belief":{},"search":"merged"})");
    FAIL();
  } catch (const ReplayError& e) {
    EXPECT_NE(std::string(e.what()).find("rhp.lambda_cdp"), std::string::npos) << e.what();
  }
  SeekerConfig c;
  c.rhp.horizon = 3;
  c.belief.likelihood = Likelihood::Action;
  c.search = SearchKind::Tree;
  const SeekerConfig back = parse_seeker_config(seeker_config_json(c));
  EXPECT_EQ(back.rhp.horizon, 3);
  EXPECT_EQ(back.belief.likelihood, Likelihood::Action);
  EXPECT_EQ(back.search, SearchKind::Tree);
  EXPECT_EQ(seeker_config_json(back), seeker_config_json(c));
}

// The cdp-watch settings: a log from before them replays with watch off, one with them keeps
// them, and one of the wrong kind is refused by name.
TEST(Replay, ReadsTheWatchSettingsWhenLogged) {
  const json logged = json::parse(seeker_config_json(SeekerConfig{}));
  json old = logged;
  for (const char* key : {"watch", "lambda_watch", "intercept_belief"}) old["rhp"].erase(key);
  const SeekerConfig defaults = parse_seeker_config(old.dump());
  EXPECT_FALSE(defaults.rhp.watch);
  EXPECT_DOUBLE_EQ(defaults.rhp.lambda_watch, RhpConfig{}.lambda_watch);
  EXPECT_DOUBLE_EQ(defaults.rhp.intercept_belief, RhpConfig{}.intercept_belief);

  json watch = logged;
  watch["rhp"]["watch"] = true;
  watch["rhp"]["lambda_watch"] = 2.5;
  watch["rhp"]["intercept_belief"] = 0.75;
  const SeekerConfig c = parse_seeker_config(watch.dump());
  EXPECT_TRUE(c.rhp.watch);
  EXPECT_DOUBLE_EQ(c.rhp.lambda_watch, 2.5);
  EXPECT_DOUBLE_EQ(c.rhp.intercept_belief, 0.75);

  auto error_of = [&](const char* key, const json& value) {
    json bad = logged;
    bad["rhp"][key] = value;
    try {
      parse_seeker_config(bad.dump());
    } catch (const ReplayError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("watch", 1), "config_json: \"rhp.watch\" must be true or false");
  EXPECT_EQ(error_of("lambda_watch", "1"), "config_json: \"rhp.lambda_watch\" must be a number");
  EXPECT_EQ(error_of("intercept_belief", nullptr),
            "config_json: \"rhp.intercept_belief\" must be a number");
}

}  // namespace
}  // namespace cdp::client
