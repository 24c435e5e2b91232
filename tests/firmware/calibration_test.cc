// The calibration pose: found in the simulated dancer's pose, lengths and scale recovered.
#include "mocap/firmware/calibration.h"

#include <random>

#include <gtest/gtest.h>

#include "box_test_support.h"
#include "mocap/core/scene.h"
#include "mocap/platform/sim_dancer.h"

namespace mocap::firmware {
namespace {

Joints2 project(const Joints3& p) {
  Joints2 j{};
  for (std::size_t i = 0; i < p.size(); ++i) j[i] = {p[i].x(), -p[i].y()};
  return j;
}

TEST(Calibration, RecoversLinkLengthsAndAFirstPoseFromANoisyCalibrationPose) {
  auto dancer = platform::SimDancer::from_bvh(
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
}

TEST(Calibration, ADancingFirstFrameIsNoCalibration) {
  auto dancer = platform::SimDancer::from_bvh(
      testing::read_text(std::string(MOCAP_FIXTURES_DIR) + "/cmu_05_02.bvh"), {});
  ASSERT_TRUE(dancer.ok());
  std::vector<Joints2> window;
  for (int f = 0; f < 30; ++f)
    window.push_back(project(dancer->pose_at(std::int64_t{f} * 33'333'333 + 5'000'000'000)));
  EXPECT_FALSE(looks_like_calibration_pose(window[0], BodyKind::full));
  EXPECT_FALSE(calibrate(window, BodyKind::full, 1.70).calibrated);
}

}  // namespace
}  // namespace mocap::firmware
