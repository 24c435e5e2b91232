// The simulated scale cues of `mocap eval --evidence scale`: a tracker's reading of part sizes
// under weak perspective, exact without error, and with the two kinds of error it is given.
#include "mocap/eval/evidence_sim.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "mocap/core/scene.h"
#include "synthetic_motion.h"

namespace mocap::eval {
namespace {

constexpr double kFps = 30;

std::vector<double> wrist_errors(const ScaleSimOptions& o, int frames) {
  ScaleSimulator sim(BodyKind::upper, o, kMmPerPx, kFps);
  const Joints3 pose = test::standing_pose();
  const float truth = pose[index(Joint::left_wrist)].z() - pose[index(Joint::waist)].z();
  std::vector<double> out;
  for (int k = 0; k < frames; ++k) {
    ImageEvidence e;
    sim.add_frame(pose, e);
    out.push_back(e.scale_cues[1].depth_px - truth);  // head, left wrist, right wrist
  }
  return out;
}

double lag_one_correlation(const std::vector<double>& x) {
  double mean = 0;
  for (double v : x) mean += v / static_cast<double>(x.size());
  double num = 0, den = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    den += (x[k] - mean) * (x[k] - mean);
    if (k > 0) num += (x[k] - mean) * (x[k - 1] - mean);
  }
  return num / den;
}

TEST(ScaleSimulator, GivesTheHeadHandsAndFeetAgainstTheWaist) {
  ScaleSimOptions o;
  o.size_error = 0.001;
  const Joints3 pose = test::standing_pose();
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    ScaleSimulator sim(body, o, kMmPerPx, kFps);
    ImageEvidence e;
    sim.add_frame(pose, e);
    ASSERT_EQ(e.scale_cue_count, body == BodyKind::upper ? 3 : 5);
    EXPECT_NEAR(sim.distance_px(), 3000 / kMmPerPx, 1e-9);
    for (int i = 0; i < e.scale_cue_count; ++i) {
      const ScaleCue& c = e.scale_cues[static_cast<std::size_t>(i)];
      EXPECT_EQ(c.reference, index(Joint::waist));
      const float truth =
          pose[static_cast<std::size_t>(c.joint)].z() - pose[index(Joint::waist)].z();
      // Inverting the size ratio knowing only D is exact up to the waist's own depth (10 px in
      // 706) and the 0.1% error (0.7 px).
      EXPECT_NEAR(c.depth_px, truth, 0.02f * std::abs(truth) + 3.0f) << i;
      EXPECT_NEAR(c.sigma_px, 0.001 * sim.distance_px(), 1e-3);
    }
  }
}

TEST(ScaleSimulator, TheElbowsWhenAsked) {
  ScaleSimOptions o;
  o.size_error = 0.001;
  o.elbows = true;
  ScaleSimulator sim(BodyKind::full, o, kMmPerPx, kFps);
  ImageEvidence e;
  sim.add_frame(test::standing_pose(), e);
  ASSERT_EQ(e.scale_cue_count, 7);
  int elbows = 0;
  for (int i = 0; i < e.scale_cue_count; ++i) {
    const int j = e.scale_cues[static_cast<std::size_t>(i)].joint;
    elbows += j == index(Joint::left_elbow) || j == index(Joint::right_elbow);
  }
  EXPECT_EQ(elbows, 2);
}

TEST(ScaleSimulator, WhiteErrorsAverageOutAndDriftDoesNot) {
  ScaleSimOptions white;
  white.size_error = 0.05;
  const auto w = wrist_errors(white, 3000);
  double sum = 0, sq = 0;
  for (double v : w) sum += v, sq += v * v;
  const double n = static_cast<double>(w.size());
  const double sd = std::sqrt(sq / n);
  EXPECT_NEAR(sd, 0.05 * 3000 / kMmPerPx, 0.1 * 0.05 * 3000 / kMmPerPx);  // about D * 5%
  // Averaged over frames, a few px (the inversion's own bias, D sigma^2 = 1.8 px), not 35.
  EXPECT_LT(std::abs(sum / n), 4.0);
  EXPECT_LT(std::abs(lag_one_correlation(w)), 0.1);
  ScaleSimOptions drift;
  drift.size_error = 0.001;
  drift.size_drift = 0.05;
  const auto d = wrist_errors(drift, 3000);
  // A 1 s correlation time at 30 fps: exp(-1/30) from one frame to the next.
  EXPECT_GT(lag_one_correlation(d), 0.9);
  // The cue's sigma says how large the two errors are together.
  ScaleSimulator sim(BodyKind::upper, drift, kMmPerPx, kFps);
  ImageEvidence e;
  sim.add_frame(test::standing_pose(), e);
  EXPECT_NEAR(e.scale_cues[0].sigma_px, std::hypot(0.001, 0.05) * sim.distance_px(), 1e-2);
}

}  // namespace
}  // namespace mocap::eval
