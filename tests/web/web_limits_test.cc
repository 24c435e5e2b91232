// Requests of absurd size are refused, idle connections are closed, and many slow connections
// leave the server answering a good client.
#include <thread>

#include <gtest/gtest.h>

#include "server_fixture.h"

namespace mocap::web::test {
namespace {

TEST_F(WebServerTest, OversizedHeadersAreRefused) {
  const Session s = logged_in();
  const std::string raw = "GET /api/takes HTTP/1.1\r\nHost: x\r\nCookie: " + s.cookie +
                          "\r\nX-Pad: " + std::string(64 * 1024, 'a') +
                          "\r\nConnection: close\r\n\r\n";
  const HttpReply r = exchange_raw(port(), raw);
  EXPECT_TRUE(r.status == 0 || r.status >= 400) << r.status;
  EXPECT_FALSE(reveals(r)) << r.body;
  // A long path is the same.
  const HttpReply p = get("/takes/" + std::string(64 * 1024, 'a') + "/take.bvh", s.cookie);
  EXPECT_TRUE(p.status == 0 || p.status >= 400) << p.status;
}

TEST_F(WebServerTest, AnOversizedLoginBodyIsRefusedWithoutReadingIt) {
  const Connection c(port());
  ASSERT_TRUE(
      c.send("POST /login HTTP/1.1\r\nHost: x\r\nContent-Type: "
             "application/x-www-form-urlencoded\r\nContent-Length: 100000000\r\n\r\n"
             "password=" +
             url_encode(kPassword) + "&pad="));
  const HttpReply r = parse_reply(c.receive_all());
  EXPECT_EQ(r.status, 413);
  EXPECT_EQ(r.header("Set-Cookie"), "");
}

TEST_F(WebServerTest, AChunkedLoginBodyGrowingPastTheLimitIsCutOff) {
  const Connection c(port());
  ASSERT_TRUE(
      c.send("POST /login HTTP/1.1\r\nHost: x\r\nContent-Type: "
             "application/x-www-form-urlencoded\r\nTransfer-Encoding: chunked\r\n\r\n"));
  const std::string chunk(4000, 'a');
  char size[16];
  std::snprintf(size, sizeof size, "%zx\r\n", chunk.size());
  bool sent = true;
  for (int i = 0; i < 10 && sent; ++i) sent = c.send(size + chunk + "\r\n");
  const std::string raw = c.receive_all(3000);
  EXPECT_TRUE(c.closed_within(3000));
  EXPECT_EQ(parse_reply(raw).header("Set-Cookie"), "");
}

TEST_F(WebServerTest, ABodyOnARequestThatTakesNoneIsRefused) {
  const Session s = logged_in();
  const HttpReply r = request(port(), "GET", "/api/takes", {{"Cookie", s.cookie}}, "x=1");
  EXPECT_EQ(r.status, 413);
  EXPECT_FALSE(reveals(r));
}

TEST_F(WebServerTest, AnIdleConnectionIsClosedAfterTheTimeout) {
  WebLimits limits;
  limits.timeout_s = 1;
  start(limits);
  const Connection c(port());
  ASSERT_TRUE(c.send("GET /api/takes HTTP/1.1\r\nHost: x\r\n"));  // and never the rest
  EXPECT_TRUE(c.closed_within(4000));
}

TEST_F(WebServerTest, ManySlowConnectionsLeaveTheServerAnsweringAGoodClient) {
  WebLimits limits;
  limits.per_ip_connections = 64;  // the slow clients and the good one share 127.0.0.1 here
  limits.max_connections = 64;
  start(limits);
  const Session s = logged_in();
  std::vector<Connection> slow;
  for (int i = 0; i < 40; ++i) {
    slow.emplace_back(port());
    ASSERT_TRUE(slow.back().send("GET /api/takes HTTP/1.1\r\nHost: x\r\nX-Slow: "));
  }
  const auto start_time = std::chrono::steady_clock::now();
  const HttpReply r = get("/api/takes", s.cookie);
  const auto took = std::chrono::steady_clock::now() - start_time;
  EXPECT_EQ(r.status, 200);
  EXPECT_LT(took, std::chrono::seconds(2));
  for (const auto& c : slow) EXPECT_TRUE(c.send("a"));  // still open: nothing was dropped for it
}

TEST_F(WebServerTest, OneAddressCannotTakeMoreThanItsShareOfConnections) {
  WebLimits limits;
  limits.per_ip_connections = 4;
  start(limits);
  std::vector<Connection> held;
  for (int i = 0; i < 4; ++i) {
    held.emplace_back(port());
    ASSERT_TRUE(held.back().send("GET /api/takes HTTP/1.1\r\nHost: x\r\n"));
  }
  const Connection extra(port());
  extra.send("GET /api/takes HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  const auto t0 = std::chrono::steady_clock::now();
  const std::string raw = extra.receive_all(3000);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(2500));  // closed
  EXPECT_EQ(parse_reply(raw).status, 0);
}

}  // namespace
}  // namespace mocap::web::test
