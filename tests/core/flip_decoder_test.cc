// FlipDecoder on motions whose answer is known, online against batch, fast against exhaustive.
#include "mocap/core/flip_decoder.h"

#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mocap/core/link_lengths.h"
#include "synthetic_motion.h"

namespace mocap {
namespace {

// Every frame's estimate, the truth's 2D pushed into `decoder`.
std::vector<PoseEstimate> decode_all(FlipDecoder& decoder, const std::vector<Joints3>& truth) {
  std::vector<PoseEstimate> out;
  PoseEstimate e;
  for (const Joints3& pose : truth)
    if (decoder.push(test::project(pose), e)) out.push_back(e);
  while (decoder.flush(e)) out.push_back(e);
  return out;
}

std::vector<PoseEstimate> run(const DecoderConfig& config, const std::vector<Joints3>& truth,
                              bool init = true) {
  FlipDecoder decoder(config);
  if (init) decoder.set_initial_pose(truth.front());
  return decode_all(decoder, truth);
}

DecoderConfig noiseless(CostKind cost, int lag) {
  DecoderConfig c;
  c.cost = cost;
  c.lag = lag;
  c.noise_px = 0;
  c.geometry.noise_px = 0;
  return c;
}

// Frames where the left forearm is out of the plane: its decoded sign against the truth.
int wrong_forearm_signs(const std::vector<PoseEstimate>& out, const std::vector<Joints3>& truth) {
  int wrong = 0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (!(out[k].geometry.two_state_mask >> link::left_forearm & 1U)) continue;
    const bool toward =
        truth[k][index(Joint::left_wrist)].z() > truth[k][index(Joint::left_elbow)].z();
    if (((out[k].mask >> link::left_forearm & 1U) != 0) != toward) ++wrong;
  }
  return wrong;
}

// 24..156 degrees in 12-degree steps: the forearm crosses the image plane between frames 5 (84)
// and 6 (96) and no frame lies in the plane, so the crossing is unambiguous.
std::vector<Joints3> crossing() { return test::forearm_swing(12, 24, 12); }

TEST(FlipDecoder, SecondOrderCostFollowsALinkThroughTheImagePlane) {
  const auto truth = crossing();
  for (CostKind cost : {CostKind::velocity, CostKind::hmm, CostKind::angular}) {
    const auto out = run(noiseless(cost, 5), truth);
    ASSERT_EQ(out.size(), truth.size());
    EXPECT_EQ(wrong_forearm_signs(out, truth), 0) << cost_name(cost);
  }
}

TEST(FlipDecoder, ReacquisitionStillFollowsALinkThroughTheImagePlane) {
  const auto truth = crossing();
  DecoderConfig config = noiseless(CostKind::velocity, 5);
  config.reacquire_nats = 8.0f;
  EXPECT_EQ(wrong_forearm_signs(run(config, truth), truth), 0);
}

// Charges `nats` in every frame where the left forearm points away from the camera: evidence
// (like a learned prior's) that the path's sign is wrong.
class ForearmTowardCamera final : public UnaryCost {
 public:
  explicit ForearmTowardCamera(float nats) : nats_(nats) {}
  float cost(const Joints3& pose, const FrameGeometry&) const override {
    return pose[index(Joint::left_wrist)].z() < pose[index(Joint::left_elbow)].z() ? nats_ : 0.0f;
  }

 private:
  float nats_;
};

// The decoder told `initial` as the first pose, with one pose cost, on the truth's 2D.
std::vector<PoseEstimate> run_from(const DecoderConfig& config, const std::vector<Joints3>& truth,
                                   const Joints3& initial, const UnaryCost& cost) {
  FlipDecoder decoder(config);
  decoder.add_unary_cost(&cost);
  decoder.set_initial_pose(initial);
  return decode_all(decoder, truth);
}

// The forearm stays 40-55 degrees toward the camera (about 35-45 px out of the image plane) for
// 30 frames, but the decoder is told the first pose with it pointing away: its sign is wrong
// from the start, far from the plane, where the gating never lets it change.
int wrong_signs_after_a_wrong_start(float reacquire_nats, float evidence_nats) {
  const auto truth = test::forearm_swing(30, 40, 0.5f);
  Joints3 wrong = truth.front();
  const Eigen::Vector3f elbow = wrong[index(Joint::left_elbow)];
  Eigen::Vector3f& wrist = wrong[index(Joint::left_wrist)];
  wrist.z() = elbow.z() - (wrist.z() - elbow.z());
  DecoderConfig config = noiseless(CostKind::velocity, 5);
  config.reacquire_nats = reacquire_nats;
  const ForearmTowardCamera evidence(evidence_nats);
  const auto out = run_from(config, truth, wrong, evidence);
  EXPECT_EQ(out.size(), truth.size());
  return wrong_forearm_signs(out, truth);
}

TEST(FlipDecoder, StrongEvidenceReacquiresAWrongSignFarFromThePlane) {
  // 3 nats a frame against 8 for the change: within the lag the evidence pays for it, so only
  // the (known, wrong) first frame keeps the wrong sign.
  EXPECT_EQ(wrong_signs_after_a_wrong_start(8.0f, 3.0f), 1);
}

TEST(FlipDecoder, KnownLengthsLeaveTheFirstSignsFree) {
  // The box's calibrated start: lengths known, no sign. The evidence decides the forearm's sign
  // from the first frame on, and the lengths stay as given.
  const auto truth = test::forearm_swing(30, 40, 0.5f);
  const LinkLengths lengths = lengths_of(truth.front(), BodyKind::upper);
  const ForearmTowardCamera evidence(3.0f);
  FlipDecoder decoder(noiseless(CostKind::velocity, 5));
  decoder.add_unary_cost(&evidence);
  decoder.set_known_lengths(lengths);
  const auto out = decode_all(decoder, truth);
  ASSERT_EQ(out.size(), truth.size());
  EXPECT_TRUE(out.front().geometry.two_state_mask >> link::left_forearm & 1U);  // a sign to get
  EXPECT_EQ(wrong_forearm_signs(out, truth), 0);
  for (int l = 0; l < link_count(BodyKind::upper); ++l)
    EXPECT_FLOAT_EQ(decoder.lengths().px[l], lengths.px[l]) << link_name(l);
}

TEST(FlipDecoder, WeakEvidenceDoesNotReacquire) {
  // 0.1 nats a frame: 3 nats over the whole clip, less than the 8 a change costs.
  EXPECT_EQ(wrong_signs_after_a_wrong_start(8.0f, 0.1f), 30);
}

TEST(FlipDecoder, WithoutReacquisitionEvenStrongEvidenceCannotCorrectAFarSign) {
  EXPECT_EQ(wrong_signs_after_a_wrong_start(std::numeric_limits<float>::infinity(), 3.0f), 30);
}

// The forearm starts in the image plane (90 degrees), swings out toward the camera (to 30) and
// back, and enters the plane again at frame 20, where no transition may name it
// (max_flips_per_transition 0, as when many links enter the plane together). A weak prior
// prefers it toward the camera, as it is in frames 1-19.
int wrong_signs_before_a_capped_entry(float reacquire_nats) {
  std::vector<Joints3> truth;
  for (int k = 0; k <= 24; ++k)
    truth.push_back(
        test::forearm_swing(1, 30.0f + 6.0f * static_cast<float>(std::abs(k - 10)), 0)[0]);
  DecoderConfig config = noiseless(CostKind::velocity, 5);
  config.max_flips_per_transition = 0;
  config.reacquire_nats = reacquire_nats;
  const ForearmTowardCamera prior(0.5f);
  auto out = run_from(config, truth, truth.front(), prior);
  EXPECT_EQ(out.size(), truth.size());
  out.resize(20);
  return wrong_forearm_signs(out, truth);
}

TEST(FlipDecoder, ALinkEnteringThePlaneUnnamedKeepsThePathsOfEitherSign) {
  // With re-acquisition its sign before the plane is forgotten there: both signs live on.
  EXPECT_EQ(wrong_signs_before_a_capped_entry(1e6f), 0);
  // Without, it is taken to come from one sign (away): every path toward the camera ends there,
  // and the five frames still within the lag (15-19) are given away from the camera.
  EXPECT_EQ(wrong_signs_before_a_capped_entry(std::numeric_limits<float>::infinity()), 5);
}

TEST(FlipDecoder, FirstOrderCostBouncesOffTheImagePlane) {
  // |a - b|^2 < |a + b|^2: a cost on consecutive poses prefers the mirror image after a crossing.
  const auto truth = crossing();
  const auto out = run(noiseless(CostKind::depth_change, 5), truth);
  EXPECT_EQ(wrong_forearm_signs(out, truth), 6);  // every frame after the crossing
}

TEST(FlipDecoder, KeepsSignWhileLinkIsFarFromImagePlane) {
  // Swinging 30..70 degrees: always toward the camera; no decoder may flip it.
  const auto truth = test::forearm_swing(21, 30, 2);
  for (CostKind cost :
       {CostKind::depth_change, CostKind::velocity, CostKind::angular, CostKind::hmm})
    EXPECT_EQ(wrong_forearm_signs(run(noiseless(cost, 3), truth), truth), 0) << cost_name(cost);
}

TEST(FlipDecoder, OnlineWithEnoughLagEqualsBatch) {
  const auto truth = crossing();
  for (CostKind cost : {CostKind::depth_change, CostKind::velocity, CostKind::hmm}) {
    DecoderConfig batch = noiseless(cost, 0);
    batch.batch = true;
    const auto whole = run(batch, truth);
    const auto online = run(noiseless(cost, 12), truth);
    ASSERT_EQ(whole.size(), online.size());
    for (std::size_t k = 0; k < whole.size(); ++k)
      EXPECT_EQ(whole[k].mask, online[k].mask) << cost_name(cost) << " frame " << k;
  }
}

// The fast decoder with `fast` and the exhaustive one with the same settings choose the same
// signs in every frame.
void expect_same_path(const DecoderConfig& fast, const std::vector<Joints3>& truth,
                      const std::string& what) {
  DecoderConfig exhaustive = fast;
  exhaustive.decoder = DecoderKind::exhaustive;
  const auto a = run(fast, truth, false);
  const auto b = run(exhaustive, truth, false);
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k)
    EXPECT_EQ(a[k].mask, b[k].mask) << what << " frame " << k;
}

TEST(FlipDecoder, FastAndExhaustiveFindTheSamePath) {
  const auto truth = test::forearm_swing(25, 20, 7);
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    for (CostKind cost :
         {CostKind::depth_change, CostKind::velocity, CostKind::angular, CostKind::hmm}) {
      for (float reacquire : {std::numeric_limits<float>::infinity(), 0.5f, 8.0f}) {
        DecoderConfig fast = noiseless(cost, 4);
        fast.body = body;
        fast.reacquire_nats = reacquire;
        expect_same_path(fast, truth,
                         std::string(cost_name(cost)) + " reacquire " + std::to_string(reacquire));
      }
    }
  }
}

TEST(FlipDecoder, FastAndExhaustiveAgreeWhenTransitionsAreCapped) {
  // Few variable links per transition and small layers force the capping paths.
  const auto truth = test::forearm_swing(25, 20, 7);
  for (int flips : {0, 1, 2}) {
    for (int nodes : {64, 1 << 16}) {
      for (float reacquire : {std::numeric_limits<float>::infinity(), 4.0f}) {
        DecoderConfig fast = noiseless(CostKind::velocity, 4);
        fast.body = BodyKind::full;
        fast.max_flips_per_transition = flips;
        fast.max_layer_nodes = nodes;
        fast.reacquire_nats = reacquire;
        expect_same_path(fast, truth,
                         "flips " + std::to_string(flips) + " nodes " + std::to_string(nodes) +
                             " reacquire " + std::to_string(reacquire));
      }
    }
  }
}

TEST(FlipDecoder, KnownInitialPoseFixesTheFirstSigns) {
  const auto truth = test::forearm_swing(5, 40, 1);
  const auto out = run(noiseless(CostKind::depth_change, 2), truth);
  ASSERT_FALSE(out.empty());
  const FlipMask expected = static_cast<FlipMask>(mask_from_pose(truth[0], BodyKind::upper) &
                                                  out[0].geometry.two_state_mask);
  EXPECT_EQ(out[0].mask, expected);
}

TEST(FlipDecoder, FinalizesEachFrameExactlyLagFramesLater) {
  const auto truth = test::forearm_swing(12, 30, 3);
  FlipDecoder decoder(noiseless(CostKind::velocity, 4));
  PoseEstimate e;
  for (int k = 0; k < 12; ++k) {
    const bool ready = decoder.push(test::project(truth[static_cast<std::size_t>(k)]), e);
    EXPECT_EQ(ready, k >= 4);
    if (ready) {
      EXPECT_EQ(e.frame, k - 4);
    }
  }
  int flushed = 0;
  while (decoder.flush(e)) EXPECT_EQ(e.frame, 8 + flushed++);
  EXPECT_EQ(flushed, 4);
}

TEST(FlipDecoder, ConfidenceIsCertainWhereNoFlipIsPossibleAndAProbabilityElsewhere) {
  const auto truth = test::forearm_swing(31, 30, 4);  // crosses the plane at frame 15
  const auto out = run(noiseless(CostKind::velocity, 5), truth);
  ASSERT_EQ(out.size(), truth.size());
  // At 30-40 degrees the forearm is far out of the plane and cannot reach it in the window: no
  // path has the other sign, and the confidence is the table's value for the largest margins.
  EXPECT_EQ(out[0].sign_margin[link::left_forearm], std::numeric_limits<float>::infinity());
  EXPECT_EQ(out[0].sign_confidence[link::left_forearm], kConfidenceByLink[0][link::left_forearm]);
  bool uncertain = false;
  for (const PoseEstimate& e : out)
    for (float c : e.sign_confidence) {
      EXPECT_GE(c, 0.5f);
      EXPECT_LE(c, 1.0f);
      uncertain = uncertain || c < 1.0f;
    }
  EXPECT_TRUE(uncertain);  // near the crossing the other sign had a finite cost
}

TEST(FlipDecoder, ConfidenceTablesAreProbabilitiesThatGrowWithTheEvidence) {
  for (const auto& table : {kConfidenceByMargin, kConfidenceInPlane}) {
    for (std::size_t i = 0; i < table.size(); ++i) {
      EXPECT_GE(table[i], 0.5f);
      EXPECT_LE(table[i], 1.0f);
      if (i > 0) {
        EXPECT_GE(table[i], table[i - 1]);
      }
    }
  }
  for (const auto& row : kConfidenceByLink)
    for (float c : row) {
      EXPECT_GE(c, 0.5f);
      EXPECT_LE(c, 1.0f);
    }
  // The decoder reads the tables it is given: tables of ones make every decided sign certain.
  const auto truth = test::forearm_swing(31, 30, 4);
  DecoderConfig config = noiseless(CostKind::velocity, 5);
  config.confidence_by_margin.fill(1.0f);
  for (auto& row : config.confidence_by_link) row.fill(1.0f);
  for (const PoseEstimate& e : run(config, truth))
    for (int l = 0; l < link_count(BodyKind::upper); ++l)
      if (e.sign_margin[l] >= 0) {
        EXPECT_EQ(e.sign_confidence[l], 1.0f);
      }
}

TEST(FlipDecoder, FastAndExhaustiveFindTheSamePathWithEvidenceAndClampedDepth) {
  const auto truth = test::forearm_swing(25, 20, 7);
  std::vector<ImageEvidence> cues(truth.size());
  for (std::size_t k = 0; k < truth.size(); k += 3) {
    const Joints3& p = truth[k];
    cues[k].add(
        {static_cast<std::int8_t>(link::torso), static_cast<std::int8_t>(link::left_forearm),
         Eigen::Vector2f(p[index(Joint::left_wrist)].x(), -p[index(Joint::left_wrist)].y()), 0.8f});
  }
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    for (bool continuous : {true, false}) {
      DecoderConfig fast = noiseless(CostKind::velocity, 4);
      fast.body = body;
      fast.continuous_depth = continuous;
      fast.reacquire_nats = continuous ? 6.0f : std::numeric_limits<float>::infinity();
      DecoderConfig exhaustive = fast;
      exhaustive.decoder = DecoderKind::exhaustive;
      std::vector<FlipMask> a, b;
      for (auto* c : {&fast, &exhaustive}) {
        FlipDecoder decoder(*c);
        PoseEstimate e;
        auto& path = c == &fast ? a : b;
        for (std::size_t k = 0; k < truth.size(); ++k)
          if (decoder.push(test::project(truth[k]), &cues[k], e)) path.push_back(e.mask);
        while (decoder.flush(e)) path.push_back(e.mask);
      }
      EXPECT_EQ(a, b) << body_name(body) << (continuous ? " continuous" : " clamp");
    }
  }
}

}  // namespace
}  // namespace mocap
