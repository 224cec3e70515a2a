// The room's members: who is sent what, and that a closed connection leaves by itself.

#include "room_members.hpp"

#include <gtest/gtest.h>

namespace cdp::server {
namespace {

struct FakeConnection {
  std::vector<std::string> received;
  void send(std::shared_ptr<const std::string> m) { received.push_back(*m); }
};

std::shared_ptr<const std::string> text(const char* s) {
  return std::make_shared<const std::string>(s);
}

TEST(RoomMembers, EachRoleGetsItsMessage) {
  RoomMembers<FakeConnection> m;
  auto hider = std::make_shared<FakeConnection>();
  auto spectator = std::make_shared<FakeConnection>();
  auto inspector = std::make_shared<FakeConnection>();
  m.set_hider(hider);
  m.add_watcher(Role::Spectator, spectator);
  m.add_watcher(Role::Inspector, inspector);
  m.send_step(text("state"), text("inspect"));
  m.send_all(text("end"));
  EXPECT_EQ(hider->received, (std::vector<std::string>{"state", "end"}));
  EXPECT_EQ(spectator->received, (std::vector<std::string>{"state", "end"}));
  EXPECT_EQ(inspector->received, (std::vector<std::string>{"inspect", "end"}));
  EXPECT_TRUE(m.is_hider(hider));
  EXPECT_FALSE(m.is_hider(spectator));
}

TEST(RoomMembers, RemovingAndClosingLeave) {
  RoomMembers<FakeConnection> m;
  auto hider = std::make_shared<FakeConnection>();
  auto a = std::make_shared<FakeConnection>();
  auto b = std::make_shared<FakeConnection>();
  EXPECT_FALSE(m.hider_connected());
  m.set_hider(hider);
  m.add_watcher(Role::Spectator, a);
  m.add_watcher(Role::Spectator, b);
  m.add_watcher(Role::Inspector, a);
  EXPECT_EQ(m.spectators(), 2);
  EXPECT_EQ(m.inspectors(), 1);
  EXPECT_FALSE(m.remove(a));  // a watcher, from both its lists
  EXPECT_EQ(m.spectators(), 1);
  EXPECT_EQ(m.inspectors(), 0);
  b.reset();  // the connection closed without leaving
  EXPECT_EQ(m.spectators(), 0);
  EXPECT_TRUE(m.hider_connected());
  EXPECT_TRUE(m.remove(hider));
  EXPECT_FALSE(m.hider_connected());
  EXPECT_FALSE(m.remove(hider));  // once
}

}  // namespace
}  // namespace cdp::server
