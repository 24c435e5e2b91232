// The fixed-lag smoother against a known trajectory, its outlier gate and its lag; and the whole
// frame loop (tracker + smoother) allocating nothing after start-up.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "mocap/eval/alloc_counter.h"
#include "tracking_fixtures.h"

namespace mocap::tracking {
namespace {

TEST(FixedLagSmoother, ReducesNoiseRejectsAnOutlierAndKeepsItsLag) {
  SmootherOptions o;
  o.lag = 10;
  FixedLagSmoother smoother(o);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 2.0f);
  const auto truth = [](int t) {
    const float f = static_cast<float>(t);
    return Eigen::Vector2f(300 + 40 * std::sin(0.1f * f), 200 + 2.0f * f);
  };
  double raw_err = 0, smooth_err = 0;
  int out_frames = 0, first_out_at = -1;
  TrackedFrame in, out;
  in.joints.confidence.fill(1.0f);
  in.joints.flags.fill(JointFlag::seen);
  const int n = 120;
  for (int t = 0; t < n; ++t) {
    in.frame = t;
    for (auto& j : in.joints.joints) {
      const float du = noise(rng);  // drawn in order: argument order differs between compilers
      j = truth(t) + Eigen::Vector2f(du, noise(rng));
    }
    if (t == 60) in.joints.joints[0] += Eigen::Vector2f(60, -60);  // one wild measurement
    if (t > 20) raw_err += (in.joints.joints[1] - truth(t)).norm();
    if (smoother.push(in, out)) {
      if (first_out_at < 0) first_out_at = t;
      EXPECT_EQ(out.frame, t - o.lag);
      if (out.frame == 60) {
        EXPECT_GE(out.outliers, 1);
        EXPECT_LT((out.joints.joints[0] - truth(60)).norm(), 5.0f);
      }
      if (out.frame > 20)
        smooth_err += (out.joints.joints[1] - truth(static_cast<int>(out.frame))).norm();
      ++out_frames;
    }
  }
  while (smoother.flush(out)) ++out_frames;
  EXPECT_EQ(first_out_at, o.lag);
  EXPECT_EQ(out_frames, n);
  raw_err /= n - 21;
  smooth_err /= n - o.lag - 21;
  EXPECT_LT(smooth_err, 0.7 * raw_err);
}

TEST(FixedLagSmoother, AJointThatJumpsAndStaysIsFollowedWithinTwoFrames) {
  // A hand found again 150 px away (the dancer moved while it was hidden): two outliers in a row
  // that agree are a real move. Without the restart the filter took ~7 frames to settle, with
  // errors of 20-140 px on the way (measured on the simulated calibration pose).
  SmootherOptions o;
  o.lag = 10;
  FixedLagSmoother smoother(o);
  TrackedFrame in, out;
  in.joints.confidence.fill(1.0f);
  in.joints.flags.fill(JointFlag::seen);
  std::vector<TrackedFrame> outs;
  for (int t = 0; t < 60; ++t) {
    in.frame = t;
    for (auto& j : in.joints.joints)
      j = t < 30 ? Eigen::Vector2f(100, 200) : Eigen::Vector2f(250, 80);
    if (smoother.push(in, out)) outs.push_back(out);
  }
  while (smoother.flush(out)) outs.push_back(out);
  ASSERT_EQ(outs.size(), 60u);
  for (int t = 0; t < 29; ++t)  // the past is not dragged toward the jump
    EXPECT_LT(
        (outs[static_cast<std::size_t>(t)].joints.joints[0] - Eigen::Vector2f(100, 200)).norm(),
        1.0f)
        << t;
  for (int t = 31; t < 60; ++t)
    EXPECT_LT(
        (outs[static_cast<std::size_t>(t)].joints.joints[0] - Eigen::Vector2f(250, 80)).norm(),
        2.0f)
        << t;
}

TEST(FixedLagSmoother, LostJointsAreBridged) {
  SmootherOptions o;
  o.lag = 4;
  FixedLagSmoother smoother(o);
  TrackedFrame in, out;
  in.joints.confidence.fill(1.0f);
  for (int t = 0; t < 30; ++t) {
    in.frame = t;
    const bool gone = t >= 10 && t < 15;
    in.joints.flags.fill(gone ? JointFlag::lost : JointFlag::seen);
    for (auto& j : in.joints.joints)
      j = gone ? Eigen::Vector2f(0, 0) : Eigen::Vector2f(100 + 3.0f * static_cast<float>(t), 50);
    if (smoother.push(in, out) && out.frame >= 10 && out.frame < 15) {
      EXPECT_NEAR(out.joints.joints[2].x(), 100 + 3.0f * static_cast<float>(out.frame), 1.5f);
    }
  }
}

TEST(TrackingAllocation, TrackAndSmoothAllocateNothingPerFrame) {
  const auto skin = test::shipped_skin_model();
  test::DrawnScene scene;
  std::vector<cv::Mat> frames, yuv(4);
  for (int i = 0; i < 4; ++i) {
    Joints3 p = test::standing_pose();
    for (auto& j : p) j += Eigen::Vector3f(3.0f * static_cast<float>(i), 0, 0);
    frames.push_back(scene.draw(p, i).clone());
    cv::cvtColor(frames.back(), yuv[static_cast<std::size_t>(i)], cv::COLOR_BGR2YUV_I420);
  }
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    auto tracker = test::make_tracker(body, scene.background, skin);
    SmootherOptions so;
    so.body = body;
    FixedLagSmoother smoother(so);
    TrackedFrame raw, smooth;
    const std::int64_t before = eval::allocation_count();
    for (int k = 0; k < 24; ++k) {
      const auto i = static_cast<std::size_t>(k % 4);
      const ImageView v = k % 2 ? test::bgr_view(frames[i]) : i420_view(yuv[i].data, 640, 480);
      ASSERT_TRUE(tracker->track(v, raw).ok());
      smoother.push(raw, smooth);
    }
    EXPECT_EQ(eval::allocation_count() - before, 0) << body_name(body);
  }
}

}  // namespace
}  // namespace mocap::tracking
