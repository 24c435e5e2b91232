// Scenario files: the issue's format, errors naming the entry.
#include "mocap/firmware/scenario.h"

#include <gtest/gtest.h>

namespace mocap::firmware {
namespace {

TEST(Scenario, ParsesEventsAndFaultsWithPathsRelativeToTheFile) {
  auto s = parse_scenario(R"({"bvh": "clip.bvh", "duration": 10,
    "events": [{"t": 1, "button": "record", "action": "press"},
               {"t": 1.1, "button": "mark", "action": "release"}],
    "faults": [{"t": 2, "kind": "camera_stall", "seconds": 0.5},
               {"t": 3, "kind": "drop_frames", "count": 4},
               {"t": 4, "kind": "camera_loss"}, {"t": 5, "kind": "disk_full"},
               {"t": 6, "kind": "kill"}]})",
                          "/tmp/scen/s.json");
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(s->bvh_path, "/tmp/scen/clip.bvh");
  EXPECT_EQ(s->duration, 10);
  ASSERT_EQ(s->events.size(), 2u);
  EXPECT_EQ(s->events[1].button, platform::Button::mark);
  EXPECT_FALSE(s->events[1].press);
  ASSERT_EQ(s->faults.size(), 5u);
  EXPECT_EQ(s->faults[0].seconds, 0.5);
  EXPECT_EQ(s->faults[1].count, 4);
  EXPECT_EQ(s->faults[4].kind, FaultKind::kill);
  EXPECT_EQ(s->faults[2].seconds, -1);  // camera_loss without seconds: for good
  EXPECT_TRUE(s->calibration_pose);
}

TEST(Scenario, ACameraLossCanEndAndTheDancerCanSkipTheCalibrationPose) {
  auto s = parse_scenario(R"({"bvh": "clip.bvh", "duration": 10, "calibration_pose": false,
    "faults": [{"t": 4, "kind": "camera_loss", "seconds": 2.5}], "camera_connected_at": 1.5})",
                          "s.json");
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(s->faults[0].seconds, 2.5);
  EXPECT_FALSE(s->calibration_pose);
  EXPECT_EQ(s->camera_connected_at, 1.5);
  EXPECT_FALSE(s->realtime);  // as fast as the host can, unless asked
  auto live = parse_scenario(R"({"bvh": "clip.bvh", "duration": 10, "realtime": true})", "s.json");
  ASSERT_TRUE(live.ok()) << live.error();
  EXPECT_TRUE(live->realtime);
}

TEST(Scenario, ErrorsNameTheEntry) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"duration": 1})", "bvh:"},
      {R"({"bvh": "a", "duration": 0})", "duration:"},
      {R"({"bvh": "a", "duration": 1, "events": [{"t": 1, "button": "stop", "action": "press"}]})",
       "events[0].button"},
      {R"({"bvh": "a", "duration": 1, "events": [{"t": 1, "button": "mark", "action": "hold"}]})",
       "events[0].action"},
      {R"({"bvh": "a", "duration": 1, "faults": [{"t": 1, "kind": "drop_frames"}]})",
       "faults[0].count"},
      {R"({"bvh": "a", "duration": 1, "faults": [{"t": 1, "kind": "flood"}]})", "faults[0].kind"},
      {R"({"bvh": "a", "duration": 1, "faults": [{"t": 1, "kind": "kill", "count": 2}]})",
       "unknown key \"count\""},
      {R"({"bvh": "a", "duration": 1, "speed": 2})", "unknown key \"speed\""},
      {R"({"bvh": "a", "duration": 1, "faults": [{"t": 1, "kind": "camera_loss", "seconds": 0}]})",
       "faults[0].seconds"},
      {R"({"bvh": "a", "duration": 1, "calibration_pose": "yes"})", "calibration_pose:"},
      {R"({"bvh": "a", "duration": 1, "camera_connected_at": -1})", "camera_connected_at:"},
      {R"({"bvh": "a", "duration": 1, "realtime": 1})", "realtime: must be true or false"},
  };
  for (const auto& [text, message] : cases) {
    auto s = parse_scenario(text, "s.json");
    ASSERT_FALSE(s.ok()) << text;
    EXPECT_NE(s.error().find(message), std::string::npos) << s.error();
  }
}

}  // namespace
}  // namespace mocap::firmware
