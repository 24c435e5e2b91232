// Debouncing: a burst of edges within a few ms is one press, at the time of its first edge.
#include "mocap/platform/debounce.h"

#include <gtest/gtest.h>

namespace mocap::platform {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(Debouncer, BouncingPressCountsOnceAtItsFirstEdge) {
  Debouncer d(30 * kMs);
  int presses = 0, releases = 0;
  std::int64_t press_t = -1;
  auto count = [&](std::optional<ButtonChange> c) {
    if (!c) return;
    (c->pressed ? presses : releases) += 1;
    if (c->pressed) press_t = c->t_ns;
  };
  // Contact bounce: 7 edges within 6 ms, ending closed.
  const std::int64_t t0 = 1000 * kMs;
  for (int i = 0; i < 7; ++i) {
    count(d.on_edge(i % 2 == 0, t0 + i * kMs));
    count(d.update(t0 + i * kMs));
  }
  for (std::int64_t t = t0; t < t0 + 200 * kMs; t += 5 * kMs) count(d.update(t));
  EXPECT_EQ(presses, 1);
  EXPECT_EQ(releases, 0);
  EXPECT_EQ(press_t, t0);
  EXPECT_TRUE(d.pressed());
  // The release bounces too.
  const std::int64_t t1 = t0 + 500 * kMs;
  for (int i = 0; i < 5; ++i) count(d.on_edge(i % 2 != 0 ? true : false, t1 + i * kMs));
  for (std::int64_t t = t1; t < t1 + 200 * kMs; t += 5 * kMs) count(d.update(t));
  EXPECT_EQ(presses, 1);
  EXPECT_EQ(releases, 1);
  EXPECT_FALSE(d.pressed());
}

TEST(Debouncer, BurstEndingInTheOtherStateSettlesAfterTheWindow) {
  Debouncer d(30 * kMs);
  ASSERT_TRUE(d.on_edge(true, 0));          // press accepted at once
  EXPECT_FALSE(d.on_edge(false, 2 * kMs));  // bounce: the line ends open
  EXPECT_FALSE(d.update(20 * kMs).has_value());
  const auto c = d.update(31 * kMs);  // window over, still open: a (very short) release
  ASSERT_TRUE(c.has_value());
  EXPECT_FALSE(c->pressed);
  EXPECT_EQ(c->t_ns, 2 * kMs);
}

TEST(Debouncer, TwoSeparatePressesCountTwice) {
  Debouncer d(30 * kMs);
  int presses = 0;
  for (std::int64_t t : {0LL, 100LL, 200LL, 300LL}) {
    const bool pressed = (t / 100) % 2 == 0;
    if (auto c = d.on_edge(pressed, t * kMs); c && c->pressed) ++presses;
  }
  EXPECT_EQ(presses, 2);
}

}  // namespace
}  // namespace mocap::platform
