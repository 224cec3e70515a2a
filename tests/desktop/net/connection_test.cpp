// Which room a connection without one joins: pick_room on GET /api/rooms's answers.

#include "net/connection.hpp"

#include <gtest/gtest.h>

namespace cdp::client::test {
namespace {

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

}  // namespace
}  // namespace cdp::client::test
