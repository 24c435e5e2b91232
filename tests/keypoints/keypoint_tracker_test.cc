// The pose network as the box's tracker, on a real photograph (tests/fixtures/basketball1.png:
// two people, the one on the left whole) and on frames without anyone.
#include "mocap/core/keypoints/keypoint_tracker.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "keypoint_models.h"
#include "mocap/eval/alloc_counter.h"

namespace mocap::keypoints {
namespace {

cv::Mat photo() {
  cv::Mat m = cv::imread(std::string(MOCAP_FIXTURES_DIR) + "/basketball1.png", cv::IMREAD_COLOR);
  EXPECT_FALSE(m.empty());
  return m;
}

tracking::ImageView view_of(const cv::Mat& m) {
  return tracking::packed_view(tracking::PixelFormat::bgr, m.data, m.cols, m.rows,
                               static_cast<int>(m.step));
}

std::unique_ptr<KeypointTracker> make_tracker(KeypointTrackerConfig c = {}) {
  auto t = KeypointTracker::create(c, test::shipped_graph("pose_detection.tflite"),
                                   test::shipped_graph("pose_landmark_lite.tflite"));
  EXPECT_TRUE(t.ok()) << (t.ok() ? "" : t.error());
  return t.ok() ? std::move(*t) : nullptr;
}

// The left player's joints, read off the photograph by eye (px; his left is the image's right).
struct Checked {
  Joint joint;
  float x, y;
};
constexpr Checked kHandChecked[] = {
    {Joint::left_shoulder, 116, 160}, {Joint::right_shoulder, 52, 157},
    {Joint::left_elbow, 138, 212},    {Joint::right_elbow, 82, 201},
    {Joint::left_wrist, 145, 165},    {Joint::right_wrist, 128, 160},
    {Joint::left_hip, 107, 284},      {Joint::right_hip, 70, 286},
    {Joint::left_knee, 117, 367},     {Joint::right_knee, 70, 368},
    {Joint::left_ankle, 118, 436},    {Joint::right_ankle, 66, 437},
};
// About a tenth of his torso (hips to shoulders, 125 px): what a careful eye can tell on a
// blurred 640 x 480 photograph of a shirt.
constexpr float kTolerancePx = 14.0f;

TEST(KeypointTracker, FindsThePlayerOnAPhotographWhereAnEyeDoes) {
  const cv::Mat m = photo();
  auto t = make_tracker();
  ASSERT_TRUE(t);
  tracking::TrackedFrame out;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(t->track(view_of(m), out).ok());  // the region settles
  EXPECT_TRUE(out.all_parts_found);
  for (const Checked& c : kHandChecked) {
    const Eigen::Vector2f p = out.joints.joints[index(c.joint)];
    EXPECT_LT((p - Eigen::Vector2f(c.x, c.y)).norm(), kTolerancePx)
        << joint_name(c.joint) << " at " << p.transpose() << ", by eye " << c.x << " " << c.y;
    EXPECT_GT(out.joints.confidence[index(c.joint)], 0.5f) << joint_name(c.joint);
  }
  // The head is above the neck, the neck between the shoulders, the waist between the hips.
  const auto at = [&](Joint j) { return out.joints.joints[index(j)]; };
  EXPECT_LT(at(Joint::head).y(), at(Joint::neck).y() - 20);
  EXPECT_NEAR(at(Joint::neck).x(),
              0.5f * (at(Joint::left_shoulder).x() + at(Joint::right_shoulder).x()), 10);
  EXPECT_NEAR(at(Joint::waist).x(), 0.5f * (at(Joint::left_hip).x() + at(Joint::right_hip).x()),
              10);
  EXPECT_EQ(t->stats().detector_runs, 1);  // the first frame only; then the region follows
}

TEST(KeypointTracker, GivesTheSameJointsForTheSameFrames) {
  const cv::Mat m = photo();
  auto a = make_tracker(), b = make_tracker();
  tracking::TrackedFrame fa, fb;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(a->track(view_of(m), fa).ok());
    ASSERT_TRUE(b->track(view_of(m), fb).ok());
    for (std::size_t j = 0; j < kJointCount; ++j) {
      EXPECT_EQ(fa.joints.joints[j], fb.joints.joints[j]) << i << " " << j;
      EXPECT_EQ(fa.joints.confidence[j], fb.joints.confidence[j]);
    }
    ASSERT_EQ(fa.evidence.scale_cue_count, fb.evidence.scale_cue_count);
    for (int c = 0; c < fa.evidence.scale_cue_count; ++c)
      EXPECT_EQ(fa.evidence.scale_cues[static_cast<std::size_t>(c)].depth_px,
                fb.evidence.scale_cues[static_cast<std::size_t>(c)].depth_px);
  }
}

TEST(KeypointTracker, AnEmptyHallLosesTheDancerAndLooksForHerEveryThirdFrame) {
  const cv::Mat wall(480, 640, CV_8UC3, cv::Scalar(180, 190, 200));
  const cv::Mat m = photo();
  auto t = make_tracker();
  tracking::TrackedFrame out;
  ASSERT_TRUE(t->track(view_of(m), out).ok());
  const Joints2 seen = out.joints.joints;
  for (int i = 0; i < 7; ++i) {
    ASSERT_TRUE(t->track(view_of(wall), out).ok());
    EXPECT_FALSE(out.all_parts_found);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      EXPECT_EQ(out.joints.flags[j], tracking::JointFlag::lost);
      EXPECT_EQ(out.joints.confidence[j], 0.0f);
      EXPECT_EQ(out.joints.joints[j], seen[j]);  // the last known place, repeated
    }
    EXPECT_EQ(out.evidence.scale_cue_count, 0);
  }
  EXPECT_EQ(t->stats().lost_frames, 7);
  // The first frame; the frame she was lost (1); then frames 4 and 7.
  EXPECT_EQ(t->stats().detector_runs, 1 + 3);
  ASSERT_TRUE(
      t->track(view_of(m), out).ok());  // frame 8: not looked for (the detector's turn is 10)
  EXPECT_FALSE(out.all_parts_found);
  ASSERT_TRUE(t->track(view_of(m), out).ok());
  ASSERT_TRUE(t->track(view_of(m), out).ok());  // frame 10: found again
  EXPECT_TRUE(out.all_parts_found);
}

// The photograph with a second, larger copy of the player pasted on its right: two people.
cv::Mat two_people() {
  cv::Mat m = photo();
  cv::Mat player = m(cv::Rect(0, 60, 200, 420)).clone(), bigger;
  cv::resize(player, bigger, cv::Size(), 1.1, 1.1);
  const cv::Rect at(420, 480 - bigger.rows, 200, bigger.rows);
  bigger(cv::Rect(0, 0, 200, bigger.rows)).copyTo(m(at));
  return m;
}

TEST(KeypointTracker, AfterALossKeepsTheDancerWhenSomeoneElseIsInView) {
  // The dancer is the left player; while she is lost someone else comes into view on the right.
  // When she is back, the detector sees both, and the tracker takes whoever is nearest where she
  // was last seen, not the one it scores best.
  const cv::Mat alone = photo(), both = two_people();
  const cv::Mat wall(480, 640, CV_8UC3, cv::Scalar(180, 190, 200));
  auto t = make_tracker();
  tracking::TrackedFrame out;
  ASSERT_TRUE(t->track(view_of(alone), out).ok());
  const float x = out.joints.joints[index(Joint::neck)].x();
  ASSERT_LT(x, 200);
  ASSERT_TRUE(t->track(view_of(wall), out).ok());
  for (int i = 0; i < 3; ++i)
    ASSERT_TRUE(t->track(view_of(both), out).ok());  // the detector's turn
  ASSERT_TRUE(out.all_parts_found);
  EXPECT_EQ(t->stats().people_seen_max, 2);
  EXPECT_NEAR(out.joints.joints[index(Joint::neck)].x(), x, 20);
  // A tracker that never saw her takes the detector's best person, the larger one on the right:
  // the choice above was the memory's, not the detector's order.
  auto fresh = make_tracker();
  ASSERT_TRUE(fresh->track(view_of(both), out).ok());
  ASSERT_TRUE(out.all_parts_found);
  EXPECT_GT(out.joints.joints[index(Joint::neck)].x(), 400);
}

TEST(KeypointTracker, EveryOtherFrameLeavesTheFramesBetweenToTheSmoother) {
  const cv::Mat m = photo();
  KeypointTrackerConfig c;
  c.interval = 2;
  auto t = make_tracker(c);
  tracking::TrackedFrame out;
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(t->track(view_of(m), out).ok());
    const bool ran = i % 2 == 0;
    EXPECT_EQ(
        out.joints.flags[3] == tracking::JointFlag::predicted && out.joints.confidence[3] == 0,
        !ran)
        << i;
  }
  EXPECT_EQ(t->stats().network_frames, 3);
}

TEST(KeypointTracker, GivesADepthCuePerLink) {
  const cv::Mat m = photo();
  auto t = make_tracker();
  tracking::TrackedFrame out;
  ASSERT_TRUE(t->track(view_of(m), out).ok());
  ASSERT_EQ(out.evidence.scale_cue_count, kMaxLinks);
  for (int l = 0; l < kMaxLinks; ++l) {
    const ScaleCue& cue = out.evidence.scale_cues[static_cast<std::size_t>(l)];
    EXPECT_EQ(cue.joint, index(kLinks[static_cast<std::size_t>(l)].child));
    EXPECT_EQ(cue.reference, index(kLinks[static_cast<std::size_t>(l)].parent));
    EXPECT_TRUE(std::isfinite(cue.depth_px));
    EXPECT_GT(cue.sigma_px, 0);
  }
  KeypointTrackerConfig none;
  none.depth_cues = false;
  auto u = make_tracker(none);
  ASSERT_TRUE(u->track(view_of(m), out).ok());
  EXPECT_EQ(out.evidence.scale_cue_count, 0);
}

TEST(KeypointTracker, RefusesAFrameOfAnotherSizeAndBadSettings) {
  const cv::Mat small(240, 320, CV_8UC3, cv::Scalar(0, 0, 0));
  auto t = make_tracker();
  tracking::TrackedFrame out;
  auto s = t->track(view_of(small), out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("320x240"), std::string::npos) << s.error();
  KeypointTrackerConfig c;
  c.interval = 0;
  auto bad = KeypointTracker::create(c, test::shipped_graph("pose_detection.tflite"),
                                     test::shipped_graph("pose_landmark_lite.tflite"));
  EXPECT_FALSE(bad.ok());
  auto swapped = KeypointTracker::create({}, test::shipped_graph("pose_landmark_lite.tflite"),
                                         test::shipped_graph("pose_detection.tflite"));
  ASSERT_FALSE(swapped.ok());
  EXPECT_NE(swapped.error().find("not the pose detector"), std::string::npos) << swapped.error();
}

TEST(KeypointTracker, AllocatesNothingPerFrameAfterWarmUpMallocIncluded) {
  const cv::Mat m = photo();
  const cv::Mat wall(480, 640, CV_8UC3, cv::Scalar(180, 190, 200));
  KeypointTrackerConfig c;
  c.threads = 2;  // the engine's thread pool too
  auto t = make_tracker(c);
  tracking::TrackedFrame out;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(t->track(view_of(m), out).ok());
  const std::int64_t before = eval::allocation_count();
  // Tracking, losing (the detector) and finding again.
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(t->track(view_of(m), out).ok());
  ASSERT_TRUE(t->track(view_of(wall), out).ok());
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(t->track(view_of(m), out).ok());
  EXPECT_TRUE(out.all_parts_found);
  EXPECT_EQ(eval::allocation_count() - before, 0)
      << (eval::counts_malloc() ? "operator new and malloc"
                                : "operator new (malloc is the sanitizer's)");
}

}  // namespace
}  // namespace mocap::keypoints
