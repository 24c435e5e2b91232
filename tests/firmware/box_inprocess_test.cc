// The box's loop in this process: a signal finishes the take; no camera lights FAULT.
#include <gtest/gtest.h>

#include "box_test_support.h"
#include "mocap/firmware/box.h"
#include "mocap/firmware/sim_box.h"
#include "mocap/platform/sim_gpio.h"

namespace mocap::firmware {
namespace {

using namespace testing;
using nlohmann::json;

TEST(BoxInProcess, SigtermFinishesTheCurrentTakeProperly) {
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 1.0, "record");
  write_text(dir / "s.json", scenario(30, events).dump());
  BoxConfig config;
  config.take.review_video = false;
  SimRunOptions o;
  o.scenario_path = (dir / "s.json").string();
  o.out_dir = (dir / "takes").string();
  o.hooks.log = [](const char*) {};
  // The handler's effect, at frame 100 (3.3 s): as if SIGTERM arrived then.
  o.hooks.after_frame = [](std::int64_t frame) {
    if (frame == 100) Box::request_stop();
  };
  ASSERT_EQ(run_sim_box(config, o), 0);
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u);
  const json j = take_json(t[0]);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_FALSE(j["recovered"].get<bool>());
  EXPECT_EQ(j["stop_reason"], "signal");
  EXPECT_EQ(j["frames"], 70);  // frames 30..99 of the run
  EXPECT_EQ(j["frames_3d"], 70);
}

TEST(BoxInProcess, NoCameraShowsFaultAndRecordsNothing) {
  const auto dir = scratch_dir();
  BoxConfig config;
  config.output_dir = (dir / "takes").string();
  platform::SimClock clock;
  platform::SimGpio gpio(clock, {{platform::Button::record, true, 0}}, 64);
  BoxDevices devices;
  devices.camera_error = "camera: no camera found";
  devices.gpio = &gpio;
  devices.clock = &clock;
  BoxHooks hooks;
  hooks.log = [](const char*) {};
  int loops = 0;
  hooks.on_tick = [&](std::int64_t) {
    clock.advance_to(clock.now_ns() + 100'000'000);
    ++loops;
  };
  hooks.done = [&](std::int64_t) { return loops >= 5; };
  Box box(config, devices, hooks);
  EXPECT_EQ(box.run(), 0);
  bool fault_on = false;
  for (const auto& c : gpio.led_log()) fault_on |= c.led == platform::Led::fault && c.on;
  EXPECT_TRUE(fault_on);
  EXPECT_TRUE(takes(dir).empty());
}

}  // namespace
}  // namespace mocap::firmware
