// Depth offsets from link lengths, the image-plane rule, and masks <-> poses.
#include "mocap/core/frame_geometry.h"

#include <gtest/gtest.h>

#include "mocap/core/link_lengths.h"
#include "synthetic_motion.h"

namespace mocap {
namespace {

TEST(FrameGeometry, DepthOffsetIsWhatTheLengthLeavesOverTheProjection) {
  const Joints3 pose = test::standing_pose();
  GeometryOptions o;
  o.body = BodyKind::full;
  o.noise_px = 0;
  const FrameGeometry g = make_geometry(test::project(pose), lengths_of(pose, BodyKind::full), o);
  for (int l = 0; l < kMaxLinks; ++l) {
    const float true_dz =
        std::abs(pose[index(kLinks[l].child)].z() - pose[index(kLinks[l].parent)].z());
    if (g.two_state_mask >> l & 1U) {
      EXPECT_NEAR(g.dz[l], true_dz, 1e-2f) << link_name(l);
    } else {
      EXPECT_EQ(g.dz[l], 0.0f);
      EXPECT_LT(true_dz, 0.1f * lengths_of(pose, BodyKind::full).px[l] + 1e-3f) << link_name(l);
    }
  }
}

TEST(FrameGeometry, ProjectionLongerThanTheLinkLiesInThePlane) {
  const Joints3 pose = test::standing_pose();
  LinkLengths short_links = lengths_of(pose, BodyKind::full);
  for (float& l : short_links.px) l *= 0.5f;
  const FrameGeometry g = make_geometry(test::project(pose), short_links, GeometryOptions{});
  EXPECT_EQ(g.two_state_mask, 0);
  for (int l = 0; l < 8; ++l) EXPECT_EQ(g.dz[l], 0.0f);
}

TEST(FrameGeometry, NoiseRaisesThePlaneThreshold) {
  const Joints3 pose = test::standing_pose();
  GeometryOptions quiet, noisy;
  quiet.noise_px = 0;
  noisy.noise_px = 20;  // sqrt(2 L 20) exceeds every depth offset of this pose
  const Joints2 px = test::project(pose);
  EXPECT_NE(make_geometry(px, lengths_of(pose, BodyKind::full), quiet).two_state_mask, 0);
  EXPECT_EQ(make_geometry(px, lengths_of(pose, BodyKind::full), noisy).two_state_mask, 0);
}

TEST(FrameGeometry, ThePlaneIsHalfWhatTheNoiseAloneWouldMakeIt) {
  // A forearm 11.5 px out of the plane (57 px long) at 4 px noise: sqrt(2 L sigma) = 21.4 px, so
  // it is two-state at both bodies' default share (0.5: 10.7 px), one-state at share 0.6
  // (12.8 px) and at share 1.
  Joints3 pose = test::standing_pose();
  pose[index(Joint::left_wrist)] =
      pose[index(Joint::left_elbow)] + Eigen::Vector3f(0, -56.0f, 11.5f);
  const Joints2 px = test::project(pose);
  const LinkLengths lengths = lengths_of(pose, BodyKind::full);
  const auto two_state = [&](const GeometryOptions& o) {
    return (make_geometry(px, lengths, o).two_state_mask >> link::left_forearm & 1U) != 0;
  };
  for (const BodyKind body : {BodyKind::upper, BodyKind::full}) {
    GeometryOptions o;
    o.body = body;
    o.noise_px = 4;
    EXPECT_TRUE(two_state(o));
    o.set_resolution_share(0.6f);
    EXPECT_FALSE(two_state(o));
    o.set_resolution_share(1.0f);
    EXPECT_FALSE(two_state(o));
  }
}

TEST(FrameGeometry, MaskOfThePoseRebuildsThePose) {
  const Joints3 pose = test::standing_pose();
  GeometryOptions o;
  o.body = BodyKind::full;
  o.noise_px = 0;
  o.plane_fraction = 0;
  const FrameGeometry g = make_geometry(test::project(pose), lengths_of(pose, BodyKind::full), o);
  const Joints3 rebuilt = pose_from_mask(g, mask_from_pose(pose, BodyKind::full), BodyKind::full);
  for (int j = 0; j < kJointCount; ++j)
    EXPECT_LT((rebuilt[j] - pose[j]).norm(), 0.05f) << joint_name(static_cast<Joint>(j));
}

TEST(FrameGeometry, FlippingOneBitMirrorsOnlyThatLinksSubtree) {
  const Joints3 pose = test::standing_pose();
  GeometryOptions o;
  o.body = BodyKind::full;
  o.noise_px = 0;
  const FrameGeometry g = make_geometry(test::project(pose), lengths_of(pose, BodyKind::full), o);
  const FlipMask m = mask_from_pose(pose, BodyKind::full);
  const Joints3 a = pose_from_mask(g, m, BodyKind::full);
  const Joints3 b =
      pose_from_mask(g, static_cast<FlipMask>(m ^ (1U << link::left_upper_arm)), BodyKind::full);
  for (Joint j : {Joint::head, Joint::right_wrist, Joint::left_ankle, Joint::left_shoulder})
    EXPECT_EQ(a[index(j)], b[index(j)]);
  EXPECT_NEAR(b[index(Joint::left_elbow)].z() - a[index(Joint::left_elbow)].z(),
              -2 * signed_dz(g, m, link::left_upper_arm), 1e-3f);
}

}  // namespace
}  // namespace mocap
