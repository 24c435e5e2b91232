// Occlusion cues as a cost: the order they report is scored on candidate poses, and a cue can
// correct a sign that smoothness alone gets wrong.
#include "mocap/core/evidence_cost.h"

#include <gtest/gtest.h>

#include <vector>

#include "mocap/core/flip_decoder.h"
#include "synthetic_motion.h"

namespace mocap {
namespace {

Eigen::Vector2f image_of(const Joints3& p, Joint j) {
  return {p[index(j)].x(), -p[index(j)].y()};
}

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
  legs.add({static_cast<std::int8_t>(link::left_thigh), static_cast<std::int8_t>(link::left_forearm),
            image_of(behind, Joint::left_wrist), 0.9f});
  EXPECT_EQ(occlusion_cost(behind, legs, BodyKind::upper, 4.0f), 0.0f);
}

TEST(OcclusionCost, TorsoDepthIsItsFrontPlane) {
  Joints3 p = test::standing_pose();
  // Shoulders at z = -5, waist at -10: at the waist's image point the plane is at -10, at the
  // left shoulder's at -5.
  EXPECT_NEAR(link_depth_at(p, link::torso, image_of(p, Joint::waist)), -10.0f, 1e-3f);
  EXPECT_NEAR(link_depth_at(p, link::torso, image_of(p, Joint::left_shoulder)), -5.0f, 1e-3f);
  // A limb: z along its segment at the nearest point.
  const Eigen::Vector2f mid = 0.5f * (image_of(p, Joint::left_elbow) + image_of(p, Joint::left_wrist));
  EXPECT_NEAR(link_depth_at(p, link::left_forearm, mid), 20.0f, 1e-3f);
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
TEST(OcclusionCost, ACueFlipsTheSignSmoothnessAloneGetsWrong) {
  const auto truth = test::forearm_swing(12, 24, 12);
  DecoderConfig config;
  config.cost = CostKind::depth_change;
  config.lag = 5;
  config.noise_px = 0;
  const auto wrong_after_crossing = [&](const std::vector<PoseEstimate>& out) {
    int wrong = 0;
    for (std::size_t k = 6; k < out.size(); ++k)
      wrong += (out[k].mask >> link::left_forearm & 1U) != 0;  // true sign: away (0)
    return wrong;
  };
  std::vector<ImageEvidence> none(truth.size());
  std::vector<ImageEvidence> cues(truth.size());
  int cued = 0;
  for (std::size_t k = 6; k < truth.size(); ++k) {
    // Only where it is true: the wrist clearly behind the torso's plane.
    const Eigen::Vector2f at = image_of(truth[k], Joint::left_wrist);
    if (link_depth_at(truth[k], link::torso, at) < link_depth_at(truth[k], link::left_forearm, at) + 4)
      continue;
    cues[k].add({static_cast<std::int8_t>(link::torso), static_cast<std::int8_t>(link::left_forearm),
                 at, 0.9f});
    ++cued;
  }
  ASSERT_GE(cued, 2);
  for (bool continuous : {false, true}) {
    config.continuous_depth = continuous;
    EXPECT_EQ(wrong_after_crossing(decode(config, truth, none)), 6);
    EXPECT_EQ(wrong_after_crossing(decode(config, truth, cues)), 0);
  }
  // The same path from the exhaustive decoder, with the cues.
  DecoderConfig exhaustive = config;
  exhaustive.decoder = DecoderKind::exhaustive;
  const auto a = decode(config, truth, cues);
  const auto b = decode(exhaustive, truth, cues);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].mask, b[k].mask) << "frame " << k;
}

}  // namespace
}  // namespace mocap
