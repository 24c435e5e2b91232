// Tests of the dancer renderer: what lands where, occlusion, shading, and the solids' geometry.
#include "mocap/sim/dancer_renderer.h"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "sim_poses.h"
#include "solids.h"

namespace mocap::sim {
namespace {

PartLabel label_at(const DancerRenderer& r, const Eigen::Vector2f& uv) {
  return static_cast<PartLabel>(r.labels().at<std::uint8_t>(static_cast<int>(std::lround(uv.y())),
                                                            static_cast<int>(std::lround(uv.x()))));
}
Eigen::Vector2f uv(const Joints3& p, Joint j) { return test::image_of(p[index(j)]); }

TEST(DancerRenderer, TposeShowsSkinAtHeadAndHandsCostumeAtTorsoAndBeltAtWaist) {
  DancerRenderer r(640, 480, Appearance{}, true);
  const Joints3 p = test::tpose();
  r.render(p, test::kHeightPx);
  // Face: between the neck and the top of the head.
  EXPECT_EQ(label_at(r, 0.4f * uv(p, Joint::neck) + 0.6f * uv(p, Joint::head)),
            PartLabel::skin_head);
  // Hands a little beyond the wrists, forearms between elbow and wrist.
  EXPECT_EQ(label_at(r, uv(p, Joint::left_wrist) + Eigen::Vector2f(16, 0)),
            PartLabel::skin_hand_left);
  EXPECT_EQ(label_at(r, uv(p, Joint::right_wrist) - Eigen::Vector2f(16, 0)),
            PartLabel::skin_hand_right);
  EXPECT_EQ(label_at(r, 0.5f * (uv(p, Joint::left_elbow) + uv(p, Joint::left_wrist))),
            PartLabel::skin_forearm_left);
  EXPECT_EQ(label_at(r, 0.5f * (uv(p, Joint::right_elbow) + uv(p, Joint::right_wrist))),
            PartLabel::skin_forearm_right);
  // Dress over the chest and upper arms, belt at the waist, bare feet below the ankles.
  EXPECT_EQ(label_at(r, 0.5f * (uv(p, Joint::neck) + uv(p, Joint::waist))), PartLabel::costume);
  EXPECT_EQ(label_at(r, 0.5f * (uv(p, Joint::left_shoulder) + uv(p, Joint::left_elbow))),
            PartLabel::costume);
  EXPECT_EQ(label_at(r, uv(p, Joint::waist)), PartLabel::belt);
  EXPECT_EQ(label_at(r, uv(p, Joint::left_ankle) + Eigen::Vector2f(0, 8)),
            PartLabel::skin_foot_left);
  EXPECT_EQ(label_at(r, uv(p, Joint::left_knee)), PartLabel::costume);
  EXPECT_EQ(label_at(r, {5, 5}), PartLabel::background);
  for (int j = 0; j < kJointCount; ++j)
    EXPECT_TRUE(r.visible()[j]) << joint_name(static_cast<Joint>(j));
}

// The left forearm laid across the chest, in front of (dz > 0) or behind (dz < 0) the torso.
Joints3 forearm_across_chest(float dz) {
  Joints3 p = test::tpose();
  const Eigen::Vector3f chest = 0.7f * p[index(Joint::neck)] + 0.3f * p[index(Joint::waist)];
  p[index(Joint::left_elbow)] = chest + Eigen::Vector3f(40, -10, dz);
  p[index(Joint::left_wrist)] = chest + Eigen::Vector3f(-40, -10, dz);
  return p;
}

TEST(DancerRenderer, ForearmInFrontOfTheTorsoIsSeenAndBehindItIsHidden) {
  DancerRenderer r(640, 480, Appearance{}, false);
  const Joints3 front = forearm_across_chest(70);
  const Eigen::Vector2f mid = 0.5f * (uv(front, Joint::left_elbow) + uv(front, Joint::left_wrist));
  r.render(front, test::kHeightPx);
  EXPECT_EQ(label_at(r, mid), PartLabel::skin_forearm_left);
  EXPECT_TRUE(r.visible()[index(Joint::left_wrist)]);
  r.render(forearm_across_chest(-70), test::kHeightPx);
  EXPECT_EQ(label_at(r, mid), PartLabel::costume);
  EXPECT_FALSE(r.visible()[index(Joint::left_wrist)]);
  EXPECT_TRUE(r.visible()[index(Joint::right_wrist)]);
}

TEST(DancerRenderer, AnUpperBodyPoseIsDrawnWithoutLegs) {
  DancerRenderer r(640, 480, Appearance{}, true);
  Joints3 p = test::tpose();
  const Eigen::Vector2f knee = uv(p, Joint::left_knee);
  for (int j = index(Joint::left_hip); j < kJointCount; ++j) p[j].setZero();
  r.render(p, test::kHeightPx);
  EXPECT_EQ(label_at(r, knee), PartLabel::background);
  EXPECT_EQ(label_at(r, uv(p, Joint::waist)), PartLabel::belt);
  EXPECT_FALSE(r.visible()[index(Joint::left_knee)]);
  EXPECT_TRUE(r.visible()[index(Joint::left_wrist)]);
}

TEST(DancerRenderer, ANewPoseLeavesNothingOfTheOldOne) {
  DancerRenderer moved(640, 480, Appearance{}, true), fresh(640, 480, Appearance{}, true);
  Joints3 p = test::tpose();
  moved.render(p, test::kHeightPx);
  for (auto& j : p) j.x() += 60;
  moved.render(p, test::kHeightPx);
  fresh.render(p, test::kHeightPx);
  EXPECT_EQ(cv::norm(moved.image(), fresh.image(), cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(moved.labels(), fresh.labels(), cv::NORM_INF), 0);
}

TEST(DancerRenderer, SolidsAreShadedNotFlat) {
  DancerRenderer r(640, 480, Appearance{}, false);
  r.render(test::tpose(), test::kHeightPx);
  const cv::Mat costume = r.labels() == static_cast<int>(PartLabel::costume);
  cv::Mat grey;
  cv::Scalar mean, stddev;
  cv::meanStdDev(r.image(), mean, stddev, costume);
  EXPECT_GT(stddev[2], 12.0);  // red channel of the magenta dress
  cv::meanStdDev(r.image(), mean, stddev, r.labels() == static_cast<int>(PartLabel::skin_head));
  EXPECT_GT(stddev[2], 8.0);
}

TEST(DancerRenderer, BackgroundIsTexturedUnlessToldOtherwise) {
  Appearance flat;
  flat.textured_background = false;
  DancerRenderer textured(640, 480, Appearance{}, false), plain(640, 480, flat, false);
  cv::Scalar mean, stddev;
  cv::meanStdDev(textured.background()(cv::Rect(0, 0, 640, 300)), mean, stddev);
  EXPECT_GT(stddev[0], 2.0);
  cv::meanStdDev(textured.background()(cv::Rect(0, 360, 640, 120)), mean, stddev);
  EXPECT_GT(stddev[0], 4.0);  // wood
  cv::meanStdDev(plain.background()(cv::Rect(0, 0, 640, 300)), mean, stddev);
  EXPECT_EQ(stddev[0], 0.0);
}

// The front surface of a round cone is the upper envelope of its spheres: max over s of
// z(s) + sqrt(r(s)^2 - d(s)^2). The analytic intersection must agree with that, any orientation.
TEST(Solids, RoundConeDepthIsTheEnvelopeOfItsSpheres) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-40, 40), radius(3, 20);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a(coord(rng), coord(rng), coord(rng));
    Eigen::Vector3d b(coord(rng), coord(rng), coord(rng));
    if (trial % 10 == 0) b = a + Eigen::Vector3d(0.5, 0, 50);  // nearly along the view
    const double ra = radius(rng), rb = radius(rng);
    const detail::Solid s = detail::round_cone(BodyPart::thigh_left, a, b, ra, rb);
    for (int k = 0; k < 40; ++k) {
      const double x = coord(rng) * 1.4, y = coord(rng) * 1.4;
      double envelope = -1e300, outside = 1e300;  // outside: how far the ray passes the solid
      for (int i = 0; i <= 4000; ++i) {
        const double t = i / 4000.0;
        const Eigen::Vector3d c = a + t * (b - a);
        const double r = ra + t * (rb - ra);
        const double d2 = (x - c.x()) * (x - c.x()) + (y - c.y()) * (y - c.y());
        outside = std::min(outside, std::sqrt(d2) - r);
        if (d2 <= r * r) envelope = std::max(envelope, c.z() + std::sqrt(r * r - d2));
      }
      detail::Hit hit{};
      const bool hits = detail::intersect(s, x, y, hit);
      if (envelope < -1e299) {
        // Only a ray grazing the surface may hit where the sampled envelope has nothing.
        if (hits) {
          EXPECT_LT(outside, 0.05) << "trial " << trial;
        }
        continue;
      }
      ASSERT_TRUE(hits) << "trial " << trial << " x " << x << " y " << y;
      EXPECT_NEAR(hit.z, envelope, 0.05) << "trial " << trial;
      EXPECT_NEAR(hit.normal.norm(), 1.0, 1e-9);
    }
  }
}

TEST(Solids, EllipsoidDepthAndNormalMatchTheSurface) {
  const Eigen::Matrix3d axes =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d semi(30, 12, 20), c(5, -7, 3);
  const detail::Solid s = detail::ellipsoid(BodyPart::head, c, axes, semi);
  int hits = 0;
  for (double x = -40; x <= 40; x += 2.5)
    for (double y = -40; y <= 40; y += 2.5) {
      detail::Hit hit{};
      if (!detail::intersect(s, x, y, hit)) continue;
      ++hits;
      const Eigen::Vector3d p(x, y, hit.z);
      const Eigen::Vector3d q = semi.cwiseInverse().asDiagonal() * axes.transpose() * (p - c);
      EXPECT_NEAR(q.norm(), 1.0, 1e-9);
      EXPECT_GE(hit.normal.z(), -1e-9);  // the front surface faces the camera
    }
  EXPECT_GT(hits, 100);
}

}  // namespace
}  // namespace mocap::sim
