// The continuous depth model: a link swinging through the image plane is followed through it,
// with no clamp, by the smoother alone and inside the decoder.
#include "mocap/core/depth_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "mocap/core/flip_decoder.h"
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
    for (auto& j : px) j += Eigen::Vector2f(n(rng), n(rng));
    out.push_back(px);
  }
  return out;
}

// The forearm (58 px) from 30 to 150 degrees, 3 degrees a frame: it crosses the plane at frame
// 20, where for 1 px noise |dz| is below the resolution sqrt(2 L sigma) ~ 13 px for 5 frames.
std::vector<Joints3> swing() { return test::forearm_swing(41, 30, 3); }

TEST(DepthSmoother, FollowsALinkThroughTheImagePlaneWhereTheClampGivesZero) {
  const auto truth = swing();
  const auto px = noisy(truth, 1.0f, 3);
  const LinkLengths lengths = test::lengths_of(truth.front());
  constexpr int kLinks1 = 1, kWindow = 11;
  const int l = link::left_forearm;
  DepthSmoother smoother(kLinks1, kWindow, DepthModelParams{1.0f, 1.0f / 30, 45.0f, 3});
  const float resolution = std::sqrt(2.0f * lengths.px[l] * 1.0f);
  std::vector<LinkDepthObservation> obs(kWindow);
  std::array<LinkDepth, 1> out{};
  double smooth_error = 0, clamp_error = 0;
  int in_plane = 0;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    const int frames = static_cast<int>(std::min<std::size_t>(kWindow, truth.size() - t));
    for (int f = 0; f < frames; ++f) {
      const Joints2& p = px[t + static_cast<std::size_t>(f)];
      const float seen = (p[index(Joint::left_wrist)] - p[index(Joint::left_elbow)]).norm();
      const float dz = true_dz(truth[t + static_cast<std::size_t>(f)], l);
      const float measured = std::sqrt(std::max(lengths.px[l] * lengths.px[l] - seen * seen, 0.0f));
      // Signs where the decoder would have two states; none near the plane.
      obs[static_cast<std::size_t>(f)] = {seen, lengths.px[l],
                                          measured > resolution ? (dz > 0 ? std::int8_t{1}
                                                                          : std::int8_t{-1})
                                                                : std::int8_t{0}};
    }
    smoother.finalize(obs, frames, out);
    const float dz = true_dz(truth[t], l);
    const float seen = (px[t][index(Joint::left_wrist)] - px[t][index(Joint::left_elbow)]).norm();
    const float measured = std::sqrt(std::max(lengths.px[l] * lengths.px[l] - seen * seen, 0.0f));
    const float clamped = measured > resolution ? std::copysign(measured, dz) : 0.0f;
    EXPECT_NEAR(out[0].dz, dz, 6.0f) << "frame " << t;
    EXPECT_GT(out[0].sigma, 0.0f);
    if (std::abs(dz) > 0.1f * lengths.px[l]) {
      EXPECT_EQ(out[0].dz > 0, dz > 0) << "frame " << t;  // the sign through the plane
    }
    smooth_error += std::abs(out[0].dz - dz);
    clamp_error += std::abs(clamped - dz);
    in_plane += obs[0].sign == 0;
  }
  EXPECT_GE(in_plane, 3);  // the swing really spends frames below the resolution
  EXPECT_LT(smooth_error, 0.6 * clamp_error);
}

TEST(DepthSmoother, RejectsWindowsItWasNotSizedFor) {
  DepthSmoother smoother(2, 3, DepthModelParams{});
  std::vector<LinkDepthObservation> obs(8);
  std::array<LinkDepth, 2> out{};
  EXPECT_DEATH(smoother.finalize(obs, 4, out), "window");
}

// Inside the decoder: 0.3 px of noise with the decoder expecting 1 px, so that the search
// follows the crossing (at 1 px the velocity cost bounces here, a search problem, not a depth
// one) and the forearm spends 7 frames in the plane, one-state for the search.
TEST(FlipDecoder, ContinuousDepthFollowsTheSwingWithNoZeroDepth) {
  const auto truth = swing();
  const auto px = noisy(truth, 0.3f, 5);
  for (bool continuous : {false, true}) {
    DecoderConfig config;
    config.cost = CostKind::velocity;
    config.lag = 10;
    config.continuous_depth = continuous;
    FlipDecoder decoder(config);
    decoder.set_initial_pose(truth.front());
    std::vector<PoseEstimate> out;
    PoseEstimate e;
    for (const Joints2& p : px)
      if (decoder.push(p, e)) out.push_back(e);
    while (decoder.flush(e)) out.push_back(e);
    ASSERT_EQ(out.size(), truth.size());
    double error = 0;
    int zero = 0;
    for (std::size_t t = 0; t < out.size(); ++t) {
      const float dz = true_dz(out[t].joints, link::left_forearm);
      error += std::abs(dz - true_dz(truth[t], link::left_forearm));
      zero += dz == 0.0f;
      EXPECT_NEAR(out[t].dz[link::left_forearm], dz, 1e-3f);  // joints differ by rounding
    }
    int in_plane = 0;
    for (std::size_t t = 0; t < out.size(); ++t) {
      if (out[t].geometry.two_state_mask >> link::left_forearm & 1U) continue;
      ++in_plane;
      if (continuous) {
        EXPECT_NEAR(out[t].dz[link::left_forearm], true_dz(truth[t], link::left_forearm), 1.5f)
            << "frame " << t;
      }
    }
    EXPECT_GE(in_plane, 5);
    if (continuous) {
      EXPECT_EQ(zero, 0);
      EXPECT_LT(error / static_cast<double>(out.size()), 1.0);
    } else {
      EXPECT_GT(error / static_cast<double>(out.size()), 1.5);  // what the clamp costs here
    }
  }
}

}  // namespace
}  // namespace mocap
