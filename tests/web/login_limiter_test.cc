// The login limiter: free tries, then doubling waits per address, and a cap over all addresses.
#include "mocap/web/login_limiter.h"

#include <gtest/gtest.h>

namespace mocap::web {
namespace {

TEST(LoginLimiter, WaitsDoubleAfterTheFreeFailures) {
  LoginLimiter l({.free_failures = 2, .first_wait_ms = 100, .max_wait_ms = 350});
  std::int64_t t = 0;
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(l.wait_ms("a", t), 0);
    l.failed("a", t);
  }
  EXPECT_EQ(l.wait_ms("a", t), 100);
  t += 100;
  EXPECT_EQ(l.wait_ms("a", t), 0);
  l.failed("a", t);
  EXPECT_EQ(l.wait_ms("a", t), 200);
  l.failed("a", t += 200);
  EXPECT_EQ(l.wait_ms("a", t), 350);  // capped
  EXPECT_EQ(l.wait_ms("b", t), 0);    // another address is not held up
}

TEST(LoginLimiter, ASuccessClearsTheAddress) {
  LoginLimiter l({.free_failures = 1, .first_wait_ms = 100});
  l.failed("a", 0);
  EXPECT_GT(l.wait_ms("a", 0), 0);
  l.succeeded("a");
  EXPECT_EQ(l.wait_ms("a", 0), 0);
}

TEST(LoginLimiter, ManyAddressesTogetherHitTheWindowCap) {
  LoginLimiter l({.free_failures = 100, .window_failures = 5, .window_ms = 1000});
  for (int i = 0; i < 5; ++i) l.failed("addr" + std::to_string(i), 100 * i);
  EXPECT_EQ(l.wait_ms("fresh", 400), 600);  // until the first failure leaves the window
  EXPECT_EQ(l.wait_ms("fresh", 1000), 0);
}

}  // namespace
}  // namespace mocap::web
