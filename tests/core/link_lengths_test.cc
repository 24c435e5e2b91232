// Online link lengths: robust to outliers, paired, bounded, or fixed from a known pose.
#include "mocap/core/link_lengths.h"

#include <gtest/gtest.h>

#include "synthetic_motion.h"

namespace mocap {
namespace {

float true_length(const Joints3& p, int l) {
  return (p[index(kLinks[l].child)] - p[index(kLinks[l].parent)]).norm();
}

TEST(LinkLengthEstimator, LongestProjectionOfASwingIsTheLength) {
  // The forearm passes through the image plane at theta = 90: its full length is seen there.
  LinkLengthEstimator e(BodyKind::upper);
  for (const Joints3& p : test::forearm_swing(21, 30, 6)) e.observe(test::project(p));
  EXPECT_NEAR(e.lengths().px[link::left_forearm], 58.0f, 0.5f);
}

TEST(LinkLengthEstimator, AFewOutlierFramesDoNotInflateALength) {
  LinkLengthEstimator e(BodyKind::upper);
  const auto swing = test::forearm_swing(21, 30, 6);
  for (const Joints3& p : swing) e.observe(test::project(p));
  Joints2 bad = test::project(swing[10]);
  bad[index(Joint::left_wrist)] += Eigen::Vector2f(0, 300);  // a mistracked wrist
  for (int i = 0; i < LinkLengthEstimator::kTopK - 1; ++i) e.observe(bad);
  EXPECT_NEAR(e.lengths().px[link::left_forearm], 58.0f, 0.5f);
}

TEST(LinkLengthEstimator, LeftAndRightShareTheLongerLength) {
  LinkLengthEstimator e(BodyKind::upper);
  for (const Joints3& p : test::forearm_swing(21, 30, 6)) e.observe(test::project(p));
  EXPECT_EQ(e.lengths().px[link::left_forearm], e.lengths().px[link::right_forearm]);
  EXPECT_EQ(e.lengths().px[link::left_upper_arm], e.lengths().px[link::right_upper_arm]);
}

TEST(LinkLengthEstimator, KnownPoseFixesTheLengths) {
  const Joints3 pose = test::standing_pose();
  LinkLengthEstimator e(BodyKind::full);
  e.set_known(pose);
  Joints2 other = test::project(pose);
  other[index(Joint::left_wrist)] += Eigen::Vector2f(40, 0);
  e.observe(other);
  for (int l = 0; l < kMaxLinks; ++l) EXPECT_FLOAT_EQ(e.lengths().px[l], true_length(pose, l));
}

TEST(LinkLengthEstimator, KnownLengthsAreTakenAsGiven) {
  LinkLengths given = lengths_of(test::standing_pose(), BodyKind::full);
  given.px[link::left_forearm] = 71.0f;
  LinkLengthEstimator e(BodyKind::full);
  e.set_known(given);
  Joints2 longer = test::project(test::standing_pose());
  longer[index(Joint::left_wrist)] += Eigen::Vector2f(0, 90);
  e.observe(longer);
  EXPECT_TRUE(e.known());
  for (int l = 0; l < kMaxLinks; ++l) EXPECT_FLOAT_EQ(e.lengths().px[l], given.px[l]);
}

TEST(LinkLengths, LeftAndRightAveragedGiveEachPairTheirMean) {
  LinkLengths lengths = lengths_of(test::standing_pose(), BodyKind::full);
  lengths.px[link::left_thigh] = 100.0f;
  lengths.px[link::right_thigh] = 110.0f;
  const float head = lengths.px[link::head];
  average_left_right(lengths, BodyKind::full);
  EXPECT_FLOAT_EQ(lengths.px[link::left_thigh], 105.0f);
  EXPECT_FLOAT_EQ(lengths.px[link::right_thigh], 105.0f);
  EXPECT_FLOAT_EQ(lengths.px[link::head], head);  // not a pair
}

TEST(LinkLengthEstimator, AnthropometryBoundsAnImplausibleLink) {
  // A forearm tracked at three times its usual share of the body is held to the bound.
  LinkLengthEstimator e(BodyKind::upper);
  Joints2 px = test::project(test::standing_pose());
  px[index(Joint::left_wrist)] = px[index(Joint::left_elbow)] + Eigen::Vector2f(0, 200);
  for (int i = 0; i < LinkLengthEstimator::kTopK; ++i) e.observe(px);
  EXPECT_LT(e.lengths().px[link::left_forearm], 150.0f);
}

}  // namespace
}  // namespace mocap
