// The frame loop allocates nothing after start-up: the whole box (sim camera, joints source --
// the truth, the pose network, the skin tracker --, decoder with its pose priors, take writer
// thread) runs a scenario while the allocation counter (which replaces the global operator new
// and malloc in this binary) is read after every frame.
#include <gtest/gtest.h>

#include "../firmware/box_test_support.h"
#include "emulation.h"
#include "mocap/eval/alloc_counter.h"
#include "mocap/firmware/box_control.h"
#include "mocap/firmware/sim_box.h"

namespace mocap::firmware {
namespace {

using namespace testing;
using nlohmann::json;

// web: the box's state published to a BoxControl every loop, and the MARK tapped there (the web
// server's side) instead of on the button.
void expect_no_allocations_after_start_up(const char* joints, bool follow_floor = false,
                                          TrackerKind tracker = TrackerKind::network,
                                          bool web = false) {
  const auto dir = scratch_dir();
  json events = json::array();
  // Frame 30; calibration decided at frame 60 (truth), or at 70 on the tracker, whose joints come
  // 10 frames (the smoother's lag) after their frame; take.json is rewritten then.
  click(events, 1.0, "record");
  if (!web) click(events, 4.0, "mark");
  click(events, 9.0, "record");  // frame 270
  json s = scenario(12, events);
  s["joints"] = joints;
  write_text(dir / "s.json", s.dump());
  BoxConfig config;
  config.take.review_video = false;  // OpenCV's MJPG encoder allocates (on the writer thread)
  config.decoder.follow_floor = follow_floor;
  config.tracker = tracker;
  config.web.enabled = false;  // its threads allocate; the loop's side of it is what counts here
  BoxControl control;
  SimRunOptions o;
  if (web) o.control = &control;
  o.scenario_path = (dir / "s.json").string();
  o.out_dir = (dir / "takes").string();
  o.hooks.log = [](const char*) {};
  std::vector<std::int64_t> counts(400, -1);
  std::int64_t published_at_200 = 0;
  o.hooks.after_frame = [&](std::int64_t frame) {
    if (web && frame == 120) control.press(platform::Button::mark);  // frame 120, as the button's
    if (web && frame == 200) published_at_200 = control.status().published;
    if (frame < static_cast<std::int64_t>(counts.size()))
      counts[static_cast<std::size_t>(frame)] = eval::allocation_count();
  };
  ASSERT_EQ(run_sim_box(config, o), 0);
  // Recording, after the calibration (a mark at frame 120 included): frames 85..260.
  EXPECT_EQ(counts[260] - counts[85], 0) << "allocations while recording";
  // Ready, after the take closed: frames 290..355.
  EXPECT_EQ(counts[355] - counts[290], 0) << "allocations while ready";
  // The counter does see the take's start (decoder, files): the check can fail.
  EXPECT_GT(counts[35] - counts[25], 0);
  if (web) {
    EXPECT_GT(published_at_200, 199) << "the box published its state every loop";
    const auto t = takes(dir);
    ASSERT_EQ(t.size(), 1u);
    EXPECT_EQ(take_json(t[0])["markers"].size(), 1u) << "the web MARK was counted";
  }
}

TEST(BoxAllocations, NoneWhileRecordingOrReadyAfterStartUpOnTheTruthSource) {
  expect_no_allocations_after_start_up("truth");
}

TEST(BoxAllocations, NoneWhileRecordingOrReadyAfterStartUpOnThePoseNetwork) {
  if (test::kUnderEmulation) GTEST_SKIP() << test::kTooSlowUnderEmulation;
  expect_no_allocations_after_start_up("tracker");
}

TEST(BoxAllocations, NoneWhileRecordingOrReadyAfterStartUpOnTheSkinTracker) {
  expect_no_allocations_after_start_up("tracker", false, TrackerKind::skin);
}

TEST(BoxAllocations, NoneWhileRecordingOrReadyWithTheWebSideConnected) {
  expect_no_allocations_after_start_up("truth", false, TrackerKind::network, /*web=*/true);
}

TEST(BoxAllocations, NoneWhileRecordingOrReadyFollowingTheFloor) {
  expect_no_allocations_after_start_up("truth", /*follow_floor=*/true);
}

}  // namespace
}  // namespace mocap::firmware
