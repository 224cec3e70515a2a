// The first-person view's ray cast: rays stop at walls and objects and at the cone's range, a
// straight wall draws straight, the seeker's sprite is placed by the columns' own projection and
// only when it is inside the cone, and hidden where a wall is nearer. The depths on every shipped
// map are the web client's too (tests/clients/first-person-depths.json, which this test writes
// with CDP_UPDATE_GOLDEN=1 and the web's unit tests read).

#include "logic/first_person.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "cdp/io/map_file.hpp"
#include "cdp/session/protocol.hpp"
#include "cdp/util/rng.hpp"
#include "model/style.hpp"

namespace cdp::client::test {
namespace {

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

// Facing a straight wall head-on, every column's depth along the heading is the wall's distance:
// with columns spaced evenly by angle they would differ, and the wall would bow.
TEST(FirstPerson, AStraightWallDrawsStraight) {
  const auto open_room = [](Cell c) { return c.col >= 12 || c.col < 0 || c.row < 0 ? '#' : '.'; };
  const FieldOfView fov{90.0, 20.0};
  const auto hits = cast_view(open_room, {{10, 4}, Heading::E}, fov, 40);
  for (const RayHit& h : hits) {
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.distance, 7.5, 1e-9);  // from the centre of column 4 to the face of column 12
  }
  // The columns lie evenly on the image plane: tan(offset) steps by the same amount.
  const double step = std::tan(column_offset(0, 40, fov)) - std::tan(column_offset(1, 40, fov));
  for (int i = 1; i + 1 < 40; ++i)
    EXPECT_NEAR(std::tan(column_offset(i, 40, fov)) - std::tan(column_offset(i + 1, 40, fov)), step,
                1e-12);
}

// The sprite lands in the column whose ray passes through it, and is hidden where a nearer wall
// stands in front of it.
TEST(FirstPerson, TheSpriteIsInItsRaysColumnAndHiddenBehindNearerWalls) {
  const FieldOfView fov{90.0, 10.0};
  const Pose hider{{5, 5}, Heading::N};
  const int columns = 60;
  const auto place = place_sprite(hider, {2, 7}, fov);  // ahead and to the right
  ASSERT_TRUE(place);
  const int column = static_cast<int>(place->x * columns);
  // That column's ray passes within half a column of the sprite's centre.
  const double a =
      heading_degrees(Heading::N) * std::numbers::pi / 180 + column_offset(column, columns, fov);
  const double bearing = std::atan2(3.0, 2.0);  // up 3 rows, right 2 columns, from east
  EXPECT_NEAR(a, bearing, (column_offset(0, columns, fov) - column_offset(1, columns, fov)));
  // A wall nearer than the sprite in columns 20..29, farther elsewhere.
  std::vector<RayHit> hits(static_cast<std::size_t>(columns));
  for (int i = 0; i < columns; ++i)
    hits[static_cast<std::size_t>(i)] = {true, i >= 20 && i < 30 ? 1.0 : 9.0, '#', false, {}, 0};
  const auto runs = sprite_runs(hits, hits, place->distance, 15, 40);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0], (SpriteRun{15, 19, std::nullopt}));
  EXPECT_EQ(runs[1], (SpriteRun{30, 40, std::nullopt}));
  EXPECT_TRUE(sprite_runs(hits, hits, 0.5, 20, 29).size() == 1u);  // nearer than that wall
}

// An object nearer than the sprite hides only its lower part: the run says how near the object
// is. A wall behind the object but nearer than the sprite hides it all.
TEST(FirstPerson, TheSpriteRisesOverANearerObjectButNotOverAWall) {
  std::vector<RayHit> hits(10, RayHit{true, 9.0, '#', false, {}, 0});
  std::vector<RayHit> walls = hits;
  // An object face at a slant: 2.0, 2.1 and 2.2 deep in three columns, one run at its nearest.
  for (int i = 2; i < 5; ++i)
    hits[static_cast<std::size_t>(i)] = {true, 2.0 + 0.1 * (i - 2), 'D', false, {}, 0};
  hits[7] = {true, 2.0, 'D', false, {}, 0};
  walls[7] = {true, 3.0, '#', false, {}, 0};  // a wall just behind that object, before the sprite
  const auto runs = sprite_runs(hits, walls, 5.0, 0, 9);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0], (SpriteRun{0, 1, std::nullopt}));
  EXPECT_EQ(runs[1], (SpriteRun{2, 4, 2.0}));
  EXPECT_EQ(runs[2], (SpriteRun{5, 6, std::nullopt}));
  EXPECT_EQ(runs[3], (SpriteRun{8, 9, std::nullopt}));
}

TEST(FirstPerson, TheWallsBehindObjectsAreCastThroughThem) {
  const FieldOfView fov{90.0, 10.0};
  const auto walls = cast_walls(corridor(true), {{1, 2}, Heading::E}, fov, 9);
  EXPECT_EQ(walls[4].symbol, '#');
  EXPECT_NEAR(walls[4].distance, 6.5, 1e-9);  // past the object at column 6, the wall at 9
  EXPECT_EQ(cast_view(corridor(true), {{1, 2}, Heading::E}, fov, 9)[4].symbol, 'B');
}

// The object names go over the runs of columns that see one object; walls get none.
TEST(FirstPerson, ObjectsInViewAreTheRunsOfColumnsThatSeeThem) {
  const std::vector<RayHit> hits{{true, 3, '#', false, {}, 0},  {true, 2.5, 'D', false, {}, 0},
                                 {true, 2.0, 'D', true, {}, 0}, {false, 8, '#', false, {}, 0},
                                 {true, 4, 'D', false, {}, 0},  {true, 4, 'T', false, {}, 0}};
  const auto runs = object_runs(hits);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].first, 1);
  EXPECT_EQ(runs[0].last, 2);
  EXPECT_EQ(runs[0].symbol, 'D');
  EXPECT_DOUBLE_EQ(runs[0].nearest, 2.0);
  EXPECT_EQ(runs[1].first, 4);  // the same object past a gap is a run of its own
  EXPECT_EQ(runs[2].symbol, 'T');
}

// Facing a wall: every column stops within 1.5 cells. Then the view says what lies left and right.
TEST(FirstPerson, FacingAWallTheViewIsBlocked) {
  const FieldOfView fov{90.0, 8.0};
  // In the corridor's east end, facing the wall at column 9.
  EXPECT_TRUE(view_blocked(cast_view(corridor(false), {{1, 8}, Heading::E}, fov, 32)));
  EXPECT_FALSE(view_blocked(cast_view(corridor(false), {{1, 2}, Heading::E}, fov, 32)));
  EXPECT_FALSE(view_blocked({}));
}

// A room 7 wide: row 2 open from column 1 to 7, an object 'D' at [2, 6], an unseen cell at [2, 1].
SymbolAt room_row() {
  return [](Cell c) {
    if (c.row != 2 || c.col < 1 || c.col > 7) return '#';
    if (c.col == 6) return 'D';
    if (c.col == 1) return ' ';
    return '.';
  };
}

TEST(FirstPerson, LookingAlongARowCountsItsFloorAndSaysWhatEndsIt) {
  EXPECT_EQ(look_along(room_row(), {2, 3}, Heading::E, 8), (SideLook{2, 'D'}));
  EXPECT_EQ(look_along(room_row(), {2, 3}, Heading::W, 8), (SideLook{1, ' '}));
  EXPECT_EQ(look_along(room_row(), {2, 3}, Heading::N, 8), (SideLook{0, '#'}));
  EXPECT_EQ(look_along(room_row(), {2, 3}, Heading::E, 1), (SideLook{1, '.'}));  // past reach
  // Diagonals step both ways at once.
  EXPECT_EQ(look_along(corridor(false), {1, 2}, Heading::NE, 8), (SideLook{0, '#'}));
}

TEST(FirstPerson, LeftAndRightAreNinetyDegreesEitherSideOfTheHeading) {
  const FieldOfView fov{90.0, 8.0};
  // Facing north from [2, 3]: left is west (one floor cell, then unseen), right is east.
  const SideLooks n = side_looks(room_row(), {{2, 3}, Heading::N}, fov);
  EXPECT_EQ(n.left, (SideLook{1, ' '}));
  EXPECT_EQ(n.right, (SideLook{2, 'D'}));
  const SideLooks s = side_looks(room_row(), {{2, 3}, Heading::S}, fov);
  EXPECT_EQ(s.left, n.right);
  EXPECT_EQ(s.right, n.left);
}

TEST(FirstPerson, TheSidesInWords) {
  auto name = [](char c) { return c == 'D' ? std::string("desk") : std::string(1, c); };
  EXPECT_EQ(side_text({0, '#'}, name), "wall");
  EXPECT_EQ(side_text({0, 'D'}, name), "desk");
  EXPECT_EQ(side_text({0, ' '}, name), "not seen yet");
  EXPECT_EQ(side_text({2, 'D'}, name), "open for 2 cells, then the desk");
  EXPECT_EQ(side_text({3, '#'}, name), "open for 3 cells, then wall");
  EXPECT_EQ(side_text({1, ' '}, name), "open for 1 cell, then not seen yet");
  EXPECT_EQ(side_text({8, '.'}, name), "open for 8+ cells");
}

// Where on a face each ray lands: the wall seams' place, 0..1 along the face.
TEST(FirstPerson, EachHitSaysWhereOnTheFaceItLanded) {
  const FieldOfView fov{90.0, 10.0};
  const auto hits = cast_view(corridor(false), {{1, 2}, Heading::E}, fov, 9);
  // The middle ray hits the wall at column 9 at the row's middle.
  EXPECT_EQ(hits[4].cell, (Cell{1, 9}));
  EXPECT_NEAR(hits[4].along, 0.5, 1e-9);
  for (const RayHit& h : hits) {
    EXPECT_GE(h.along, 0.0);
    EXPECT_LT(h.along, 1.0);
  }
}

// The floor's tiles are cut to what lies in front of the eye before they are projected.
TEST(FirstPerson, AFloorTileIsCutAtTheEye) {
  const Camera cam = camera({{5, 5}, Heading::E}, {90.0, 8.0});
  // The tile east of the viewer lies wholly in front: depths 0.5 to 1.5.
  const auto ahead = clip_in_front({{6, 5}, {7, 5}, {7, 6}, {6, 6}}, cam, 0.05);
  ASSERT_EQ(ahead.size(), 4u);
  for (const auto& [depth, left] : ahead) {
    EXPECT_GE(depth, 0.5 - 1e-9);
    EXPECT_LE(std::abs(left), 0.5 + 1e-9);
  }
  // The viewer's own tile: cut at the near plane, half of it left.
  const auto own = clip_in_front({{5, 5}, {6, 5}, {6, 6}, {5, 6}}, cam, 0.05);
  ASSERT_EQ(own.size(), 4u);
  for (const auto& [depth, left] : own) EXPECT_GE(depth, 0.05 - 1e-9);
  // A tile behind: nothing.
  EXPECT_TRUE(clip_in_front({{3, 5}, {4, 5}, {4, 6}, {3, 6}}, cam, 0.05).empty());
  // North of the eye is left of an eastward heading, and the screen's centre is straight ahead.
  EXPECT_GT(cam.left(5.5, 2.0), 0);
  EXPECT_NEAR(cam.screen_x(3.0, 0.0), 0.5, 1e-12);
}

// One case of the golden file: a pose on a map, its depths and its side looks.
struct DepthCaseMaker {
  const char* name;
  const Map& map;
  nlohmann::json grid = nlohmann::json::array();
  nlohmann::json legend = nlohmann::json::object();  // the objects' symbols and kinds

  DepthCaseMaker(const char* n, const Map& m) : name(n), map(m) {
    for (int r = 0; r < map.grid.rows(); ++r) {
      std::string row;
      for (int c = 0; c < map.grid.cols(); ++c) row += session::map_symbol(map, {r, c});
      grid.push_back(row);
    }
    for (std::size_t i = 0; i < map.object_symbols.size(); ++i)
      legend[std::string(1, map.object_symbols[i])] = map.grid.object_names()[i];
  }
  char symbol_at(Cell c) const { return map.grid.in_bounds(c) ? session::map_symbol(map, c) : '#'; }
  // The words the views use for an object: the style's name for its kind.
  std::string name_of(char symbol) const {
    const std::string key(1, symbol);
    return legend.contains(key) ? style().object(legend[key].get<std::string>()).name : key;
  }
  nlohmann::json side(const SideLook& l) const {
    return {{"open", l.open},
            {"then", std::string(1, l.then)},
            {"text", side_text(l, [this](char c) { return name_of(c); })}};
  }
  nlohmann::json make(const Pose& pose) const {
    const SymbolAt at = [this](Cell c) { return symbol_at(c); };
    const auto hits = cast_view(at, pose, map.field_of_view, 48);
    nlohmann::json depths = nlohmann::json::array();
    for (const RayHit& h : hits)
      depths.push_back(h.hit ? nlohmann::json(h.distance) : nlohmann::json(nullptr));
    const SideLooks looks = side_looks(at, pose, map.field_of_view);
    return {{"map", name},
            {"grid", grid},
            {"legend", legend},
            {"angle_degrees", map.field_of_view.angle_degrees},
            {"range_cells", map.field_of_view.range_cells},
            {"pose",
             {{"row", pose.cell.row},
              {"col", pose.cell.col},
              {"heading", std::string(heading_name(pose.heading))}}},
            {"depths", depths},
            {"sides",
             {{"blocked", view_blocked(hits)},
              {"left", side(looks.left)},
              {"right", side(looks.right)}}}};
  }
  // The first pose in row order, headings counter-clockwise from east, that faces a wall.
  std::optional<Pose> facing_a_wall() const {
    const SymbolAt at = [this](Cell c) { return symbol_at(c); };
    for (int r = 0; r < map.grid.rows(); ++r)
      for (int c = 0; c < map.grid.cols(); ++c)
        for (int h = 0; h < kHeadingCount && !map.grid.blocked({r, c}); ++h)
          if (view_blocked(cast_view(at, {{r, c}, static_cast<Heading>(h)}, map.field_of_view, 48)))
            return Pose{{r, c}, static_cast<Heading>(h)};
    return std::nullopt;
  }
};

// Each shipped map, a few poses drawn from a fixed seed and one facing a wall: the depths every
// column sees and what the view says lies left and right, as the web client must see them too.
nlohmann::json depth_cases() {
  nlohmann::json cases = nlohmann::json::array();
  for (const char* name : {"small-dense-room", "medium-dense-room", "large-sparse-room",
                           "crossroad", "tb3-world", "depot"}) {
    const Map map = load_map_file(resolve_map(name, CDP_MAPS_DIR));
    const DepthCaseMaker maker(name, map);
    Rng rng(3);
    for (int k = 0; k < 6;) {
      const Cell c{static_cast<int>(rng.uniform_int(0, map.grid.rows() - 1)),
                   static_cast<int>(rng.uniform_int(0, map.grid.cols() - 1))};
      if (map.grid.blocked(c)) continue;
      ++k;
      cases.push_back(maker.make({c, static_cast<Heading>(rng.uniform_int(0, kHeadingCount - 1))}));
    }
    const auto wall = maker.facing_a_wall();
    EXPECT_TRUE(wall.has_value()) << name << ": no pose faces a wall";
    if (wall) cases.push_back(maker.make(*wall));
  }
  return {{"columns", 48}, {"cases", cases}};
}

TEST(FirstPerson, TheDepthsOnEveryShippedMapAreTheOnesBothClientsDraw) {
  const std::string file = std::string(CDP_SOURCE_DIR) + "/tests/clients/first-person-depths.json";
  const nlohmann::json now = depth_cases();
  if (std::getenv("CDP_UPDATE_GOLDEN")) {
    std::ofstream out(file);
    out << now.dump(1) << "\n";
    ASSERT_TRUE(out) << "cannot write " << file;
    GTEST_SKIP() << "wrote " << file;
  }
  std::ifstream in(file);
  ASSERT_TRUE(in) << file << " is missing; run with CDP_UPDATE_GOLDEN=1 to write it";
  const nlohmann::json golden = nlohmann::json::parse(in);
  ASSERT_EQ(golden.at("cases").size(), now.at("cases").size());
  for (std::size_t k = 0; k < now.at("cases").size(); ++k) {
    EXPECT_EQ(golden["cases"][k].value("sides", nlohmann::json()), now["cases"][k]["sides"])
        << "case " << k;
    const auto& a = golden["cases"][k]["depths"];
    const auto& b = now["cases"][k]["depths"];
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].is_null(), b[i].is_null()) << "case " << k << " column " << i;
      if (!a[i].is_null()) {
        EXPECT_NEAR(a[i].get<double>(), b[i].get<double>(), 1e-9);
      }
    }
  }
}

}  // namespace
}  // namespace cdp::client::test
