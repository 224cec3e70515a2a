// Where the map panel puts its marks (logic/plan_marks): one icon per object, on the object,
// and the agents' labels kept apart at a catch.

#include "logic/plan_marks.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace cdp::client::test {
namespace {

SymbolAt grid(const std::vector<std::string>& rows) {
  return [rows](Cell c) {
    return rows[static_cast<std::size_t>(c.row)][static_cast<std::size_t>(c.col)];
  };
}

TEST(PlanMarks, OneIconPerObjectOnTheCellNearestItsMiddle) {
  const std::vector<std::string> rows{
      "#######",  //
      "#DDD.D#",  // a desk of three, and another desk apart from it
      "#...PP#",  // a plant of four cells in a square
      "#B..PP#",  // a one-cell bookshelf
      "#######",
  };
  const auto places = icon_places(5, 7, grid(rows));
  ASSERT_EQ(places.size(), 4u);
  EXPECT_EQ(places[0].symbol, 'D');
  EXPECT_EQ(places[0].cell, (Cell{1, 2}));  // the middle of three
  EXPECT_EQ(places[0].cells, 3);
  EXPECT_EQ(places[1].symbol, 'D');  // the same symbol apart: its own icon
  EXPECT_EQ(places[1].cell, (Cell{1, 5}));
  EXPECT_EQ(places[2].symbol, 'P');
  EXPECT_EQ(places[2].cell, (Cell{2, 4}));  // four equals: the first in row order
  EXPECT_EQ(places[2].cells, 4);
  EXPECT_EQ(places[3].symbol, 'B');
  EXPECT_EQ(places[3].cell, (Cell{3, 1}));
}

TEST(PlanMarks, AnLShapedObjectsIconLiesOnTheObject) {
  const std::vector<std::string> rows{"LLL", "L..", "L.."};
  const auto places = icon_places(3, 3, grid(rows));
  ASSERT_EQ(places.size(), 1u);
  EXPECT_EQ(rows[static_cast<std::size_t>(places[0].cell.row)]
                [static_cast<std::size_t>(places[0].cell.col)],
            'L');
  EXPECT_EQ(places[0].cells, 5);
}

TEST(PlanMarks, WallsFloorAndTheUnseenHaveNoIcons) {
  EXPECT_TRUE(icon_places(2, 3, grid({"#. ", " .#"})).empty());
}

TEST(PlanMarks, LabelsGoAboveUnlessTheAgentsAreNeighbours) {
  EXPECT_EQ(label_sides({5, 5}, {5, 8}).hider_below, false);
  EXPECT_EQ(label_sides({5, 5}, {5, 8}).seeker_below, false);
  EXPECT_EQ(label_sides({5, 5}, {3, 5}).seeker_below, false);
  EXPECT_TRUE(label_sides({5, 5}, {5, 7}).seeker_below);  // names wider than a cell would touch
  // A catch: the hider keeps above, the robot's label goes below.
  LabelSides same = label_sides({5, 5}, {5, 5});
  EXPECT_FALSE(same.hider_below);
  EXPECT_TRUE(same.seeker_below);
  // The robot just north of the hider: its label above, the hider's below.
  LabelSides north = label_sides({5, 5}, {4, 6});
  EXPECT_TRUE(north.hider_below);
  EXPECT_FALSE(north.seeker_below);
  LabelSides south = label_sides({5, 5}, {6, 5});
  EXPECT_FALSE(south.hider_below);
  EXPECT_TRUE(south.seeker_below);
}

}  // namespace
}  // namespace cdp::client::test
