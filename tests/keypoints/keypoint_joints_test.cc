// BlazePose's points to the body model's joints, depth cues, and the offsets' fit.
#include "mocap/core/keypoints/keypoint_joints.h"

#include <random>

#include <gtest/gtest.h>

namespace mocap::keypoints {
namespace {

// A standing person facing the camera, 100 px from hips to shoulders.
PoseLandmarks standing() {
  PoseLandmarks l;
  const auto set = [&](int i, float x, float y, float z = 0) {
    l.points[static_cast<std::size_t>(i)] = {{x, y}, z, 0.9f, 0.9f};
  };
  set(landmark::left_ear, 330, 90);
  set(landmark::right_ear, 310, 90);
  set(landmark::left_shoulder, 350, 150);
  set(landmark::right_shoulder, 290, 150);
  set(landmark::left_elbow, 360, 200, -10);
  set(landmark::right_elbow, 280, 200, 20);
  set(landmark::left_wrist, 365, 250, -30);
  set(landmark::right_wrist, 275, 250, 25);
  set(landmark::left_hip, 340, 250);
  set(landmark::right_hip, 300, 250);
  set(landmark::left_knee, 340, 330, -5);
  set(landmark::right_knee, 300, 330);
  set(landmark::left_ankle, 340, 410);
  set(landmark::right_ankle, 300, 410);
  return l;
}

TEST(KeypointJoints, BasesAreTheLandmarksAndTheirMidpoints) {
  const JointBases b = joint_bases(standing());
  EXPECT_EQ(b.point[index(Joint::head)], Eigen::Vector2f(320, 90));
  EXPECT_EQ(b.point[index(Joint::neck)], Eigen::Vector2f(320, 150));
  EXPECT_EQ(b.point[index(Joint::waist)], Eigen::Vector2f(320, 250));
  EXPECT_EQ(b.point[index(Joint::left_wrist)], Eigen::Vector2f(365, 250));
  EXPECT_EQ(b.up, Eigen::Vector2f(0, -100));
  EXPECT_EQ(b.side_upper, Eigen::Vector2f(-60, 0));  // left to right shoulder
  EXPECT_EQ(b.side_lower, Eigen::Vector2f(-40, 0));
}

TEST(KeypointJoints, OffsetsTurnWithTheBody) {
  KeypointJointModel m;
  m.offset = {};
  m.offset[index(Joint::head)] = {0.0f, 0.3f};  // 0.3 of the torso above the ears
  const Joints2 j = joints_from_bases(joint_bases(standing()), m);
  EXPECT_NEAR(j[index(Joint::head)].y(), 60, 1e-4);
  // The same body lying with its head to the image's right: the offset turns with it.
  PoseLandmarks lying = standing();
  for (auto& p : lying.points) p.image = Eigen::Vector2f(p.image.y(), 640 - p.image.x());
  const Joints2 k = joints_from_bases(joint_bases(lying), m);
  EXPECT_NEAR(k[index(Joint::head)].x(), 60, 1e-4);
  EXPECT_NEAR(k[index(Joint::head)].y(), 640 - 320, 1e-4);
}

TEST(KeypointJoints, ACueSaysTheNearerEndOfEachLink) {
  KeypointJointModel m;
  m.depth = {0.5f, 12};
  ImageEvidence e;
  depth_cues(joint_bases(standing()), m, BodyKind::full, e);
  ASSERT_EQ(e.scale_cue_count, kMaxLinks);
  // The left forearm: the wrist (z -30) nearer the camera than the elbow (z -10) by 20 x 0.5.
  const ScaleCue& c = e.scale_cues[link::left_forearm];
  EXPECT_EQ(c.joint, index(Joint::left_wrist));
  EXPECT_EQ(c.reference, index(Joint::left_elbow));
  EXPECT_FLOAT_EQ(c.depth_px, 10.0f);
  EXPECT_FLOAT_EQ(c.sigma_px, 12.0f);
  EXPECT_LT(e.scale_cues[link::right_forearm].depth_px, 0);  // the right wrist is farther
  ImageEvidence upper;
  depth_cues(joint_bases(standing()), m, BodyKind::upper, upper);
  EXPECT_EQ(upper.scale_cue_count, link_count(BodyKind::upper));
}

TEST(KeypointJointFit, RecoversOffsetsAndDepthScaleFromNoisyFrames) {
  KeypointJointModel truth_model;
  truth_model.offset = {};
  truth_model.offset[index(Joint::head)] = {0.05f, 0.25f};
  truth_model.offset[index(Joint::left_hip)] = {-0.1f, -0.08f};
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0, 2), turn(0, 0.6f), depth(0, 30);
  KeypointJointFit fit;
  for (int f = 0; f < 400; ++f) {
    PoseLandmarks l = standing();
    const float a = turn(rng);
    for (auto& p : l.points) {
      const Eigen::Vector2f d = p.image - Eigen::Vector2f(320, 250);
      p.image =
          Eigen::Vector2f(320, 250) + Eigen::Vector2f(std::cos(a) * d.x() - std::sin(a) * d.y(),
                                                      std::sin(a) * d.x() + std::cos(a) * d.y());
      p.z = depth(rng);
    }
    const JointBases b = joint_bases(l);
    Joints2 truth = joints_from_bases(b, truth_model);
    for (auto& p : truth) p += Eigen::Vector2f(noise(rng), noise(rng));
    std::array<float, kJointCount> z;  // the truth 0.4 x the network's depth, toward the camera
    for (int j = 0; j < kJointCount; ++j)
      z[static_cast<std::size_t>(j)] = -0.4f * b.z[static_cast<std::size_t>(j)];
    fit.add(b, truth, &z);
  }
  const KeypointJointModel m = fit.solve(KeypointJointModel{}, (1U << kJointCount) - 1);
  EXPECT_NEAR(m.offset[index(Joint::head)].a, 0.05f, 0.01f);
  EXPECT_NEAR(m.offset[index(Joint::head)].b, 0.25f, 0.01f);
  EXPECT_NEAR(m.offset[index(Joint::left_hip)].a, -0.1f, 0.02f);
  EXPECT_NEAR(m.offset[index(Joint::left_hip)].b, -0.08f, 0.01f);
  EXPECT_NEAR(m.offset[index(Joint::neck)].b, 0.0f, 0.01f);
  EXPECT_NEAR(m.depth.scale, 0.4f, 1e-3f);
  EXPECT_NEAR(m.depth.sigma_px, 0.0f, 1e-2f);
  EXPECT_LT(fit.rms_px(m), 3.0);  // the noise (2 px a coordinate)
  EXPECT_GT(fit.rms_without_offsets_px(), fit.rms_px(m));
  EXPECT_EQ(fit.frames(), 400);
  // By default only the joints BlazePose has no point for: the hip keeps the start's offset.
  KeypointJointModel start;
  start.offset = {};
  const KeypointJointModel d = fit.solve(start);
  EXPECT_NEAR(d.offset[index(Joint::head)].b, 0.25f, 0.01f);
  EXPECT_EQ(d.offset[index(Joint::left_hip)].a, 0.0f);
}

}  // namespace
}  // namespace mocap::keypoints
