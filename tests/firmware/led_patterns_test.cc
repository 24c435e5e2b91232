// LED patterns as documented in led_patterns.h and docs/BOX.md.
#include "mocap/firmware/led_patterns.h"

#include <gtest/gtest.h>

namespace mocap::firmware {
namespace {

using platform::Led;
constexpr std::int64_t kMs = 1'000'000;

bool on(const LedInputs& in, std::int64_t t, Led led) {
  return led_pattern(in, t)[static_cast<std::size_t>(led)];
}
// Share of 2 s that the LED is on, sampled each ms.
double duty(const LedInputs& in, Led led, std::int64_t from = 0) {
  int n = 0;
  for (std::int64_t t = from; t < from + 2000 * kMs; t += kMs) n += on(in, t, led) ? 1 : 0;
  return n / 2000.0;
}

TEST(LedPattern, ReadySolidWithADancerAndBlinkingWithout) {
  LedInputs in;
  in.state = BoxState::ready;
  in.dancer_found = true;
  EXPECT_EQ(duty(in, Led::ready), 1.0);
  EXPECT_EQ(duty(in, Led::rec), 0.0);
  in.dancer_found = false;
  EXPECT_NEAR(duty(in, Led::ready), 0.5, 0.01);
  EXPECT_FALSE(on(in, 0, Led::fault));
}

TEST(LedPattern, RecSolidWhileRecordingWithAGapForEachMark) {
  LedInputs in;
  in.state = BoxState::recording;
  in.dancer_found = true;
  EXPECT_EQ(duty(in, Led::rec), 1.0);
  in.mark_blink_until_ns = 1000 * kMs + kLedFlashNs;
  EXPECT_TRUE(on(in, 999 * kMs, Led::rec));
  EXPECT_FALSE(on(in, 1000 * kMs, Led::rec));
  EXPECT_TRUE(on(in, 1000 * kMs + kLedFlashNs, Led::rec));
  in.calibrating = true;
  EXPECT_NEAR(duty(in, Led::rec, 2000 * kMs), 0.5, 0.01);
}

TEST(LedPattern, IgnoredMarkFlashesRec) {
  LedInputs in;
  in.state = BoxState::ready;
  in.ignored_blink_until_ns = 500 * kMs;
  EXPECT_TRUE(on(in, 400 * kMs, Led::rec));
  EXPECT_FALSE(on(in, 500 * kMs, Led::rec));
}

TEST(LedPattern, FaultSolidOnCameraOrDiskAndBlinkingAfterDrops) {
  LedInputs in;
  in.state = BoxState::fault;
  in.fault = FaultCause::camera;
  EXPECT_EQ(duty(in, Led::fault), 1.0);
  EXPECT_EQ(duty(in, Led::ready), 0.0);
  in.fault = FaultCause::disk;
  in.dancer_found = true;
  EXPECT_EQ(duty(in, Led::ready), 1.0);
  LedInputs drops;
  drops.state = BoxState::recording;
  drops.warning_until_ns = 2000 * kMs;
  EXPECT_NEAR(duty(drops, Led::fault), 0.5, 0.01);
  EXPECT_EQ(duty(drops, Led::fault, 2000 * kMs), 0.0);
}

TEST(LedPattern, AllOffWhenShutDown) {
  LedInputs in;
  in.state = BoxState::shutting_down;
  in.warning_until_ns = 5000 * kMs;
  in.ignored_blink_until_ns = 5000 * kMs;
  for (Led l : {Led::ready, Led::rec, Led::fault}) EXPECT_EQ(duty(in, l), 0.0);
}

}  // namespace
}  // namespace mocap::firmware
