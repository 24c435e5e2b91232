// Tests of the pose sources: the calibration T-pose, the clip and the two in sequence, and a
// rendered frame of a real clip.
#include "mocap/sim/pose_source.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "mocap/core/bvh.h"
#include "mocap/core/link_lengths.h"
#include "mocap/core/scene.h"
#include "mocap/core/skeleton_map.h"
#include "mocap/sim/simulated_camera.h"
#include "sim_poses.h"

namespace mocap::sim {
namespace {

std::vector<Joints3> fixture_truth() {
  std::ifstream in(MOCAP_FIXTURES_DIR "/cmu_05_02_excerpt.bvh", std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  auto clip = parse_bvh(text.str());
  EXPECT_TRUE(clip.ok());
  auto map = map_skeleton(*clip, BodyKind::full);
  EXPECT_TRUE(map.ok());
  SceneOptions so;
  so.body = BodyKind::full;
  so.noise_px = 0;
  auto scene = make_scene(model_positions(*clip, *map), clip->frame_time, so);
  EXPECT_TRUE(scene.ok());
  return scene->truth;
}

TEST(PoseSource, TposeKeepsTheLinkLengthsWithArmsLevelAndOutToTheSides) {
  const Joints3 reference = fixture_truth().front();
  const Joints3 t = make_tpose(reference);
  const LinkLengths want = lengths_of(reference, BodyKind::full),
                    got = lengths_of(t, BodyKind::full);
  for (int l = 0; l < kMaxLinks; ++l) EXPECT_NEAR(got.px[l], want.px[l], 1e-3) << link_name(l);
  for (Joint j : {Joint::left_elbow, Joint::left_wrist, Joint::right_elbow, Joint::right_wrist})
    EXPECT_FLOAT_EQ(t[index(j)].y(), t[index(Joint::neck)].y());
  EXPECT_GT(t[index(Joint::left_wrist)].x(), t[index(Joint::left_elbow)].x());
  EXPECT_LT(t[index(Joint::right_wrist)].x(), t[index(Joint::right_elbow)].x());
  // Feet on the reference's floor.
  EXPECT_NEAR(
      std::min(t[index(Joint::left_ankle)].y(), t[index(Joint::right_ankle)].y()),
      std::min(reference[index(Joint::left_ankle)].y(), reference[index(Joint::right_ankle)].y()),
      1e-3);
}

TEST(PoseSource, CalibrationHoldsTheTposeThenBlendsIntoTheClip) {
  const ClipPoses clip(fixture_truth(), 30);
  const CalibrationThenClip box(clip, 1.0, 0.5);
  EXPECT_NEAR(box.duration_s(), clip.duration_s() + 1.5, 1e-9);
  EXPECT_EQ(box.pose_at(0.0)[index(Joint::left_wrist)], box.tpose()[index(Joint::left_wrist)]);
  EXPECT_EQ(box.pose_at(0.99)[index(Joint::head)], box.tpose()[index(Joint::head)]);
  EXPECT_EQ(box.pose_at(1.5)[index(Joint::head)], clip.pose_at(0)[index(Joint::head)]);
  EXPECT_EQ(box.pose_at(2.5)[index(Joint::left_wrist)],
            clip.pose_at(1.0)[index(Joint::left_wrist)]);
  const Eigen::Vector3f half =
      0.5f * (box.tpose()[index(Joint::left_wrist)] + clip.pose_at(0)[index(Joint::left_wrist)]);
  EXPECT_LT((box.pose_at(1.25)[index(Joint::left_wrist)] - half).norm(), 1e-3);
}

TEST(PoseSource, ClipInterpolatesBetweenFramesAndHoldsTheLast) {
  Joints3 a, b;
  a.fill(Eigen::Vector3f::Zero());
  b.fill(Eigen::Vector3f(10, -20, 30));
  const ClipPoses clip({a, b}, 10);
  EXPECT_DOUBLE_EQ(clip.duration_s(), 0.1);
  EXPECT_LT((clip.pose_at(0.05)[0] - Eigen::Vector3f(5, -10, 15)).norm(), 1e-5);
  EXPECT_EQ(clip.pose_at(3.0)[0], b[0]);
}

TEST(PoseSource, UpperBodyScenesHaveNoLegs) {
  Joints3 p = test::tpose();
  EXPECT_TRUE(has_legs(p));
  for (int j = index(Joint::left_hip); j < kJointCount; ++j) p[j].setZero();
  EXPECT_FALSE(has_legs(p));
  p[index(Joint::left_knee)] = Eigen::Vector3f(NAN, 0, 0);
  EXPECT_FALSE(has_legs(p));
}

TEST(PoseSource, ARealClipIsFilmedWithTheDancerInView) {
  const ClipPoses clip(fixture_truth(), 30);
  auto camera = SimulatedCamera::create(CameraOptions{}, clip);
  ASSERT_TRUE(camera.ok()) << camera.error();
  cv::Mat f = camera->allocate_frame();
  FrameTruth t = camera->allocate_truth();
  int frames = 0;
  while (!camera->finished()) {
    ASSERT_TRUE(camera->capture(f, t).ok());
    ++frames;
    // The head and both hands show skin, the dress and belt are there.
    int counts[kPartLabelCount] = {};
    for (int r = 0; r < t.labels.rows; ++r)
      for (int c = 0; c < t.labels.cols; ++c) ++counts[t.labels.at<std::uint8_t>(r, c)];
    EXPECT_GT(counts[static_cast<int>(PartLabel::skin_head)], 300) << frames;
    EXPECT_GT(counts[static_cast<int>(PartLabel::costume)], 5000) << frames;
    EXPECT_GT(counts[static_cast<int>(PartLabel::belt)], 100) << frames;
    EXPECT_TRUE(t.visible[index(Joint::head)]) << frames;
    for (int j = 0; j < kJointCount; ++j) {
      EXPECT_GE(t.joints2[j].x(), 0);
      EXPECT_LT(t.joints2[j].x(), 640);
      EXPECT_GE(t.joints2[j].y(), 0);
      EXPECT_LT(t.joints2[j].y(), 480);
    }
  }
  EXPECT_EQ(frames, static_cast<int>(std::floor(clip.duration_s() * 30 + 1e-9)) + 1);
}

}  // namespace
}  // namespace mocap::sim
