// The take writer and recorder allocate nothing per frame, as their headers say: rows, markers
// and flushes (writer thread included), and the recorder's frames and joints once the calibration
// is sent. The allocation counter (mocap_eval) counts every thread of this process.
#include <gtest/gtest.h>

#include "../firmware/box_test_support.h"
#include "mocap/eval/alloc_counter.h"
#include "mocap/firmware/take_recorder.h"
#include "mocap/firmware/take_writer.h"
#include "mocap/platform/dancer_motion.h"

namespace mocap::firmware {
namespace {

TakeStart start(const std::filesystem::path& dir) {
  TakeStart s;
  s.dir = dir.string();
  s.doc = {{"body", "full"}};
  return s;
}

TEST(TakeAllocations, TheWriterAllocatesNothingPerRowMarkerOrFlush) {
  const auto dir = testing::scratch_dir();
  TakeWriter w({});
  const std::int64_t before_open = eval::allocation_count();
  ASSERT_TRUE(w.open(start(dir / "take")));
  w.wait_idle();
  const std::int64_t opened = eval::allocation_count();
  Joints2 px{};
  Joints3 m{};
  std::array<float, kJointCount> c{};
  c.fill(1);
  bool all_queued = true;
  for (std::int64_t f = 0; f < 3000; ++f) {
    px[0].x() = static_cast<float>(f);
    all_queued = w.push_joints2d(f, 0, px, c) && all_queued;
    all_queued = w.push_joints3d(f, 0, m, c) && all_queued;
    if (f % 100 == 0) all_queued = w.push_marker(f, 0) && all_queued;
    if (f % 30 == 0) all_queued = w.flush() && all_queued;
    if (f % 500 == 0) w.wait_idle();  // the ring never overflows
  }
  w.wait_idle();
  const std::int64_t after = eval::allocation_count();
  EXPECT_TRUE(all_queued);
  EXPECT_EQ(after - opened, 0) << "allocations while writing rows";
  EXPECT_GT(opened - before_open, 0) << "the counter sees the take's start: the check can fail";
  EXPECT_EQ(w.stats().rows_written, 6000);
  ASSERT_TRUE(w.close({}));
  w.wait_idle();
}

TEST(TakeAllocations, TheRecorderAllocatesNothingPerFrameOnceCalibrated) {
  const auto dir = testing::scratch_dir();
  auto dancer = platform::DancerMotion::from_bvh(
      testing::read_text(std::string(MOCAP_FIXTURES_DIR) + "/cmu_05_02.bvh"), {});
  ASSERT_TRUE(dancer.ok()) << dancer.error();
  BoxConfig config;
  config.take.review_video = false;  // OpenCV's MJPG encoder allocates (on the writer thread)
  TakeWriter writer({});
  TakeRecorder recorder(config, {}, /*source_delay=*/0, writer);
  recorder.begin((dir / "take").string(), {});
  // The dancer: the calibration pose held for 2 s, then the clip.
  TrackedFrame joints;
  joints.found = true;
  joints.confidence.fill(1);
  platform::FrameView frame;
  std::vector<std::int64_t> counts(300);  // sized here: its growth would be counted
  for (std::int64_t k = 0; k < 300; ++k) {
    const std::int64_t t_ns = k * 1'000'000'000 / 30;
    const Joints3 p = k < 60 ? dancer->calibration_pose() : dancer->pose_at(t_ns);
    joints.joints = testing::project(p);
    for (auto& j : joints.joints) j += Eigen::Vector2f(320, 460);
    frame.sequence = joints.sequence = k;
    recorder.add_frame(frame, static_cast<double>(k) / 30, k % 45 == 0);
    recorder.add_joints(joints);
    if (k % 30 == 29) writer.wait_idle();  // the writer's share is counted in the same frames
    counts[static_cast<std::size_t>(k)] = eval::allocation_count();
  }
  ASSERT_TRUE(recorder.calibration_decided());
  // From after the calibration was sent (within the first second) and take.json rewritten.
  EXPECT_EQ(counts[299] - counts[60], 0) << "allocations while recording";
  EXPECT_GT(counts[60] - counts[0], 0) << "the calibration is sent: the check can fail";
  recorder.finish(nullptr, {});
  writer.wait_idle();
}

}  // namespace
}  // namespace mocap::firmware
