// The calibration pose: found in the simulated dancer's pose, lengths and scale recovered.
#include "mocap/core/calibration.h"

#include <random>

#include <gtest/gtest.h>

#include "box_test_support.h"
#include "mocap/core/scene.h"
#include "mocap/platform/dancer_motion.h"

namespace mocap::firmware {
namespace {

using testing::project;

TEST(Calibration, RecoversLinkLengthsAndAFirstPoseFromANoisyCalibrationPose) {
  auto dancer = platform::DancerMotion::from_bvh(
      testing::read_text(std::string(MOCAP_FIXTURES_DIR) + "/cmu_05_02.bvh"), {});
  ASSERT_TRUE(dancer.ok()) << dancer.error();
  std::mt19937_64 rng(7);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  std::vector<Joints2> window(30, project(dancer->calibration_pose()));
  for (auto& f : window)
    for (auto& j : f) {
      const float du = noise(rng);  // drawn in order: argument order differs between compilers
      j += Eigen::Vector2f(du, noise(rng));
    }
  const Calibration c = calibrate(window, BodyKind::full, 1.70);
  ASSERT_TRUE(c.calibrated);
  EXPECT_EQ(c.pose_frames, 30);
  for (int l = 0; l < kMaxLinks; ++l)
    EXPECT_NEAR(c.lengths.px[l], dancer->lengths().px[l], 2.0) << link_name(l);
  for (const auto& j : c.initial_pose) EXPECT_EQ(j.z(), 0.0f);
  EXPECT_NEAR(c.metres_per_pixel, kMmPerPx / 1000.0, 0.05 * kMmPerPx / 1000.0);
  // Where the floor is: the lower ankle's row.
  const Joints2 still = project(dancer->calibration_pose());
  const auto row = [&still](Joint j) { return still[index(j)].y(); };
  EXPECT_NEAR(c.floor_row, std::max(row(Joint::left_ankle), row(Joint::right_ankle)), 1.0);
  EXPECT_GT(c.floor_row, 240.0f);
}

TEST(Calibration, ADancingFirstFrameIsNoCalibration) {
  auto dancer = platform::DancerMotion::from_bvh(
      testing::read_text(std::string(MOCAP_FIXTURES_DIR) + "/cmu_05_02.bvh"), {});
  ASSERT_TRUE(dancer.ok());
  std::vector<Joints2> window;
  for (int f = 0; f < 30; ++f)
    window.push_back(project(dancer->pose_at(std::int64_t{f} * 33'333'333 + 5'000'000'000)));
  EXPECT_FALSE(looks_like_calibration_pose(window[0], BodyKind::full));
  EXPECT_FALSE(calibrate(window, BodyKind::full, 1.70).calibrated);
}

// The window of a dancer who holds the calibration pose from frame `from` on; before that she
// is dancing (frames 5 s into the clip).
std::vector<Joints2> window_from(const platform::DancerMotion& dancer, int from) {
  std::vector<Joints2> window;
  for (int f = 0; f < 30; ++f)
    window.push_back(f < from
                         ? project(dancer.pose_at(std::int64_t{f} * 33'333'333 + 5'000'000'000))
                         : project(dancer.calibration_pose()));
  return window;
}

TEST(Calibration, APoseReachedInTheFirstFramesCalibratesFromItsFirstHeldFrame) {
  auto dancer = platform::DancerMotion::from_bvh(
      testing::read_text(std::string(MOCAP_FIXTURES_DIR) + "/cmu_05_02.bvh"), {});
  ASSERT_TRUE(dancer.ok());
  const Calibration c = calibrate(window_from(*dancer, 3), BodyKind::full, 1.70);
  ASSERT_TRUE(c.calibrated);
  EXPECT_EQ(c.first_pose_frame, 3);
  EXPECT_EQ(c.pose_frames, 27);
  for (int l = 0; l < kMaxLinks; ++l)  // left and right are averaged: the clip's differ by ~3 px
    EXPECT_NEAR(c.lengths.px[l], dancer->lengths().px[l], 2.0) << link_name(l);
  const Joints2 first = project(dancer->calibration_pose());
  EXPECT_NEAR(c.initial_pose[index(Joint::neck)].x(), first[index(Joint::neck)].x(), 1e-3);
}

TEST(Calibration, APoseTakenLateIsNoCalibration) {
  auto dancer = platform::DancerMotion::from_bvh(
      testing::read_text(std::string(MOCAP_FIXTURES_DIR) + "/cmu_05_02.bvh"), {});
  ASSERT_TRUE(dancer.ok());
  // From frame 8 of 30: held for 73 % of the window, but not from its start.
  const Calibration c = calibrate(window_from(*dancer, 8), BodyKind::full, 1.70);
  EXPECT_FALSE(c.calibrated);
  EXPECT_EQ(c.first_pose_frame, 8);
}

TEST(Calibration, APoseNotHeldStillIsNoCalibration) {
  auto dancer = platform::DancerMotion::from_bvh(
      testing::read_text(std::string(MOCAP_FIXTURES_DIR) + "/cmu_05_02.bvh"), {});
  ASSERT_TRUE(dancer.ok());
  // Arms out the whole time, but walking sideways 3 px a frame (90 px over the window).
  std::vector<Joints2> window(30, project(dancer->calibration_pose()));
  for (std::size_t f = 0; f < window.size(); ++f)
    for (auto& j : window[f]) j.x() += 3.0f * static_cast<float>(f);
  for (const auto& w : window) ASSERT_TRUE(looks_like_calibration_pose(w, BodyKind::full));
  EXPECT_FALSE(calibrate(window, BodyKind::full, 1.70).calibrated);
}

}  // namespace
}  // namespace mocap::firmware
