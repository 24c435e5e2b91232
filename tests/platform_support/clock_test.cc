// The clocks: the simulated one moves only forward and only when told, the steady one never goes
// back, and seconds convert to nanoseconds rounded to the nearest.
#include "mocap/platform/clock.h"

#include <gtest/gtest.h>

namespace mocap::platform {
namespace {

TEST(SimClock, MovesOnlyWhenAdvancedAndNeverBack) {
  SimClock clock;
  EXPECT_EQ(clock.now_ns(), 0);
  clock.advance_to(5 * kNsPerMs);
  EXPECT_EQ(clock.now_ns(), 5 * kNsPerMs);
  EXPECT_EQ(clock.now_ns(), 5 * kNsPerMs);
  clock.advance_to(kNsPerMs);  // earlier: ignored
  EXPECT_EQ(clock.now_ns(), 5 * kNsPerMs);
}

TEST(SimClock, PacedItWaitsForTheSteadyClockNeverRunningAhead) {
  SimClock clock;
  clock.advance_to(kNsPerSecond);  // unpaced: at once
  SteadyClock steady;
  clock.pace_with_steady_clock();
  const std::int64_t t0 = steady.now_ns();
  clock.advance_to(kNsPerSecond + 150 * kNsPerMs);
  const std::int64_t waited = steady.now_ns() - t0;
  EXPECT_EQ(clock.now_ns(), kNsPerSecond + 150 * kNsPerMs);
  EXPECT_GE(waited, 150 * kNsPerMs);
  EXPECT_LT(waited, 2 * kNsPerSecond);  // from the pacing's start, not from simulated time 0
  // Behind the wall clock (a slow caller), it does not wait.
  const std::int64_t t1 = steady.now_ns();
  const std::int64_t behind = clock.now_ns();
  while (steady.now_ns() - t1 < 50 * kNsPerMs) {
  }
  clock.advance_to(behind + 10 * kNsPerMs);
  EXPECT_LT(steady.now_ns() - t1, 50 * kNsPerMs + 10 * kNsPerMs);
}

TEST(SteadyClock, NeverGoesBack) {
  SteadyClock clock;
  std::int64_t last = clock.now_ns();
  for (int i = 0; i < 1000; ++i) {
    const std::int64_t now = clock.now_ns();
    ASSERT_GE(now, last);
    last = now;
  }
}

TEST(ClockUnits, SecondsRoundToTheNearestNanosecond) {
  EXPECT_EQ(to_ns(1.5), 1'500'000'000);
  EXPECT_EQ(to_ns(1e-9 * 0.6), 1);
  EXPECT_EQ(to_ns(-1e-9 * 0.6), -1);
  EXPECT_DOUBLE_EQ(seconds(2 * kNsPerSecond), 2.0);
}

}  // namespace
}  // namespace mocap::platform
