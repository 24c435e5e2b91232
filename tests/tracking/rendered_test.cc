// The tracker on the simulated camera's frames (platform/sim: shaded solids, z-buffer, sensor
// noise, blur and drift) of a real CMU dance excerpt, with the default joint offsets and no known
// first pose: the joints land near the truth and every part is found in most frames.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "excerpt_scene.h"
#include "tracking_fixtures.h"

namespace mocap::tracking {
namespace {

TEST(Rendered, CmuDanceExcerptIsTrackedNearTheTruth) {
  const Scene scene = test::cmu_excerpt_scene();
  ASSERT_FALSE(scene.truth.empty());
  const sim::ClipPoses poses(scene.truth, scene.fps);
  auto filming = test::film(poses, scene.fps);
  ASSERT_TRUE(filming);
  auto& [camera, frame, background, truth] = *filming;
  TrackerConfig config;  // default joint offsets
  auto tracker = Tracker::create(config, test::shipped_skin_model());
  ASSERT_TRUE(tracker.ok());
  ASSERT_TRUE((*tracker)->learn_background(test::bgr_view(background)).ok());
  std::vector<double> errors;
  int frames = 0, found = 0;
  TrackedFrame out;
  while (!camera.finished() && frames < 90) {
    ASSERT_TRUE(camera.capture(frame, truth).ok());
    ASSERT_TRUE((*tracker)->track(test::bgr_view(frame), out).ok());
    ++frames;
    found += out.all_parts_found;
    for (int k = 0; k < kUpperJointCount; ++k)
      errors.push_back((out.joints.joints[static_cast<std::size_t>(k)] -
                        truth.joints2[static_cast<std::size_t>(k)])
                           .norm());
  }
  ASSERT_GT(frames, 30);
  double mean = 0;
  for (double e : errors) mean += e;
  mean /= static_cast<double>(errors.size());
  std::sort(errors.begin(), errors.end());
  const double p95 = errors[errors.size() * 95 / 100];
  EXPECT_LT(mean, 6.0);  // measured 5.2 px
  EXPECT_LT(p95, 16.0);  // measured 11.7 px
  EXPECT_GT(static_cast<double>(found) / frames, 0.8);
  std::printf("rendered excerpt: %d frames, mean %.2f px, p95 %.2f px, all parts found %.2f\n",
              frames, mean, p95, static_cast<double>(found) / frames);
}

}  // namespace
}  // namespace mocap::tracking
