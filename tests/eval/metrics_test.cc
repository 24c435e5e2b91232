// Tests of the reconstruction metrics on hand-made poses with known answers.
#include "mocap/eval/metrics.h"

#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace mocap::eval {
namespace {

constexpr double kMm = 4.25;  // mm per px

Eigen::Vector3f& at(Joints3& p, Joint j) { return p[index(j)]; }

// An upper-body pose in camera pixels, neck at `neck`, given as neck-relative offsets of each
// link's child from its parent.
struct Offsets {
  Eigen::Vector3f head, ls, le, lw, rs, re, rw, waist;
};

Joints3 build(const Offsets& o, const Eigen::Vector3f& neck) {
  Joints3 p{};
  for (auto& x : p) x = Eigen::Vector3f::Zero();
  at(p, Joint::neck) = neck;
  at(p, Joint::head) = neck + o.head;
  at(p, Joint::left_shoulder) = neck + o.ls;
  at(p, Joint::left_elbow) = at(p, Joint::left_shoulder) + o.le;
  at(p, Joint::left_wrist) = at(p, Joint::left_elbow) + o.lw;
  at(p, Joint::right_shoulder) = neck + o.rs;
  at(p, Joint::right_elbow) = at(p, Joint::right_shoulder) + o.re;
  at(p, Joint::right_wrist) = at(p, Joint::right_elbow) + o.rw;
  at(p, Joint::waist) = neck + o.waist;
  return p;
}

// Links 0 (head), 2 (left upper arm), 6 (right forearm) and 7 (torso) are near the image plane:
// |dz| below a tenth of their length. Links 1, 3, 4 and 5 are counted.
Offsets mixed_offsets() {
  return {{0, 40, 0},    {40, 0, 20},   {0, -60, 3}, {0, -50, 30},
          {-40, 0, -20}, {0, -60, -10}, {0, -50, 4}, {0, -100, 0}};
}

// A pose in the plane z = x / 2 through the neck: mirroring its depths is a rotation of it.
// Links 0 and 7 lie in the image plane; the arm links are all counted.
Offsets planar_offsets() {
  return {{0, 40, 0},    {40, 0, 20},     {20, -60, 10},   {30, -40, 15},
          {-40, 0, -20}, {-20, -60, -10}, {-30, -40, -15}, {0, -100, 0}};
}

// The estimate's convention: neck at (u, -v, 0), depths relative to it.
Joints3 as_estimate(const Joints3& truth) {
  Joints3 e = truth;
  const Eigen::Vector3f shift(0, 0, -truth[index(Joint::neck)].z());
  for (auto& x : e) x += shift;
  return e;
}

Joints3 depth_mirrored(const Joints3& pose) {
  Joints3 e = pose;
  const float neck_z = pose[index(Joint::neck)].z();
  for (auto& x : e) x.z() = 2 * neck_z - x.z();
  return e;
}

const Eigen::Vector3f kNeck(320, -200, 37);

TEST(Metrics, PerfectEstimateHasNoErrorAndFullFlipAccuracy) {
  MetricsAccumulator acc(BodyKind::upper, kMm);
  for (int f = 0; f < 4; ++f) {
    const auto t = static_cast<float>(f);
    const Joints3 truth = build(mixed_offsets(), kNeck + Eigen::Vector3f(5 * t, 0, 2 * t));
    acc.add(truth, as_estimate(truth));
  }
  const MetricsSummary s = acc.summary();
  EXPECT_EQ(s.frames, 4);
  EXPECT_DOUBLE_EQ(s.flip_accuracy, 1.0);
  EXPECT_EQ(s.flip_link_frames, 4 * 4);
  EXPECT_NEAR(s.mpjpe_mm, 0, 1e-9);
  EXPECT_NEAR(s.pa_mpjpe_mm, 0, 1e-3);
  EXPECT_NEAR(s.mpjve_mm, 0, 1e-9);
}

TEST(Metrics, LinksNearTheImagePlaneAreNotCounted) {
  MetricsAccumulator acc(BodyKind::upper, kMm);
  const Joints3 truth = build(mixed_offsets(), kNeck);
  // The left upper arm (3 px of depth in 60) gets the wrong sign, the forearm stays right.
  Joints3 estimate = as_estimate(truth);
  at(estimate, Joint::left_elbow).z() -= 6;
  acc.add(truth, estimate);
  acc.add(truth, estimate);
  const MetricsSummary s = acc.summary();
  EXPECT_DOUBLE_EQ(s.flip_accuracy, 1.0);
  EXPECT_EQ(s.flip_link_frames, 2 * 4);
  for (const int l : {link::head, link::left_upper_arm, link::right_forearm, link::torso}) {
    EXPECT_EQ(s.per_link[l].count, 0) << l;
    EXPECT_TRUE(std::isnan(s.per_link[l].accuracy)) << l;
  }
  for (const int l :
       {link::left_clavicle, link::left_forearm, link::right_clavicle, link::right_upper_arm}) {
    EXPECT_EQ(s.per_link[l].count, 2) << l;
    EXPECT_DOUBLE_EQ(s.per_link[l].accuracy, 1.0) << l;
  }
  // One joint of eight (the neck excluded) is 6 px off.
  EXPECT_NEAR(s.mpjpe_mm, 6.0 / 8 * kMm, 1e-4);
}

TEST(Metrics, SignTimelineMarksEachLinkRightWrongOrUncounted) {
  const Joints3 truth = build(mixed_offsets(), kNeck);
  Joints3 estimate = as_estimate(truth);
  EXPECT_EQ(sign_timeline_entry(truth, estimate, BodyKind::upper), ".+.+--..");
  // The left forearm (30 px toward the camera) and the right upper arm (10 px away) mirrored.
  at(estimate, Joint::left_wrist).z() -= 60;
  at(estimate, Joint::right_elbow).z() += 20;
  at(estimate, Joint::right_wrist).z() += 20;
  EXPECT_EQ(sign_timeline_entry(truth, estimate, BodyKind::upper), ".+.X-x..");
  EXPECT_EQ(sign_outcome(truth, estimate, link::left_forearm), SignOutcome::wrong);
  EXPECT_EQ(sign_outcome(truth, estimate, link::head), SignOutcome::not_counted);
  MetricsAccumulator acc(BodyKind::upper, kMm);
  acc.add(truth, estimate);
  EXPECT_DOUBLE_EQ(acc.summary().flip_accuracy, 0.5);
}

TEST(Metrics, MirroredDepthsOfAPlanarPoseAreAllFlipsButARotationAway) {
  MetricsAccumulator acc(BodyKind::upper, kMm);
  const Joints3 truth = build(planar_offsets(), kNeck);
  acc.add(truth, as_estimate(depth_mirrored(truth)));
  const MetricsSummary s = acc.summary();
  EXPECT_DOUBLE_EQ(s.flip_accuracy, 0.0);
  EXPECT_EQ(s.flip_link_frames, 6);
  EXPECT_EQ(s.per_link[link::head].count, 0);
  EXPECT_EQ(s.per_link[link::torso].count, 0);
  // Each joint is off by twice its depth from the neck: 0 (head), 40, 60, 90, 40, 60, 90, 0
  // (waist), over eight joints.
  EXPECT_NEAR(s.mpjpe_mm, 380.0 / 8 * kMm, 1e-3);
  // Mirroring a plane that contains the vertical is rotating it about the vertical.
  EXPECT_NEAR(s.pa_mpjpe_mm, 0, 1e-3);
}

TEST(Metrics, MirroredDepthsOfAPoseInDepthCannotBeAlignedAway) {
  MetricsAccumulator acc(BodyKind::upper, kMm);
  const Joints3 truth = build(mixed_offsets(), kNeck);
  acc.add(truth, as_estimate(depth_mirrored(truth)));
  const MetricsSummary s = acc.summary();
  EXPECT_DOUBLE_EQ(s.flip_accuracy, 0.0);
  EXPECT_GT(s.pa_mpjpe_mm, 1.0);
  EXPECT_LT(s.pa_mpjpe_mm, s.mpjpe_mm);
}

TEST(Metrics, ProcrustesAlignmentRemovesRotationTranslationAndScale) {
  MetricsAccumulator acc(BodyKind::upper, kMm);
  const Joints3 truth = build(mixed_offsets(), kNeck);
  const Eigen::Matrix3f r = Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized()).matrix();
  Joints3 estimate = truth;
  for (auto& x : estimate) x = 1.5f * (r * x) + Eigen::Vector3f(-40, 7, 100);
  acc.add(truth, estimate);
  const MetricsSummary s = acc.summary();
  EXPECT_NEAR(s.pa_mpjpe_mm, 0, 1e-2);
  EXPECT_GT(s.mpjpe_mm, 10);
}

TEST(Metrics, VelocityErrorIsTheMeanNeckRelativeDisplacementError) {
  MetricsAccumulator acc(BodyKind::upper, kMm);
  const Joints3 truth = build(mixed_offsets(), kNeck);
  for (int f = 0; f < 3; ++f) {
    // The estimate's left wrist drifts 8 px a frame toward the camera; the whole estimate also
    // slides, which neck alignment ignores.
    Joints3 estimate = as_estimate(truth);
    at(estimate, Joint::left_wrist).z() += 8.0f * static_cast<float>(f);
    for (auto& x : estimate) x += Eigen::Vector3f(3.0f * static_cast<float>(f), -1, 0);
    acc.add(truth, estimate);
  }
  const MetricsSummary s = acc.summary();
  // Two frame pairs, eight joints each, one of them 8 px/frame off: 1 px/frame.
  EXPECT_NEAR(s.mpjve_mm, 1.0 * kMm, 1e-4);
  // Wrist errors 0, 8 and 16 px over 24 joint-frames: 1 px.
  EXPECT_NEAR(s.mpjpe_mm, 1.0 * kMm, 1e-4);
}

TEST(Metrics, NoVelocityAcrossABreakInTheSequence) {
  MetricsAccumulator acc(BodyKind::upper, kMm);
  const Joints3 truth = build(mixed_offsets(), kNeck);
  Joints3 jumped = as_estimate(truth);
  at(jumped, Joint::head).x() += 50;
  acc.add(truth, as_estimate(truth));
  acc.break_sequence();
  acc.add(truth, jumped);
  EXPECT_TRUE(std::isnan(acc.summary().mpjve_mm));
  acc.add(truth, jumped);
  EXPECT_NEAR(acc.summary().mpjve_mm, 0, 1e-9);
}

TEST(Metrics, EmptySummaryHasNoValues) {
  const MetricsSummary s = MetricsAccumulator(BodyKind::full, kMm).summary();
  EXPECT_EQ(s.frames, 0);
  EXPECT_EQ(s.flip_link_frames, 0);
  EXPECT_TRUE(std::isnan(s.flip_accuracy));
  EXPECT_TRUE(std::isnan(s.mpjpe_mm));
  EXPECT_TRUE(std::isnan(s.pa_mpjpe_mm));
  EXPECT_TRUE(std::isnan(s.mpjve_mm));
}

TEST(Metrics, FullBodyCountsLegLinksAndAllFifteenJoints) {
  Joints3 truth = build(mixed_offsets(), kNeck);
  const Eigen::Vector3f waist = at(truth, Joint::waist);
  at(truth, Joint::left_hip) = waist + Eigen::Vector3f(15, -5, 0);
  at(truth, Joint::right_hip) = waist + Eigen::Vector3f(-15, -5, 0);
  at(truth, Joint::left_knee) = at(truth, Joint::left_hip) + Eigen::Vector3f(0, -70, 30);
  at(truth, Joint::right_knee) = at(truth, Joint::right_hip) + Eigen::Vector3f(0, -80, 0);
  at(truth, Joint::left_ankle) = at(truth, Joint::left_knee) + Eigen::Vector3f(0, -70, -30);
  at(truth, Joint::right_ankle) = at(truth, Joint::right_knee) + Eigen::Vector3f(0, -80, 0);
  Joints3 estimate = as_estimate(truth);
  at(estimate, Joint::left_ankle).x() += 14;  // one of fourteen non-neck joints, 14 px off
  MetricsAccumulator acc(BodyKind::full, kMm);
  acc.add(truth, estimate);
  const MetricsSummary s = acc.summary();
  EXPECT_EQ(s.per_link[link::left_thigh].count, 1);
  EXPECT_EQ(s.per_link[link::left_shank].count, 1);
  EXPECT_EQ(s.per_link[link::right_thigh].count, 0);
  EXPECT_EQ(s.flip_link_frames, 6);
  EXPECT_NEAR(s.mpjpe_mm, 1.0 * kMm, 1e-4);
}

TEST(Metrics, JsonNamesLinksByTheirJointsAndWritesMissingValuesAsNull) {
  MetricsAccumulator acc(BodyKind::upper, kMm);
  const Joints3 truth = build(mixed_offsets(), kNeck);
  acc.add(truth, as_estimate(truth));
  const nlohmann::json j = to_json(acc.summary(), BodyKind::upper);
  EXPECT_EQ(j.at("body"), "upper");
  EXPECT_EQ(j.at("frames"), 1);
  EXPECT_EQ(j.at("flip_link_frames"), 4);
  EXPECT_DOUBLE_EQ(j.at("flip_accuracy").get<double>(), 1.0);
  EXPECT_EQ(j.at("mpjve_unit"), "mm/frame");
  EXPECT_TRUE(j.at("mpjve_mm").is_null());  // one frame: no velocity
  ASSERT_EQ(j.at("links").size(), 8U);
  EXPECT_EQ(j.at("links").at("neck-left_shoulder").at("count"), 1);
  EXPECT_DOUBLE_EQ(j.at("links").at("neck-left_shoulder").at("accuracy").get<double>(), 1.0);
  EXPECT_EQ(j.at("links").at("neck-head").at("count"), 0);
  EXPECT_TRUE(j.at("links").at("neck-head").at("accuracy").is_null());
  EXPECT_TRUE(j.at("links").contains("left_elbow-left_wrist"));
  EXPECT_FALSE(j.at("links").contains("waist-left_hip"));
  EXPECT_NE(j.dump().find("null"), std::string::npos);
}

}  // namespace
}  // namespace mocap::eval
