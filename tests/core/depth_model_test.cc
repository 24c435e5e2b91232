// The continuous depth model: a link swinging through the image plane is followed through it,
// with no clamp, by the smoother alone and inside the decoder.
#include "mocap/core/depth_model.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "mocap/core/flip_decoder.h"
#include "mocap/core/link_lengths.h"
#include "synthetic_motion.h"

namespace mocap {
namespace {

float true_dz(const Joints3& p, int l) {
  return p[index(kLinks[l].child)].z() - p[index(kLinks[l].parent)].z();
}

// The 2D joints of `truth` with Gaussian noise (fixed seed).
std::vector<Joints2> noisy(const std::vector<Joints3>& truth, float sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, sigma);
  std::vector<Joints2> out;
  for (const Joints3& p : truth) {
    Joints2 px = test::project(p);
    for (auto& j : px) {
      const float du = n(rng);  // drawn in order: argument order differs between compilers
      j += Eigen::Vector2f(du, n(rng));
    }
    out.push_back(px);
  }
  return out;
}

// The forearm (58 px) from 30 to 150 degrees, 3 degrees a frame: it crosses the plane at frame
// 20, where for 1 px noise |dz| is below the resolution sqrt(2 L sigma) ~ 13 px for 5 frames.
std::vector<Joints3> swing() { return test::forearm_swing(41, 30, 3); }

struct SwingRun {
  int frames = 0, within_6px = 0, signed_frames = 0, signs_right = 0, in_plane = 0;
  double smooth_error = 0, clamp_error = 0;
};

// One noise draw of the swing through the smoother, scored against the truth and the clamp.
SwingRun smooth_swing(const std::vector<Joints3>& truth, unsigned seed) {
  const auto px = noisy(truth, 1.0f, seed);
  const LinkLengths lengths = lengths_of(truth.front(), BodyKind::full);
  constexpr int kLinks1 = 1, kWindow = 11;
  const int l = link::left_forearm;
  DepthSmoother smoother(kLinks1, kWindow, DepthModelParams{1.0f, 1.0f / 30, 45.0f, 3});
  const float resolution = std::sqrt(2.0f * lengths.px[l] * 1.0f);
  const auto measured_dz = [&](const Joints2& p) {
    const float seen = (p[index(Joint::left_wrist)] - p[index(Joint::left_elbow)]).norm();
    return std::sqrt(std::max(lengths.px[l] * lengths.px[l] - seen * seen, 0.0f));
  };
  std::vector<LinkDepthObservation> obs(kWindow);
  std::array<LinkDepth, 1> out{};
  SwingRun run;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    const int frames = static_cast<int>(std::min<std::size_t>(kWindow, truth.size() - t));
    for (int f = 0; f < frames; ++f) {
      const Joints2& p = px[t + static_cast<std::size_t>(f)];
      const float seen = (p[index(Joint::left_wrist)] - p[index(Joint::left_elbow)]).norm();
      const float dz = true_dz(truth[t + static_cast<std::size_t>(f)], l);
      // Signs where the decoder would have two states; none near the plane.
      obs[static_cast<std::size_t>(f)] = {seen, lengths.px[l],
                                          measured_dz(p) > resolution
                                              ? (dz > 0 ? std::int8_t{1} : std::int8_t{-1})
                                              : std::int8_t{0}};
    }
    smoother.finalize(obs, frames, out);
    const float dz = true_dz(truth[t], l);
    const float measured = measured_dz(px[t]);
    const float clamped = measured > resolution ? std::copysign(measured, dz) : 0.0f;
    EXPECT_GT(out[0].sigma, 0.0f);
    ++run.frames;
    run.within_6px += std::abs(out[0].dz - dz) <= 6.0f;
    if (std::abs(dz) > 0.1f * lengths.px[l]) {  // the sign through the plane
      ++run.signed_frames;
      run.signs_right += (out[0].dz > 0) == (dz > 0);
    }
    run.smooth_error += std::abs(out[0].dz - dz);
    run.clamp_error += std::abs(clamped - dz);
    run.in_plane += obs[0].sign == 0;
  }
  return run;
}

// Over 20 noise draws (one draw alone is a knife edge: the crossing moves by a frame or two with
// the noise). Measured: 99.0% of frames within 6 px, 99.9% of signs right, the error 0.37x the
// clamp's (0.19x-0.67x per draw), 2-10 frames per draw below the resolution.
TEST(DepthSmoother, FollowsALinkThroughTheImagePlaneWhereTheClampGivesZero) {
  const auto truth = swing();
  SwingRun all;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const SwingRun run = smooth_swing(truth, seed);
    EXPECT_GE(run.in_plane, 2) << "seed " << seed;  // the swing spends frames below the resolution
    EXPECT_LT(run.smooth_error, run.clamp_error) << "seed " << seed;
    all.in_plane += run.in_plane;
    all.frames += run.frames;
    all.within_6px += run.within_6px;
    all.signed_frames += run.signed_frames;
    all.signs_right += run.signs_right;
    all.smooth_error += run.smooth_error;
    all.clamp_error += run.clamp_error;
  }
  EXPECT_GE(all.in_plane, 100);
  EXPECT_GE(all.within_6px, 0.95 * all.frames);
  EXPECT_GE(all.signs_right, 0.98 * all.signed_frames);
  EXPECT_LT(all.smooth_error, 0.5 * all.clamp_error);
}

TEST(DepthSmoother, RejectsWindowsItWasNotSizedFor) {
  DepthSmoother smoother(2, 3, DepthModelParams{});
  std::vector<LinkDepthObservation> obs(8);
  std::array<LinkDepth, 2> out{};
  EXPECT_DEATH(smoother.finalize(obs, 4, out), "window");
}

struct DecodedSwing {
  double error = 0;           // mean |dz - true dz| over the frames (px)
  int zero = 0;               // frames whose forearm depth is exactly 0
  int in_plane = 0;           // frames one-state for the search (the forearm near the plane)
  double in_plane_error = 0;  // summed |dz - true dz| over those frames (px)
};

DecodedSwing decode_swing(const std::vector<Joints3>& truth, const std::vector<Joints2>& px,
                          bool continuous) {
  DecoderConfig config;
  config.cost = CostKind::velocity;
  config.lag = 10;
  config.continuous_depth = continuous;
  // The plane as wide as the 2D noise makes it (share 1), so that the forearm spends frames
  // one-state there: what this test is about.
  config.geometry.resolution_share_upper = 1.0f;
  FlipDecoder decoder(config);
  decoder.set_initial_pose(truth.front());
  std::vector<PoseEstimate> out;
  PoseEstimate e;
  for (const Joints2& p : px)
    if (decoder.push(p, e)) out.push_back(e);
  while (decoder.flush(e)) out.push_back(e);
  EXPECT_EQ(out.size(), truth.size());
  DecodedSwing d;
  for (std::size_t t = 0; t < out.size(); ++t) {
    const float dz = true_dz(out[t].joints, link::left_forearm);
    const float truth_dz = true_dz(truth[t], link::left_forearm);
    d.error += std::abs(dz - truth_dz);
    d.zero += dz == 0.0f;
    EXPECT_NEAR(out[t].dz[link::left_forearm], dz, 1e-3f);  // joints differ by rounding
    if (out[t].geometry.two_state_mask >> link::left_forearm & 1U) continue;
    ++d.in_plane;
    d.in_plane_error += std::abs(out[t].dz[link::left_forearm] - truth_dz);
  }
  d.error /= static_cast<double>(out.size());
  return d;
}

// Inside the decoder: 0.3 px of noise with the decoder expecting 1 px, the forearm 6-10 frames in
// the plane, one-state for the search. Whether the search then follows the crossing or bounces
// back is a coin toss of the noise for the velocity cost (measured: it crosses on 9 of these 20
// draws, the finding), a search problem, not a depth one; where it crosses, continuous
// depth follows the link through the plane, where the clamp puts it at 0.
TEST(FlipDecoder, ContinuousDepthFollowsTheSwingWithNoZeroDepth) {
  const auto truth = swing();
  int crossed = 0, in_plane = 0;
  double smooth_in_plane = 0, clamp_in_plane = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto px = noisy(truth, 0.3f, seed);
    const DecodedSwing clamp = decode_swing(truth, px, false);
    const DecodedSwing smooth = decode_swing(truth, px, true);
    EXPECT_GE(smooth.in_plane, 5) << "seed " << seed;
    EXPECT_EQ(smooth.zero, 0) << "seed " << seed;
    if (smooth.error > 5.0) continue;  // bounced: every later frame has the mirrored sign
    ++crossed;
    EXPECT_LT(smooth.error, 1.2) << "seed " << seed;
    EXPECT_LT(smooth.error, clamp.error) << "seed " << seed;  // the clamp's zeros cost
    smooth_in_plane += smooth.in_plane_error, clamp_in_plane += clamp.in_plane_error;
    in_plane += smooth.in_plane;
  }
  EXPECT_GE(crossed, 5);
  // In the plane, measured: 1.5 px mean error against the clamp's 5.1 px.
  EXPECT_LT(smooth_in_plane, 0.5 * clamp_in_plane);
}

}  // namespace
}  // namespace mocap
