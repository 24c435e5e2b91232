// The anatomical priors: each term's pose it must forbid and the poses it must allow.
#include "mocap/core/anatomical_prior.h"

#include <numbers>

#include <gtest/gtest.h>

#include "standing_pose.h"

namespace mocap {
namespace {

using Eigen::AngleAxisf;
using Eigen::Vector3f;

float term(const Joints3& pose, AnatomyTerm t, BodyKind body = BodyKind::full) {
  return anatomy_terms(pose, body, test::kTestHeightPx)[static_cast<std::size_t>(t)];
}

float deg(float d) { return d * std::numbers::pi_v<float> / 180; }

TEST(AnatomicalPrior, StandingAndTPoseCostNothing) {
  for (const Joints3& pose : {test::standing_person(), test::t_pose()})
    for (float c : anatomy_terms(pose, BodyKind::full, test::kTestHeightPx)) EXPECT_EQ(c, 0.0f);
}

TEST(AnatomicalPrior, KneeBentForwardIsForbiddenBackwardAllowed) {
  const Joints3 base = test::standing_person();
  const Joints3 forward = test::with(base, Joint::left_ankle, Joint::left_knee, {0, -50, 84});
  const Joints3 backward = test::with(base, Joint::left_ankle, Joint::left_knee, {0, -50, -84});
  EXPECT_GT(term(forward, AnatomyTerm::knee_forward), 5.0f);
  EXPECT_EQ(term(backward, AnatomyTerm::knee_forward), 0.0f);
  // A thigh raised in front (hip flexed 90 deg) carries the knee's frame: the shank hanging down
  // is a bent knee, the shank straight ahead is a straight one, the shank pointing up is wrong.
  Joints3 raised = test::with(base, Joint::left_knee, Joint::left_hip, {0, 0, 98});
  EXPECT_EQ(term(test::with(raised, Joint::left_ankle, Joint::left_knee, {0, -98, 0}),
                 AnatomyTerm::knee_forward),
            0.0f);
  EXPECT_EQ(term(test::with(raised, Joint::left_ankle, Joint::left_knee, {0, 0, 98}),
                 AnatomyTerm::knee_forward),
            0.0f);
  EXPECT_GT(term(test::with(raised, Joint::left_ankle, Joint::left_knee, {0, 90, 30}),
                 AnatomyTerm::knee_forward),
            5.0f);
}

TEST(AnatomicalPrior, ElbowBentBackwardIsForbiddenForwardAndInwardAllowed) {
  const Joints3 base = test::standing_person();
  const auto wrist = [&](const Vector3f& d) {
    return term(test::with(base, Joint::left_wrist, Joint::left_elbow, d),
                AnatomyTerm::elbow_backward);
  };
  EXPECT_GT(wrist({0, 0, -58}), 3.0f);   // forearm straight back: the elbow bent the wrong way
  EXPECT_EQ(wrist({0, 0, 58}), 0.0f);    // forward: a plain flexion
  EXPECT_EQ(wrist({-50, 0, 29}), 0.0f);  // across the belly: flexion with internal rotation
  EXPECT_EQ(wrist({40, 0, 42}), 0.0f);   // outward: external rotation
}

TEST(AnatomicalPrior, HeadBehindTheBackIsForbidden) {
  const Joints3 base = test::standing_person();
  EXPECT_GT(term(test::with(base, Joint::head, Joint::neck, {0, -25, -68}), AnatomyTerm::head_tilt),
            10.0f);
  // 30 deg of nodding is inside the normal cervical range.
  EXPECT_EQ(term(test::with(base, Joint::head, Joint::neck,
                            {0, 73 * std::cos(deg(30)), 73 * std::sin(deg(30))}),
                 AnatomyTerm::head_tilt),
            0.0f);
}

TEST(AnatomicalPrior, TrunkLeaningFarBackIsCostlyForwardIsFree) {
  const Joints3 base = test::standing_person();
  // A rotation about +x takes up (0, 1, 0) to (0, cos, sin): a negative angle tips the head
  // toward -z, behind a person who faces +z.
  const Joints3 back = test::rotated(base, AngleAxisf(deg(-70), Vector3f::UnitX()));
  const Joints3 bow = test::rotated(base, AngleAxisf(deg(70), Vector3f::UnitX()));
  EXPECT_GT(term(back, AnatomyTerm::trunk_lean_back), 2.0f);
  EXPECT_EQ(term(bow, AnatomyTerm::trunk_lean_back), 0.0f);
  EXPECT_EQ(term(test::rotated(base, AngleAxisf(deg(-20), Vector3f::UnitX())),
                 AnatomyTerm::trunk_lean_back),
            0.0f);
}

TEST(AnatomicalPrior, ForearmThroughTheTorsoIsForbidden) {
  const Joints3 base = test::standing_person();
  // Elbow at the side, forearm pointing into the trunk's centre line.
  const Joints3 through = test::with(base, Joint::left_wrist, Joint::left_elbow, {-58, 0, 0});
  EXPECT_GT(term(through, AnatomyTerm::collision), 5.0f);
  // The same forearm in front of the belly does not touch the trunk.
  const Joints3 in_front = test::with(base, Joint::left_wrist, Joint::left_elbow, {-45, 0, 36});
  EXPECT_EQ(term(in_front, AnatomyTerm::collision), 0.0f);
  // Without a scale there are no capsules.
  EXPECT_EQ(anatomy_terms(through, BodyKind::full,
                          0.0f)[static_cast<std::size_t>(AnatomyTerm::collision)],
            0.0f);
}

TEST(AnatomicalPrior, ShanksThroughEachOtherAreForbidden) {
  Joints3 crossed = test::standing_person();
  crossed = test::with(crossed, Joint::left_ankle, Joint::left_knee, {-78, -60, 0});
  crossed = test::with(crossed, Joint::right_ankle, Joint::right_knee, {78, -60, 0});
  EXPECT_GT(term(crossed, AnatomyTerm::collision), 5.0f);
  EXPECT_EQ(term(crossed, AnatomyTerm::collision, BodyKind::upper), 0.0f);
}

TEST(AnatomicalPrior, FacingAwayFromTheCameraIsCostly) {
  const Joints3 base = test::standing_person();
  EXPECT_GT(term(test::rotated(base, AngleAxisf(deg(180), Vector3f::UnitY())), AnatomyTerm::facing),
            3.0f);
  EXPECT_EQ(term(test::rotated(base, AngleAxisf(deg(60), Vector3f::UnitY())), AnatomyTerm::facing),
            0.0f);
}

TEST(AnatomicalPrior, CostIsTheWeightedSum) {
  const Joints3 pose =
      test::with(test::standing_person(), Joint::left_wrist, Joint::left_elbow, {0, 0, -58});
  FrameGeometry g;
  g.height_px = test::kTestHeightPx;
  AnatomyOptions options;
  options.body = BodyKind::full;
  options.weight = 2.0f;
  options.term_weight[static_cast<std::size_t>(AnatomyTerm::elbow_backward)] = 0.5f;
  const float elbow = term(pose, AnatomyTerm::elbow_backward);
  ASSERT_GT(elbow, 0.0f);
  float others = 0;
  for (int t = 0; t < kAnatomyTermCount; ++t)
    if (t != static_cast<int>(AnatomyTerm::elbow_backward))
      others += anatomy_terms(pose, BodyKind::full, g.height_px)[static_cast<std::size_t>(t)];
  EXPECT_NEAR(AnatomicalPrior(options).cost(pose, g), 2.0f * (0.5f * elbow + others), 1e-4f);
}

TEST(AnatomicalPrior, FactoredTablesGiveExactlyTheDirectCost) {
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    FrameGeometry g;
    g.neck_px = {0, -100};  // the standing pose's neck
    g.height_px = test::kTestHeightPx;
    // Deep offsets, so that many sign combinations break some normal range.
    const Joints3 base = test::standing_person();
    for (int l = 0; l < link_count(body); ++l) {
      const Vector3f d = base[index(kLinks[l].child)] - base[index(kLinks[l].parent)];
      g.d2[l] = 0.6f * d.head<2>();
      g.dz[l] = g.dz_seen[l] = 0.8f * d.norm();
    }
    AnatomyOptions options;
    options.body = body;
    options.weight = 1.5f;
    options.term_weight[static_cast<std::size_t>(AnatomyTerm::collision)] = 0.7f;
    const AnatomicalPrior prior(options);
    float largest = 0;
    for (int pass = 0; pass < 2; ++pass)
      for (unsigned m = 0; m < 1U << link_count(body); m += body == BodyKind::full ? 29 : 1) {
        const Joints3 pose = pose_from_mask(g, static_cast<FlipMask>(m), body);
        const float direct = prior.direct(pose, g.height_px);
        ASSERT_EQ(prior.cost(pose, g), direct) << m;
        largest = std::max(largest, direct);
      }
    EXPECT_GT(largest, 1.0f);  // the frame exercises the costs
    // By mask, as the decoder scores candidates: the same, bit for bit.
    ASSERT_TRUE(prior.by_mask());
    prior.prepare(g);
    for (unsigned m = 0; m < 1U << link_count(body); m += body == BodyKind::full ? 29 : 1)
      ASSERT_EQ(prior.mask_cost(static_cast<FlipMask>(m)),
                prior.direct(pose_from_mask(g, static_cast<FlipMask>(m), body), g.height_px))
          << m;
  }
}

}  // namespace
}  // namespace mocap
