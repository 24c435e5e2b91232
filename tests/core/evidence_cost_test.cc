// Occlusion and scale cues as costs: what they report is scored on candidate poses, and a cue
// can correct a sign that smoothness alone gets wrong.
#include "mocap/core/evidence_cost.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "mocap/core/flip_decoder.h"
#include "synthetic_motion.h"

namespace mocap {
namespace {

Eigen::Vector2f image_of(const Joints3& p, Joint j) { return {p[index(j)].x(), -p[index(j)].y()}; }

TEST(OcclusionCost, PrefersThePoseThatPutsTheFrontPartInFront) {
  Joints3 behind = test::standing_pose();
  Joints3 in_front = behind;
  behind[index(Joint::left_wrist)].z() = -40;  // forearm behind the torso
  in_front[index(Joint::left_wrist)].z() = 50;
  ImageEvidence e;
  e.add({static_cast<std::int8_t>(link::torso), static_cast<std::int8_t>(link::left_forearm),
         image_of(behind, Joint::left_wrist), 0.9f});
  const float right = occlusion_cost(behind, e, BodyKind::upper, 4.0f);
  const float wrong = occlusion_cost(in_front, e, BodyKind::upper, 4.0f);
  EXPECT_LT(right, wrong);
  EXPECT_NEAR(wrong - right, std::log(0.9f / 0.1f), 0.05f);  // the cue's log-odds
  // A cue of confidence 0.5 says nothing.
  e.cues[0].confidence = 0.5f;
  EXPECT_FLOAT_EQ(occlusion_cost(behind, e, BodyKind::upper, 4.0f),
                  occlusion_cost(in_front, e, BodyKind::upper, 4.0f));
  // Cues on links the body does not have are ignored.
  ImageEvidence legs;
  legs.add({static_cast<std::int8_t>(link::left_thigh),
            static_cast<std::int8_t>(link::left_forearm), image_of(behind, Joint::left_wrist),
            0.9f});
  EXPECT_EQ(occlusion_cost(behind, legs, BodyKind::upper, 4.0f), 0.0f);
}

TEST(OcclusionCost, TorsoDepthIsItsFrontPlane) {
  Joints3 p = test::standing_pose();
  // Shoulders at z = -5, waist at -10: at the waist's image point the plane is at -10, at the
  // left shoulder's at -5.
  EXPECT_NEAR(link_depth_at(p, link::torso, image_of(p, Joint::waist)), -10.0f, 1e-3f);
  EXPECT_NEAR(link_depth_at(p, link::torso, image_of(p, Joint::left_shoulder)), -5.0f, 1e-3f);
  // A limb: z along its segment at the nearest point.
  const Eigen::Vector2f mid =
      0.5f * (image_of(p, Joint::left_elbow) + image_of(p, Joint::left_wrist));
  EXPECT_NEAR(link_depth_at(p, link::left_forearm, mid), 20.0f, 1e-3f);
}

ScaleCue wrist_cue(float depth_px, float sigma_px) {
  return {static_cast<std::int8_t>(index(Joint::left_wrist)),
          static_cast<std::int8_t>(index(Joint::waist)), depth_px, sigma_px};
}

// The left arm and the torso by hand: clavicle 5, upper arm 15, forearm 20, torso 10 px out of
// the plane. With the arm's children nearer the camera and the waist behind the neck, the
// wrist is 5 + 15 + 20 + 10 = 50 px nearer than the waist.
FrameGeometry left_arm_geometry() {
  FrameGeometry g;
  g.d2.fill(Eigen::Vector2f::Zero());  // no 2D lengths: no noise through the offsets
  const std::pair<int, float> offsets[] = {{link::left_clavicle, 5},
                                           {link::left_upper_arm, 15},
                                           {link::left_forearm, 20},
                                           {link::torso, 10}};
  for (const auto& [l, dz] : offsets) {
    g.dz[static_cast<std::size_t>(l)] = g.dz_seen[static_cast<std::size_t>(l)] = dz;
    g.two_state_mask = static_cast<std::uint16_t>(g.two_state_mask | 1U << l);
  }
  return g;
}
constexpr FlipMask kArmForward = 1U << link::left_clavicle | 1U << link::left_upper_arm |
                                 1U << link::left_forearm;  // torso bit clear: waist behind

float floor_cost(float likelihood) {
  return std::log1p(kScaleOutlier) - std::log(likelihood + kScaleOutlier);
}

TEST(ScaleCost, ScoresEachMaskByTheDepthItGivesThePart) {
  const FrameGeometry g = left_arm_geometry();
  ImageEvidence e;
  e.add(wrist_cue(50, 10));
  ScaleCueCost cost;
  cost.prepare(g, e, BodyKind::upper);
  ASSERT_EQ(cost.cues(), 1);
  // Where the mask agrees the cue costs nothing; links off the path do not matter.
  EXPECT_NEAR(cost.cost(kArmForward), 0.0f, 1e-6f);
  EXPECT_EQ(cost.cost(kArmForward | 1U << link::head | 1U << link::right_forearm),
            cost.cost(kArmForward));
  // The forearm turned back puts the wrist 40 px (4 sigma) off: the outlier floor bounds what a
  // part that looks the wrong size can cost.
  const float wrong = cost.cost(kArmForward ^ 1U << link::left_forearm);
  EXPECT_NEAR(wrong, floor_cost(std::exp(-8.0f)), 1e-4f);
  EXPECT_LT(wrong, std::log1p(1 / kScaleOutlier) + 1e-4f);
  // The torso leaning the other way moves the waist, not the wrist: 20 px off, 2 sigma.
  EXPECT_NEAR(cost.cost(kArmForward | 1U << link::torso), floor_cost(std::exp(-2.0f)), 1e-4f);
  // A measurement 1 sigma off costs about 1/2 nat.
  ImageEvidence off;
  off.add(wrist_cue(60, 10));
  cost.prepare(g, off, BodyKind::upper);
  EXPECT_NEAR(cost.cost(kArmForward), floor_cost(std::exp(-0.5f)), 1e-4f);
}

TEST(ScaleCost, TheTwoDNoiseWidensAPreciseCue) {
  // The forearm seen 30 px long with a 20 px offset: a 2D length off by s moves its offset by
  // 30 / 20 s, so the predicted wrist depth is uncertain however precise the cue is.
  FrameGeometry g = left_arm_geometry();
  g.d2[link::left_forearm] = {30.0f, 0.0f};
  ImageEvidence e;
  e.add(wrist_cue(53, 0.1f));  // 3 px from what the mask gives
  ScaleCueCost cost;
  cost.prepare(g, e, BodyKind::upper);  // no 2D noise: 30 sigma off, the outlier floor
  EXPECT_NEAR(cost.cost(kArmForward), floor_cost(0.0f), 1e-4f);
  const float s = std::sqrt(2.0f);  // a length's std. dev. at 1 px of joint noise
  cost.prepare(g, e, BodyKind::upper, s);
  const float variance = 0.01f + (30 * s) * (30 * s) / (20 * 20 + 30 * s);
  EXPECT_NEAR(cost.cost(kArmForward), floor_cost(std::exp(-9.0f / (2 * variance))), 1e-4f);
  EXPECT_LT(cost.cost(kArmForward), 0.5f * floor_cost(0.0f));
  // A link in the plane (dz 0) adds at most its resolution, 30 s, not an infinite variance. The
  // wrist is then 30 px nearer than the waist, and the cue again 3 px from it.
  g.dz_seen[link::left_forearm] = 0;
  g.dz[link::left_forearm] = 0;
  g.two_state_mask = static_cast<std::uint16_t>(g.two_state_mask & ~(1U << link::left_forearm));
  ImageEvidence nearer;
  nearer.add(wrist_cue(33, 0.1f));
  cost.prepare(g, nearer, BodyKind::upper, s);
  const float in_plane = 0.01f + 30 * s;
  EXPECT_NEAR(cost.cost(kArmForward), floor_cost(std::exp(-9.0f / (2 * in_plane))), 1e-4f);
}

TEST(ScaleCost, AOneStateLinkCountsWithEitherSign) {
  // The forearm in the plane for the search: its 20 px may go either way, whatever its bit.
  FrameGeometry g = left_arm_geometry();
  g.two_state_mask = static_cast<std::uint16_t>(g.two_state_mask & ~(1U << link::left_forearm));
  g.dz[link::left_forearm] = 0;
  ImageEvidence e;
  e.add(wrist_cue(50, 10));
  ScaleCueCost cost;
  cost.prepare(g, e, BodyKind::upper);
  EXPECT_EQ(cost.cost(kArmForward), cost.cost(kArmForward ^ 1U << link::left_forearm));
  EXPECT_NEAR(cost.cost(kArmForward), floor_cost(0.5f * (1 + std::exp(-8.0f))), 1e-4f);
}

TEST(ScaleCost, CuesOnJointsTheBodyLacksOrNotFiniteAreIgnored) {
  ImageEvidence e;
  e.add(ScaleCue{static_cast<std::int8_t>(index(Joint::left_ankle)),
                 static_cast<std::int8_t>(index(Joint::waist)), 30.0f, 10.0f});
  ScaleCueCost cost;
  cost.prepare(left_arm_geometry(), e, BodyKind::upper);
  EXPECT_EQ(cost.cues(), 0);
  EXPECT_EQ(cost.cost(kArmForward), 0.0f);
  cost.prepare(left_arm_geometry(), e, BodyKind::full);
  EXPECT_EQ(cost.cues(), 1);
  // So are cues a broken tracker could give.
  ImageEvidence broken;
  broken.add(wrist_cue(std::numeric_limits<float>::quiet_NaN(), 10));
  broken.add(wrist_cue(30, std::numeric_limits<float>::infinity()));
  cost.prepare(left_arm_geometry(), broken, BodyKind::upper);
  EXPECT_EQ(cost.cues(), 0);
}

TEST(ScaleCost, EvidenceHoldsAtMostItsCapacity) {
  ImageEvidence e;
  EXPECT_TRUE(e.empty());
  for (int i = 0; i < kMaxScaleCues; ++i) EXPECT_TRUE(e.add(wrist_cue(0, 10)));
  EXPECT_FALSE(e.add(wrist_cue(0, 10)));
  EXPECT_EQ(e.scale_cue_count, kMaxScaleCues);
  EXPECT_FALSE(e.empty());
  e.clear();
  EXPECT_TRUE(e.empty());
}

std::vector<PoseEstimate> decode(const DecoderConfig& config, const std::vector<Joints3>& truth,
                                 const std::vector<ImageEvidence>& cues) {
  FlipDecoder decoder(config);
  decoder.set_initial_pose(truth.front());
  std::vector<PoseEstimate> out;
  PoseEstimate e;
  for (std::size_t k = 0; k < truth.size(); ++k)
    if (decoder.push(test::project(truth[k]), &cues[k], e)) out.push_back(e);
  while (decoder.flush(e)) out.push_back(e);
  return out;
}

// The forearm crosses the plane between frames 5 and 6; soon after, the wrist is behind the
// torso. The first-order cost bounces it back into its mirror image (flip_decoder_test); a cue
// in the frames where "the torso is in front of the forearm at the wrist" turns it round.
// The swing below with the first-order cost, which bounces the forearm off the plane.
DecoderConfig bouncing_config() {
  DecoderConfig config;
  config.cost = CostKind::depth_change;
  config.lag = 5;
  config.noise_px = 0;
  return config;
}

int wrong_after_crossing(const std::vector<PoseEstimate>& out) {
  int wrong = 0;
  for (std::size_t k = 6; k < out.size(); ++k)
    wrong += (out[k].mask >> link::left_forearm & 1U) != 0;  // true sign: away (0)
  return wrong;
}

// The same path from the exhaustive decoder, with the same cues.
void expect_exhaustive_agrees(const DecoderConfig& config, const std::vector<Joints3>& truth,
                              const std::vector<ImageEvidence>& cues) {
  DecoderConfig exhaustive = config;
  exhaustive.decoder = DecoderKind::exhaustive;
  const auto a = decode(config, truth, cues);
  const auto b = decode(exhaustive, truth, cues);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].mask, b[k].mask) << "frame " << k;
}

TEST(OcclusionCost, ACueFlipsTheSignSmoothnessAloneGetsWrong) {
  const auto truth = test::forearm_swing(12, 24, 12);
  DecoderConfig config = bouncing_config();
  std::vector<ImageEvidence> none(truth.size());
  std::vector<ImageEvidence> cues(truth.size());
  int cued = 0;
  for (std::size_t k = 6; k < truth.size(); ++k) {
    // Only where it is true: the wrist clearly behind the torso's plane.
    const Eigen::Vector2f at = image_of(truth[k], Joint::left_wrist);
    if (link_depth_at(truth[k], link::torso, at) <
        link_depth_at(truth[k], link::left_forearm, at) + 4)
      continue;
    cues[k].add({static_cast<std::int8_t>(link::torso),
                 static_cast<std::int8_t>(link::left_forearm), at, 0.9f});
    ++cued;
  }
  ASSERT_GE(cued, 2);
  for (bool continuous : {false, true}) {
    config.continuous_depth = continuous;
    EXPECT_EQ(wrong_after_crossing(decode(config, truth, none)), 6);
    EXPECT_EQ(wrong_after_crossing(decode(config, truth, cues)), 0);
  }
  expect_exhaustive_agrees(config, truth, cues);
}

// The same swing with no occlusion at all: the wrist's depth against the waist, measured from
// its size in every frame with 10 px of error, turns the bouncing forearm round too, in both
// decoders alike.
TEST(ScaleCost, ScaleCuesFollowALinkThroughThePlaneWhereSmoothnessBounces) {
  const auto truth = test::forearm_swing(12, 24, 12);
  const DecoderConfig config = bouncing_config();
  std::vector<ImageEvidence> none(truth.size()), cues(truth.size());
  const float noise[] = {6, -9, 3, 10, -4, -7, 8, -2, 5, -10, 1, 7};
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const float dz = truth[k][index(Joint::left_wrist)].z() - truth[k][index(Joint::waist)].z();
    cues[k].add(wrist_cue(dz + noise[k % 12], 10));
  }
  EXPECT_EQ(wrong_after_crossing(decode(config, truth, none)), 6);
  EXPECT_EQ(wrong_after_crossing(decode(config, truth, cues)), 0);
  expect_exhaustive_agrees(config, truth, cues);
}

}  // namespace
}  // namespace mocap
