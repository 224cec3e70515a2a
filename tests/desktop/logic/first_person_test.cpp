// The first-person view's ray cast: rays stop at walls and objects and at the cone's range, and the
// seeker's sprite is placed only when it is inside the cone.

#include "logic/first_person.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace cdp::client::test
