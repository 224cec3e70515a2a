// The limits on one client: the token bucket, the book of addresses (a client that reconnects
// meets the limits it left), and both over the wire: a flooder that reconnects for a fresh burst
// gets none, over HTTP (429) and over the WebSocket (rate_limited).

#include "rate_limits.hpp"

#include <thread>

#include "test_server.hpp"

namespace cdp::server::test {
namespace {

const RateClock::time_point t0{};

TEST(TokenBucket, StartsFullTakesOneARequestAndRefillsAtItsRate) {
  TokenBucket b(10, 3, t0);  // 10 a second, 3 at most
  EXPECT_TRUE(b.full(t0));
  EXPECT_TRUE(b.take(t0));
  EXPECT_TRUE(b.take(t0));
  EXPECT_TRUE(b.take(t0));
  EXPECT_FALSE(b.take(t0));         // the burst is spent
  EXPECT_FALSE(b.take(t0 + 50ms));  // half a token
  EXPECT_TRUE(b.take(t0 + 100ms));  // one whole token since the last one
  EXPECT_FALSE(b.full(t0 + 200ms));
  EXPECT_TRUE(b.full(t0 + 10s));  // never more than the burst
  EXPECT_TRUE(b.take(t0 + 10s) && b.take(t0 + 10s) && b.take(t0 + 10s));
  EXPECT_FALSE(b.take(t0 + 10s));
  // A clock read out of order (threads) neither refills nor breaks it.
  EXPECT_FALSE(b.take(t0 + 9s));
}

TEST(AddressBook, ABucketIsSharedByAnAddressAndOutlivesItsConnections) {
  AddressBook book({.max_connections = 8, .requests_per_second = 1, .burst = 4});
  const auto here = net::ip::make_address("192.168.1.7");
  {
    auto a = book.open(here, t0);
    auto b = book.open(here, t0);
    ASSERT_TRUE(a && b);
    EXPECT_TRUE(a->take(t0) && a->take(t0) && b->take(t0) && b->take(t0));
    EXPECT_FALSE(a->take(t0));  // four between them
    EXPECT_FALSE(b->take(t0));
  }
  // Both closed, the bucket short: reconnecting gets no fresh burst.
  auto c = book.open(here, t0 + 100ms);
  ASSERT_TRUE(c);
  EXPECT_FALSE(c->take(t0 + 100ms));
  EXPECT_TRUE(c->take(t0 + 1s));  // one a second
  // Another address has its own.
  auto other = book.open(net::ip::make_address("192.168.1.8"), t0 + 1s);
  ASSERT_TRUE(other);
  EXPECT_TRUE(other->take(t0 + 1s));
}

TEST(AddressBook, ForgetsAnAddressOnlyOnceItIsIdleAndItsBucketFull) {
  AddressBook book({.max_connections = 8, .requests_per_second = 1, .burst = 2});
  const auto here = net::ip::make_address("10.1.2.3");
  {
    auto a = book.open(here, t0);
    ASSERT_TRUE(a);
    EXPECT_EQ(book.addresses(t0 + 1h), 1u);  // open: kept, however long
    EXPECT_TRUE(a->take(t0));
  }
  EXPECT_EQ(book.addresses(t0 + 100ms), 1u);  // closed, but its bucket is short
  EXPECT_EQ(book.addresses(t0 + 2s), 0u);     // full again: as good as new, forgotten
}

TEST(AddressBook, CountsConnectionsPerAddress) {
  AddressBook book({.max_connections = 2, .requests_per_second = 1, .burst = 1});
  const auto here = net::ip::make_address("::1");
  auto a = book.open(here, t0);
  auto b = book.open(here, t0);
  ASSERT_TRUE(a && b);
  EXPECT_FALSE(book.open(here, t0));
  EXPECT_TRUE(book.open(net::ip::make_address("127.0.0.1"), t0));
  std::optional<AddressBook::Slot> moved(std::move(*a));  // moving hands the place on
  a.reset();
  EXPECT_FALSE(book.open(here, t0));
  moved.reset();
  EXPECT_TRUE(book.open(here, t0));
}

Limits per_address(double rate, double burst) {
  Limits l = TestServer::fast_limits();
  l.per_address.requests_per_second = rate;
  l.per_address.burst = burst;
  return l;
}

TEST(RateLimits, AnHttpFlooderThatReconnectsGets429ForTheRest) {
  TestServer server(per_address(5, 20));
  int ok = 0;
  int limited = 0;
  for (int i = 0; i < 60; ++i) {  // each on a fresh connection
    const auto r = http_request(server.port(), http::verb::get, "/healthz");
    if (r.status == 200) ++ok;
    if (r.status == 429) {
      ++limited;
      EXPECT_EQ(r.body_json().value("code", ""), "rate_limited");
    }
  }
  EXPECT_EQ(ok + limited, 60);
  // The burst, and what refilled meanwhile (5 a second), not 60.
  EXPECT_GE(ok, 20);
  EXPECT_LT(ok, 40);
}

TEST(RateLimits, AWebSocketFlooderThatReconnectsGetsNoFreshBurst) {
  TestServer server(per_address(5, 30));
  int pongs = 0;
  int limited = 0;   // pings answered rate_limited
  int declined = 0;  // upgrades answered 429
  for (int c = 0; c < 5; ++c) {
    std::optional<WsClient> client;
    try {
      client.emplace(server.port());  // its upgrade is a request of the address too
    } catch (const std::exception&) {
      ++declined;
      continue;
    }
    for (int i = 0; i < 10; ++i) client->send({{"type", "ping"}});
    for (int i = 0; i < 10; ++i) {
      const json m = client->read();
      if (m.value("type", "") == "pong") ++pongs;
      if (m.value("code", "") == "rate_limited") {
        ++limited;
        EXPECT_NE(m.value("message", "").find("from your address"), std::string::npos) << m;
      }
    }
  }
  // Five upgrades and fifty pings against a bucket of thirty and five a second: no more than
  // the burst, and what refilled meanwhile, is answered.
  EXPECT_EQ(pongs + limited + 10 * declined, 50);
  EXPECT_GE(limited + 10 * declined, 15);
  EXPECT_LE(pongs, 35);
}

TEST(RateLimits, OneAddressPastItsConnectionsIsAnswered503) {
  Limits limits = TestServer::fast_limits();
  limits.per_address.max_connections = 2;
  TestServer server(limits);
  WsClient a(server.port());
  WsClient b(server.port());
  a.send({{"type", "ping"}});
  EXPECT_EQ(a.read().at("type"), "pong");
  const auto r = http_request(server.port(), http::verb::get, "/healthz");
  EXPECT_EQ(r.status, 503);
  EXPECT_EQ(r.body_json().value("code", ""), "server_busy");
  EXPECT_NE(r.body_json().value("message", "").find("your address"), std::string::npos) << r.body;
}

}  // namespace
}  // namespace cdp::server::test
