// The simulated clock, buttons and camera: scripted, timestamped, with faults.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "mocap/platform/scenario_camera.h"
#include "mocap/platform/sim_gpio.h"

namespace mocap::platform {
namespace {

std::string fixture(const char* name) {
  std::ifstream in(std::string(MOCAP_FIXTURES_DIR) + "/" + name);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SimGpio, PlaysScriptedEdgesAsTimePassesAndRecordsLedChanges) {
  SimClock clock;
  SimGpio gpio(clock,
               {{Button::mark, true, 2 * kNsPerSecond}, {Button::record, true, kNsPerSecond}}, 4);
  std::array<ButtonEdge, 8> edges{};
  EXPECT_EQ(*gpio.read_edges(edges), 0);
  clock.advance_to(kNsPerSecond);
  ASSERT_EQ(*gpio.read_edges(edges), 1);
  EXPECT_EQ(edges[0].button, Button::record);
  clock.advance_to(3 * kNsPerSecond);
  ASSERT_EQ(*gpio.read_edges(edges), 1);
  EXPECT_EQ(edges[0].button, Button::mark);
  ASSERT_TRUE(gpio.set_led(Led::rec, true).ok());
  ASSERT_TRUE(gpio.set_led(Led::rec, true).ok());  // no change: not logged
  ASSERT_TRUE(gpio.set_led(Led::rec, false).ok());
  ASSERT_EQ(gpio.led_log().size(), 2u);
  EXPECT_EQ(gpio.led_log()[0].t_ns, 3 * kNsPerSecond);
  EXPECT_TRUE(gpio.led_log()[0].on);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(gpio.set_led(Led::fault, i % 2 == 0).ok());
  EXPECT_EQ(gpio.led_log().size(), 4u);      // capacity
  EXPECT_EQ(gpio.dropped_log_entries(), 2);  // counted, not silently lost
}

TEST(ScenarioCamera, FramesAtTheRateWithDropsStallAndLoss) {
  auto dancer = DancerMotion::from_bvh(fixture("cmu_05_02_excerpt.bvh"), {});
  ASSERT_TRUE(dancer.ok()) << dancer.error();
  SimClock clock;
  ScenarioCameraFaults faults;
  faults.drops.push_back({kNsPerSecond, 3});
  faults.stalls.push_back({2 * kNsPerSecond, kNsPerSecond / 2});
  faults.loss_ns = 3 * kNsPerSecond;
  auto made = ScenarioCamera::create(clock, *dancer, {}, faults);
  ASSERT_TRUE(made.ok()) << made.error();
  ScenarioCamera& camera = **made;
  ASSERT_TRUE(camera.start().ok());
  FrameView f;
  int frames = 0, timeouts = 0;
  std::int64_t last_sequence = -1;
  for (;;) {
    const FrameWait w = camera.next_frame(f, 100'000'000);
    if (w == FrameWait::lost) break;
    if (w == FrameWait::timeout) {
      ++timeouts;
      continue;
    }
    EXPECT_EQ(f.timestamp_ns, clock.now_ns());
    EXPECT_GT(f.sequence, last_sequence);
    last_sequence = f.sequence;
    EXPECT_EQ(camera.truth(f.slot).sequence, f.sequence);
    camera.release(f);
    ++frames;
  }
  EXPECT_EQ(clock.now_ns(), 3 * kNsPerSecond);
  EXPECT_EQ(camera.stats().dropped, 3 + 15);  // the drop and the half-second stall
  EXPECT_EQ(frames, 90 - 18);
  EXPECT_GE(timeouts, 4);  // the stall shows as timeouts of 100 ms
  EXPECT_FALSE(camera.error().empty());
}

TEST(DancerMotion, HoldsTheCalibrationPoseAfterEachPress) {
  DancerMotionOptions o;
  o.calibration_s = 1.0;
  auto dancer = DancerMotion::from_bvh(fixture("cmu_05_02_excerpt.bvh"), o);
  ASSERT_TRUE(dancer.ok()) << dancer.error();
  dancer->set_calibration_times({kNsPerSecond});
  EXPECT_FALSE(dancer->calibrating_at(kNsPerSecond - 1));
  EXPECT_TRUE(dancer->calibrating_at(kNsPerSecond));
  EXPECT_TRUE(dancer->calibrating_at(kNsPerSecond * 19 / 10));
  EXPECT_FALSE(dancer->calibrating_at(2 * kNsPerSecond + 1));
  const Joints3 p = dancer->pose_at(kNsPerSecond * 3 / 2);
  for (const auto& j : p) EXPECT_EQ(j.z(), 0.0f);  // every link in the image plane
  // Arms out to the sides: the left wrist far to the image's right of the neck.
  EXPECT_GT(p[index(Joint::left_wrist)].x() - p[index(Joint::neck)].x(), 100.0f);
}

}  // namespace
}  // namespace mocap::platform
