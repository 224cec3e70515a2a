// The server's address as --connect gives it: what is read, and what is refused by name.

#include "net/ws_url.hpp"

#include <gtest/gtest.h>

namespace cdp::client::test {
namespace {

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

}  // namespace
}  // namespace cdp::client::test
