// The take pipeline's floor scale: a dancer who steps toward the camera after calibrating.
#include "mocap/firmware/take_pipeline.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "box_test_support.h"
#include "mocap/platform/dancer_motion.h"

namespace mocap::firmware {
namespace {

using testing::project;

struct Walk {
  std::vector<Joints2> frames;
  float forearm_px = 0;  // its calibrated length
};

// A second in the calibration pose, then the same pose with the left forearm foreshortened to
// 0.7 of its length (46 degrees out of the image plane) and the whole body `scale` times larger
// about the image centre, as a pinhole camera sees a dancer who stepped nearer.
Walk walk(float scale) {
  auto dancer = platform::DancerMotion::from_bvh(
      testing::read_text(std::string(MOCAP_FIXTURES_DIR) + "/cmu_05_02.bvh"), {});
  EXPECT_TRUE(dancer.ok()) << dancer.error();
  const Joints2 pose = project(dancer->calibration_pose());
  Walk w;
  w.frames.assign(30, pose);
  Joints2 near = pose;
  auto& wrist = near[index(Joint::left_wrist)];
  const auto& elbow = near[index(Joint::left_elbow)];
  w.forearm_px = (wrist - elbow).norm();
  wrist = elbow + 0.7f * (wrist - elbow);
  const Eigen::Vector2f centre(320, 240);
  for (auto& p : near) p = centre + scale * (p - centre);
  w.frames.insert(w.frames.end(), 60, near);
  return w;
}

struct Decoded {
  float forearm_dz_px = 0;  // the last frame's, in calibration px
  float body_scale = 0;
  bool follows = false;
};

Decoded decode(const Walk& w, bool floor_scale) {
  PipelineOptions o;
  o.body = BodyKind::full;
  o.follow_floor = floor_scale;
  TakePipeline pipeline(o);
  pipeline.begin_take();
  std::vector<Pose3Row> rows(static_cast<std::size_t>(pipeline.max_rows_per_push()));
  Pose3Row last;
  int count = 0;
  TrackedFrame f;
  f.found = true;
  f.confidence.fill(1.0f);
  for (const Joints2& joints : w.frames) {
    f.joints = joints;
    const int n = pipeline.push(f, rows);
    count += n;
    if (n > 0) last = rows[static_cast<std::size_t>(n - 1)];
  }
  const int n = pipeline.finish(rows);
  count += n;
  if (n > 0) last = rows[static_cast<std::size_t>(n - 1)];
  EXPECT_EQ(count, static_cast<int>(w.frames.size()));
  EXPECT_TRUE(pipeline.calibration().calibrated);
  const auto z = [&](Joint j) { return last.joints_m[index(j)].z(); };
  return {static_cast<float>(std::abs(z(Joint::left_wrist) - z(Joint::left_elbow)) /
                             pipeline.metres_per_pixel()),
          pipeline.body_scale(), pipeline.follows_scale()};
}

TEST(TakePipeline, TheFloorScaleKeepsTheCalibratedLengthsWhenTheDancerStepsNearer) {
  const Walk w = walk(1.25f);
  const float truth = std::sin(std::acos(0.7f)) * w.forearm_px;
  const Decoded followed = decode(w, true);
  EXPECT_TRUE(followed.follows);
  EXPECT_NEAR(followed.body_scale, 1.25f, 0.01f);
  EXPECT_NEAR(followed.forearm_dz_px, truth, 0.05f * w.forearm_px);
  // Without it the forearm looks 1.25 times as long, so nearer the image plane (0.48 of its
  // length out of it instead of 0.71).
  const Decoded fixed = decode(w, false);
  EXPECT_FALSE(fixed.follows);
  EXPECT_FLOAT_EQ(fixed.body_scale, 1.0f);
  EXPECT_LT(fixed.forearm_dz_px, truth - 0.15f * w.forearm_px);
}

TEST(TakePipeline, TheUpperBodyFollowsTheFaceWhenItIsSeen) {
  PipelineOptions o;
  o.body = BodyKind::upper;
  o.follow_face = true;
  TakePipeline pipeline(o);
  EXPECT_EQ(pipeline.scale_source(), ScaleSource::face);
  EXPECT_EQ(pipeline.max_rows_per_push(), 30 + o.lag + o.scale_half_window + 2);
  const Walk w = walk(1.25f);
  std::vector<Pose3Row> rows(static_cast<std::size_t>(pipeline.max_rows_per_push()));
  for (const bool seen : {false, true}) {
    pipeline.begin_take();
    TrackedFrame f;
    f.found = true;
    f.confidence.fill(1.0f);
    for (std::size_t i = 0; i < w.frames.size(); ++i) {
      f.joints = w.frames[i];
      // The face 20 px in the calibration pose, 25 px once 1.25x nearer.
      f.face_size = !seen ? std::numeric_limits<float>::quiet_NaN() : i < 30 ? 20.0f : 25.0f;
      pipeline.push(f, rows);
    }
    pipeline.finish(rows);
    ASSERT_TRUE(pipeline.calibration().calibrated);
    EXPECT_EQ(pipeline.follows_scale(), seen);
    EXPECT_NEAR(pipeline.body_scale(), seen ? 1.25f : 1.0f, 1e-4f);
    if (seen) {
      EXPECT_FLOAT_EQ(pipeline.scale_reference(), 20.0f);
    }
  }
}

}  // namespace
}  // namespace mocap::firmware
