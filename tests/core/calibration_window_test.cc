// The calibration window and the body's scale in front of a decoder: what reaches the sink, when,
// in what order, and with what scale taken off.
#include "mocap/core/calibration_window.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "standing_pose.h"

namespace mocap {
namespace {

// The calibration pose in the image (u right, v down, the neck 140 px above the centre), moved
// `du` px to the right.
Joints2 held_pose(float du = 0) {
  const Joints3 p = test::t_pose();
  Joints2 out{};
  for (std::size_t j = 0; j < out.size(); ++j) out[j] = {320 + p[j].x() + du, 240 - p[j].y()};
  return out;
}

// Every frame the sink got, and where in the sequence the calibration came.
struct Recorder final : CalibratedFrameSink {
  struct Frame {
    Joints2 joints;
    int cues;  // -1: no evidence
    float scale;
  };
  std::vector<Frame> frames;
  int calibrations = 0, calibrated_after = -1;
  Calibration calibration;
  void calibrated(const Calibration& c) override {
    ++calibrations;
    calibrated_after = static_cast<int>(frames.size());
    calibration = c;
  }
  void take(const Joints2& joints, const ImageEvidence* evidence, float scale) override {
    frames.push_back({joints, evidence ? evidence->cue_count : -1, scale});
  }
};

ImageEvidence one_cue() {
  ImageEvidence e;
  e.add(OcclusionCue{});
  return e;
}

TEST(CalibrationWindow, WithoutAWindowEveryFrameGoesStraightOn) {
  CalibrationWindowConfig c;
  c.frames = 0;
  CalibrationWindow w(c);
  w.begin();
  Recorder r;
  const ImageEvidence e = one_cue();
  for (int f = 0; f < 3; ++f) {
    w.push(held_pose(static_cast<float>(f)), NAN, &e, r);
    ASSERT_EQ(r.frames.size(), static_cast<std::size_t>(f + 1));
  }
  w.finish(r);
  EXPECT_EQ(r.calibrations, 0);
  EXPECT_TRUE(w.decided());
  for (const auto& f : r.frames) {
    EXPECT_EQ(f.cues, 1);
    EXPECT_EQ(f.scale, 1.0f);
  }
}

TEST(CalibrationWindow, HoldsTheWindowUntilFullThenCalibratesBeforeItsFrames) {
  CalibrationWindowConfig c;
  c.frames = 10;
  CalibrationWindow w(c);
  w.begin();
  Recorder r;
  const ImageEvidence e = one_cue();
  for (int f = 0; f < 9; ++f) w.push(held_pose(0.1f * static_cast<float>(f)), NAN, &e, r);
  EXPECT_TRUE(r.frames.empty());
  EXPECT_FALSE(w.decided());
  w.push(held_pose(0.9f), NAN, &e, r);
  ASSERT_EQ(r.calibrations, 1);
  EXPECT_EQ(r.calibrated_after, 0);
  EXPECT_TRUE(r.calibration.calibrated);
  EXPECT_EQ(r.calibration.window_frames, 10);
  ASSERT_EQ(r.frames.size(), 10u);
  for (int f = 0; f < 10; ++f) {
    const auto& got = r.frames[static_cast<std::size_t>(f)];
    EXPECT_FLOAT_EQ(got.joints[0].x(), held_pose(0.1f * static_cast<float>(f))[0].x()) << f;
    EXPECT_EQ(got.cues, -1) << "the window's evidence is not kept unless asked";
  }
  w.push(held_pose(), NAN, &e, r);
  ASSERT_EQ(r.frames.size(), 11u);
  EXPECT_EQ(r.frames.back().cues, 1);
}

TEST(CalibrationWindow, KeepsTheWindowsEvidenceWhenAsked) {
  CalibrationWindowConfig c;
  c.frames = 4;
  c.keep_window_evidence = true;
  CalibrationWindow w(c);
  w.begin();
  Recorder r;
  const ImageEvidence e = one_cue();
  for (int f = 0; f < 4; ++f) w.push(held_pose(), NAN, f == 2 ? &e : nullptr, r);
  ASSERT_EQ(r.frames.size(), 4u);
  EXPECT_EQ(r.frames[0].cues, 0);
  EXPECT_EQ(r.frames[2].cues, 1);
}

TEST(CalibrationWindow, FinishDecidesAWindowThatNeverFilled) {
  CalibrationWindowConfig c;
  c.frames = 30;
  CalibrationWindow w(c);
  w.begin();
  Recorder r;
  for (int f = 0; f < 5; ++f) w.push(held_pose(), NAN, nullptr, r);
  EXPECT_TRUE(r.frames.empty());
  w.finish(r);
  ASSERT_EQ(r.calibrations, 1);
  EXPECT_EQ(r.calibration.window_frames, 5);
  EXPECT_EQ(r.frames.size(), 5u);
}

TEST(CalibrationWindow, AWindowNotInThePoseLeavesTheTakeUncalibrated) {
  CalibrationWindowConfig c;
  c.frames = 6;
  c.follow_scale = true;
  CalibrationWindow w(c);
  w.begin();
  Recorder r;
  Joints2 arms_down = held_pose();
  arms_down[index(Joint::left_wrist)] =
      arms_down[index(Joint::left_shoulder)] + Eigen::Vector2f(0, 120);
  for (int f = 0; f < 6; ++f) w.push(arms_down, NAN, nullptr, r);
  ASSERT_EQ(r.calibrations, 1);
  EXPECT_FALSE(r.calibration.calibrated);
  EXPECT_FALSE(w.follows_scale());
  EXPECT_EQ(r.frames.size(), 6u);
}

TEST(CalibrationWindow, FollowsTheFloorWithTheHalfWindowsDelayAndTakesTheScaleOff) {
  CalibrationWindowConfig c;
  c.frames = 10;
  c.follow_scale = true;
  c.scale_half_window = 2;
  CalibrationWindow w(c);
  EXPECT_EQ(w.scale_delay(), 2);
  w.begin();
  Recorder r;
  for (int f = 0; f < 10; ++f) w.push(held_pose(), NAN, nullptr, r);
  ASSERT_TRUE(r.calibration.calibrated);
  ASSERT_TRUE(w.follows_scale());
  EXPECT_EQ(w.scale_source(), ScaleSource::floor);
  EXPECT_NEAR(w.scale_reference(), held_pose()[index(Joint::left_ankle)].y(), 1e-3f);
  EXPECT_EQ(r.frames.size(), 8u);  // the last two wait for their scale
  // The dancer 1.25 times as large in the image (nearer), about the principal point.
  Joints2 nearer = held_pose();
  for (auto& p : nearer) p = c.principal_point + (p - c.principal_point) * 1.25f;
  for (int f = 0; f < 10; ++f) w.push(nearer, NAN, nullptr, r);
  w.finish(r);
  ASSERT_EQ(r.frames.size(), 20u);
  EXPECT_FLOAT_EQ(r.frames.front().scale, 1.0f);
  const auto& last = r.frames.back();
  EXPECT_NEAR(last.scale, 1.25f, 1e-4f);
  for (std::size_t j = 0; j < last.joints.size(); ++j)
    EXPECT_LT((last.joints[j] - held_pose()[j]).norm(), 1e-2f) << j;
}

}  // namespace
}  // namespace mocap
