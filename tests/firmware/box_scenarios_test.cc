// End to end on the simulated platform: mocapbox runs scenarios (simulated time, seconds each)
// and the takes on disk are checked: markers, recovery after a kill, disk full, camera loss,
// bouncing buttons, dropped frames, a stalled camera, a bad config.
#include <algorithm>

#include <gtest/gtest.h>

#include "box_test_support.h"
#include "mocap/core/bvh.h"
#include "mocap/firmware/take_bvh.h"
#include "mocap/firmware/take_files.h"

namespace mocap::firmware {
namespace {

using namespace testing;
using nlohmann::json;

TEST(BoxScenario, TwoTakesAndThreeMarksGiveTwoCompleteTakesWithTheMarkedFrames) {
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 1.0, "record");
  click(events, 4.0, "mark");  // 3 s into take 1: frame 90
  click(events, 5.5, "mark");  // 4.5 s: frame 135
  click(events, 6.0, "record");
  click(events, 7.0, "record");
  click(events, 9.5, "mark");  // 2.5 s into take 2: frame 75
  click(events, 10.0, "record");
  const auto r = run_scenario(dir, scenario(11, events),
                              config_arg(dir, {{"take", {{"review_video", true}}}}));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("LED REC on"), std::string::npos);
  EXPECT_NE(r.out.find("state recording"), std::string::npos);
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 2u) << r.out;
  const json a = take_json(t[0]), b = take_json(t[1]);
  for (const json* j : {&a, &b}) {
    EXPECT_TRUE((*j)["complete"].get<bool>());
    EXPECT_FALSE((*j)["recovered"].get<bool>());
    EXPECT_TRUE((*j)["calibration"]["calibrated"].get<bool>());
    EXPECT_EQ((*j)["frame_rate"], 30);
    EXPECT_EQ((*j)["resolution"], json({640, 480}));
    EXPECT_EQ((*j)["dropped_frames"], 0);
    EXPECT_NEAR((*j)["fps"].get<double>(), 30.0, 0.01);
    EXPECT_TRUE((*j).contains("config"));
    EXPECT_TRUE((*j).contains("software_version"));
    EXPECT_TRUE((*j).contains("start_time"));
  }
  EXPECT_EQ(a["frames"], 150);
  EXPECT_EQ(a["frames_3d"], 150);
  EXPECT_EQ(a["markers"], json::parse(R"([{"frame": 90, "t": 3.0}, {"frame": 135, "t": 4.5}])"));
  EXPECT_EQ(b["frames"], 90);
  EXPECT_EQ(b["markers"], json::parse(R"([{"frame": 75, "t": 2.5}])"));
  for (const auto& take : t) {
    EXPECT_TRUE(std::filesystem::exists(take / "take.bvh"));
    EXPECT_GT(std::filesystem::file_size(take / "review.avi"), 10000u);
    EXPECT_FALSE(std::filesystem::exists(take / ".reserve"));
  }
  EXPECT_EQ(count_complete_rows((t[0] / "joints2d.csv").string()), 150);
}

TEST(BoxScenario, MarkWhileNotRecordingIsIgnoredWithABlink) {
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 0.5, "mark");
  const auto r = run_scenario(dir, scenario(1.5, events), config_arg(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("mark ignored"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("LED REC on"), std::string::npos) << r.out;
  EXPECT_TRUE(takes(dir).empty());
}

// Reads take.bvh back with core's BVH reader and compares every joint with joints3d.csv.
double max_bvh_error_m(const std::filesystem::path& take) {
  auto clip = parse_bvh(read_text(take / "take.bvh"));
  EXPECT_TRUE(clip.ok()) << clip.error();
  if (!clip.ok()) return 1e9;
  auto rows = read_joints3d_csv((take / "joints3d.csv").string(), BodyKind::full);
  EXPECT_TRUE(rows.ok()) << rows.error();
  if (!rows.ok()) return 1e9;
  EXPECT_EQ(clip->frames, static_cast<int>(rows->size()));
  std::array<int, kJointCount> bvh_index{};
  for (int j = 0; j < kJointCount; ++j) {
    const std::string name = take_bvh_joint_name(static_cast<Joint>(j));
    bvh_index[static_cast<std::size_t>(j)] = -1;
    for (std::size_t b = 0; b < clip->joints.size(); ++b)
      if (clip->joints[b].name == name)
        bvh_index[static_cast<std::size_t>(j)] = static_cast<int>(b);
    EXPECT_GE(bvh_index[static_cast<std::size_t>(j)], 0) << name;
  }
  double worst = 0;
  std::vector<Eigen::Vector3d> world;
  for (int f = 0; f < clip->frames; ++f) {
    forward_kinematics(*clip, f, world);
    for (int j = 0; j < kJointCount; ++j) {
      const int b = bvh_index[static_cast<std::size_t>(j)];
      if (b < 0) continue;
      const Eigen::Vector3d want =
          (*rows)[static_cast<std::size_t>(f)].joints[static_cast<std::size_t>(j)].cast<double>();
      worst = std::max(worst, (world[static_cast<std::size_t>(b)] - want).norm());
    }
  }
  return worst;
}

TEST(BoxScenario, TakeBvhReadBackGivesTheThreeDJointsWithinAMillimetre) {
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 0.5, "record");
  click(events, 6.5, "record");
  const auto r = run_scenario(dir, scenario(7, events), config_arg(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_LT(max_bvh_error_m(t[0]), 0.001);
  // The skeleton in the BVH has the calibrated lengths (the neck's End Site is the head link).
  const json j = take_json(t[0]);
  auto clip = parse_bvh(read_text(t[0] / "take.bvh"));
  ASSERT_TRUE(clip.ok());
  for (const auto& joint : clip->joints) {
    if (joint.name == "neck:end") {
      EXPECT_NEAR(joint.offset.norm(),
                  j["calibration"]["link_lengths_m"]["neck-head"].get<double>(), 1e-5);
    }
  }
}

TEST(BoxScenario, KillHalfwayLeavesATakeTheNextStartRecovers) {
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 0.5, "record");  // a complete take first: recovery must not touch it
  click(events, 2.0, "record");
  click(events, 3.0, "record");
  const auto r = run_scenario(
      dir, scenario(20, events, json::array({{{"t", 6.0}, {"kind", "kill"}}})), config_arg(dir));
  EXPECT_EQ(r.signal, 9) << r.out << r.err;
  auto t = takes(dir);
  ASSERT_EQ(t.size(), 2u);
  const std::string first_before = read_text(t[0] / "take.json");
  const std::string first_bvh_before = read_text(t[0] / "take.bvh");
  EXPECT_TRUE(take_json(t[0])["complete"].get<bool>());
  EXPECT_FALSE(take_json(t[1])["complete"].get<bool>());
  EXPECT_FALSE(std::filesystem::exists(t[1] / "take.bvh"));
  const std::string rows3_before = read_text(t[1] / "joints3d.csv");

  // The next start (a short scenario with no presses) recovers the cut-off take.
  const auto again = run_scenario(dir, scenario(0.5, json::array()), config_arg(dir));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("recovered take"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("decoded now)"), std::string::npos) << again.out;
  t = takes(dir);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(read_text(t[0] / "take.json"), first_before);
  EXPECT_EQ(read_text(t[0] / "take.bvh"), first_bvh_before);
  const json k = take_json(t[1]);
  EXPECT_TRUE(k["complete"].get<bool>());
  EXPECT_TRUE(k["recovered"].get<bool>());
  EXPECT_EQ(k["stop_reason"], "power_loss");
  EXPECT_TRUE(k["calibration"]["calibrated"].get<bool>());
  // Killed after the frame 3 s into the take (frame 90); flushed every 0.5 s of take time in
  // lockstep: every frame up to the last flush is there.
  EXPECT_GE(k["frames"].get<int>(), 75);
  EXPECT_LE(k["frames"].get<int>(), 91);
  // The frames inside the decoder's lag at the kill are decoded now; the rows recorded stay.
  EXPECT_EQ(k["frames_3d"], k["frames"]);
  const std::string recorded = rows3_before.substr(0, rows3_before.rfind('\n') + 1);
  EXPECT_EQ(read_text(t[1] / "joints3d.csv").rfind(recorded, 0), 0u);
  const auto rows3 = read_joints3d_csv((t[1] / "joints3d.csv").string(), BodyKind::full);
  ASSERT_TRUE(rows3.ok()) << rows3.error();
  const auto first_new =
      static_cast<std::size_t>(std::count(recorded.begin(), recorded.end(), '\n') - 1);
  ASSERT_GT(first_new, 0u);
  ASSERT_LT(first_new, rows3->size());
  for (std::size_t j = 0; j < kJointCount; ++j)  // no jump where the decoded rows begin
    EXPECT_LT(((*rows3)[first_new].joints[j] - (*rows3)[first_new - 1].joints[j]).norm(), 0.1)
        << "joint " << j;
  EXPECT_LT(max_bvh_error_m(t[1]), 0.001);
  // Recovery happens once: a third start changes nothing.
  const std::string recovered = read_text(t[1] / "take.json");
  ASSERT_EQ(run_scenario(dir, scenario(0.2, json::array()), config_arg(dir)).exit_code, 0);
  EXPECT_EQ(read_text(t[1] / "take.json"), recovered);
}

TEST(BoxScenario, DiskFullStopsTheTakeCleanlyLightsFaultAndKeepsWhatWasWritten) {
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 1.0, "record");
  click(events, 6.0, "record");  // ignored: the take already stopped
  const auto r =
      run_scenario(dir, scenario(7, events, json::array({{{"t", 3.0}, {"kind", "disk_full"}}})),
                   config_arg(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("disk error"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("LED FAULT on"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("state fault"), std::string::npos) << r.out;
  const auto t = takes(dir);
  ASSERT_GE(t.size(), 1u);
  const json j = take_json(t[0]);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(j["stop_reason"], "disk_full");
  EXPECT_NE(j["disk_error"].get<std::string>().find("No space left"), std::string::npos);
  // 2 s of take before the disk filled, flushed every 0.5 s: at least the first 1.5 s on disk.
  EXPECT_GE(j["frames"].get<int>(), 45);
  EXPECT_LE(j["frames"].get<int>(), 61);
  EXPECT_TRUE(std::filesystem::exists(t[0] / "take.bvh"));
}

TEST(BoxScenario, CameraLossMidTakeFinishesTheTakeAndLightsFault) {
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 1.0, "record");
  const auto r =
      run_scenario(dir, scenario(6, events, json::array({{{"t", 3.0}, {"kind", "camera_loss"}}})),
                   config_arg(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("camera lost"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("LED FAULT on"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("LED READY off"), std::string::npos) << r.out;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u);
  const json j = take_json(t[0]);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(j["stop_reason"], "camera_loss");
  EXPECT_EQ(j["frames"], 60);
  EXPECT_EQ(j["frames_3d"], 60);
}

TEST(BoxScenario, ACameraThatComesBackIsReopenedAndTheBoxIsReadyAgain) {
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 1.0, "record");
  click(events, 7.5, "record");  // the next take, once the camera is back
  click(events, 8.5, "record");
  // Lost at 3 s for 3 s; the box tries every 2 s: at 5 s (still gone), at 7 s (back).
  const auto r = run_scenario(
      dir,
      scenario(9, events, json::array({{{"t", 3.0}, {"kind", "camera_loss"}, {"seconds", 3.0}}})),
      config_arg(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lost = r.out.find("camera lost");
  const auto still = r.out.find("[    5.000] camera still lost");
  const auto back = r.out.find("[    7.000] camera back");
  ASSERT_NE(lost, std::string::npos) << r.out;
  ASSERT_NE(still, std::string::npos) << r.out;
  ASSERT_NE(back, std::string::npos) << r.out;
  EXPECT_LT(lost, still);
  EXPECT_LT(still, back);
  EXPECT_NE(r.out.find("[    7.000] state ready", back), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("LED FAULT off", back), std::string::npos) << r.out;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 2u) << r.out;
  const json first = take_json(t[0]), second = take_json(t[1]);
  EXPECT_EQ(first["stop_reason"], "camera_loss");
  EXPECT_EQ(first["frames"], 60);  // kept: 1 s to 3 s
  EXPECT_TRUE(second["complete"].get<bool>());
  EXPECT_EQ(second["stop_reason"], "record_button");
  EXPECT_EQ(second["frames"], 30);
  EXPECT_EQ(second["frames_3d"], 30);
  EXPECT_EQ(second["dropped_frames"], 0);  // frames never made while it was away are not drops
}

TEST(BoxScenario, ACameraConnectedAfterStartUpIsFoundAndTheBoxBecomesReady) {
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 1.0, "record");  // ignored: no camera yet
  click(events, 5.0, "record");
  click(events, 6.5, "record");
  json s = scenario(7.5, events);
  s["camera_connected_at"] = 3.0;
  // The box looks every 2 s from its first loop (0.1 s): at 0.1 and 2.1 s (none), at 4.1 (found).
  const auto r = run_scenario(dir, s, config_arg(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("[    1.000] record ignored (no camera)"), std::string::npos) << r.out;
  const auto fault = r.out.find("LED FAULT on");
  const auto found = r.out.find("[    4.100] camera found");
  ASSERT_NE(fault, std::string::npos) << r.out;
  ASSERT_NE(found, std::string::npos) << r.out;
  EXPECT_LT(fault, found);
  EXPECT_NE(r.out.find("[    4.100] state ready", found), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("LED FAULT off", found), std::string::npos) << r.out;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u) << r.out;
  const json j = take_json(t[0]);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(j["stop_reason"], "record_button");
  EXPECT_EQ(j["frames"], 45);         // 5.0 s to 6.5 s
  EXPECT_EQ(j["dropped_frames"], 0);  // the frames before it was connected were never made
}

TEST(BoxScenario, WithRetriesOffALostCameraStaysAFault) {
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 5.0, "record");  // ignored: no camera
  const auto r = run_scenario(
      dir,
      scenario(6, events, json::array({{{"t", 1.0}, {"kind", "camera_loss"}, {"seconds", 1.0}}})),
      config_arg(dir, {{"camera", {{"retry_interval_s", 0}}}}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("camera back"), std::string::npos) << r.out;
  EXPECT_TRUE(takes(dir).empty()) << r.out;
}

TEST(BoxScenario, BouncingButtonsCountAsOnePressEach) {
  const auto dir = scratch_dir();
  json events = json::array();
  // Each press and release bounces: 5 edges within 4 ms.
  auto bouncy = [&](double t, const char* button, bool pressed) {
    for (int i = 0; i < 5; ++i) {
      const bool closed = pressed ? i % 2 == 0 : i % 2 == 1;
      events.push_back(closed ? press(t + 0.001 * i, button) : release(t + 0.001 * i, button));
    }
  };
  bouncy(1.0, "record", true);
  bouncy(1.2, "record", false);
  bouncy(3.0, "mark", true);
  bouncy(3.1, "mark", false);
  bouncy(5.0, "record", true);
  bouncy(5.2, "record", false);
  const auto r = run_scenario(dir, scenario(6, events), config_arg(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u) << r.out;
  const json j = take_json(t[0]);
  EXPECT_EQ(j["frames"], 120);
  EXPECT_EQ(j["markers"], json::parse(R"([{"frame": 60, "t": 2.0}])"));
}

TEST(BoxScenario, DroppedFramesAndAStalledCameraAreCountedAndBlinkFault) {
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 1.0, "record");
  click(events, 6.0, "record");
  const json faults = json::array({{{"t", 2.0}, {"kind", "drop_frames"}, {"count", 5}},
                                   {{"t", 3.0}, {"kind", "camera_stall"}, {"seconds", 1.0}}});
  const auto r = run_scenario(dir, scenario(7, events, faults), config_arg(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("camera stalled"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("LED FAULT on"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("LED FAULT off"), std::string::npos) << r.out;  // blinking, not solid
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u);
  const json j = take_json(t[0]);
  EXPECT_EQ(j["dropped_frames"], 5 + 30);
  EXPECT_EQ(j["frames"], 150 - 35);
  EXPECT_EQ(j["stop_reason"], "record_button");
}

TEST(BoxScenario, MarksBeyondThoseThatCanWaitForAFrameAreCountedNotLostSilently) {
  // 300 presses (40 ms down, 40 ms up: past the 30 ms debounce) while the camera stalls for 26 s:
  // 256 wait for the first frame after it.
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 1.0, "record");
  for (int i = 0; i < 300; ++i) {
    events.push_back(press(2.5 + 0.08 * i, "mark"));
    events.push_back(release(2.54 + 0.08 * i, "mark"));
  }
  click(events, 29.5, "record");
  const json faults = json::array({{{"t", 2.0}, {"kind", "camera_stall"}, {"seconds", 26.0}}});
  const auto r = run_scenario(dir, scenario(30, events, faults), config_arg(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("mark 256\n"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("mark 257"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mark not kept: 256 marks already wait for the next frame"),
            std::string::npos);
  EXPECT_NE(r.out.find("256 marks (44 not kept)"), std::string::npos) << r.out;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u);
  const json j = take_json(t[0]);
  EXPECT_EQ(j["marks_not_kept"], 44);
  ASSERT_EQ(j["markers"].size(), 256u);
  // All on the first frame after the stall.
  EXPECT_EQ(j["markers"][0]["frame"], j["markers"][255]["frame"]);
}

TEST(BoxScenario, HoldingRecordShutsTheBoxDownFinishingTheTake) {
  const auto dir = scratch_dir();
  json events = json::array();
  events.push_back(press(1.0, "record"));
  events.push_back(release(4.5, "record"));
  const auto r = run_scenario(dir, scenario(10, events), config_arg(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("state shutting_down"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("scenario over"), std::string::npos) << r.out;  // stopped at 4 s
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(take_json(t[0])["stop_reason"], "shutdown");
  EXPECT_EQ(take_json(t[0])["frames"], 90);
}

TEST(BoxScenario, SigtermFinishesTheTakeInProgress) {
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 1.0, "record");
  write_text(dir / "scenario.json", scenario(100000, events).dump());
  // A scenario far longer than the test: SIGTERM arrives while the take is being recorded (2 s
  // after the box says it records, however slow the loaded host is to start it).
  const std::string command =
      "sh -c '" + std::string(MOCAP_BOX_COMMAND) + " --platform sim --scenario " +
      (dir / "scenario.json").string() + " --out " + (dir / "takes").string() + " " +
      config_arg(dir) + " >" + (dir / "out.txt").string() +
      " 2>&1 & pid=$!; i=0; while ! grep -q \"state recording\" " + (dir / "out.txt").string() +
      " && [ $i -lt 600 ]; do sleep 0.1; i=$((i+1)); done; sleep 2; kill -TERM $pid; wait $pid; "
      "echo exit=$? >>" +
      (dir / "out.txt").string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const std::string out = read_text(dir / "out.txt");
  EXPECT_NE(out.find("signal: finishing"), std::string::npos) << out;
  EXPECT_NE(out.find("exit=0"), std::string::npos) << out;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u) << out;
  const json j = take_json(t[0]);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_FALSE(j["recovered"].get<bool>());
  EXPECT_EQ(j["stop_reason"], "signal");
  // More frames than the decoder's lag (10), so the stop flushes the decoder's last frames; not
  // more: 2 s of the box under qemu on a loaded host gave 21 frames.
  EXPECT_GT(j["frames"].get<int>(), 10);
  EXPECT_EQ(j["frames_3d"], j["frames"]);
}

TEST(BoxConfigFile, BadKeyIsRefusedWithItsName) {
  const auto dir = scratch_dir();
  write_text(dir / "bad.conf", R"({"camera": {"fsp": 30}})");
  const auto r =
      run_scenario(dir, scenario(1, json::array()), "--config " + (dir / "bad.conf").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("unknown key \"camera.fsp\""), std::string::npos) << r.err;
  EXPECT_TRUE(takes(dir).empty());
}

TEST(BoxBoard, WithoutAGpioChipTheBoxSaysSo) {
  if (std::filesystem::exists("/dev/gpiochip0")) GTEST_SKIP() << "this machine has a GPIO chip";
  const auto dir = scratch_dir();
  const auto r = run_box(dir, "--platform board " + config_arg(dir));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("GPIO: cannot open chip \"gpiochip0\""), std::string::npos) << r.err;
}

}  // namespace
}  // namespace mocap::firmware
