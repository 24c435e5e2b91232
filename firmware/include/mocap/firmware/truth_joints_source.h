// A joints source for the simulated platform only (scenario "joints": "truth"): the simulated
// camera's true 2D joints plus Gaussian noise, for tests that need exact joints. Never on the box.
#pragma once

#include <cstdint>
#include <random>

#include "mocap/firmware/joints_source.h"
#include "mocap/platform/scenario_camera.h"

namespace mocap::firmware {

class TruthJointsSource final : public JointsSource {
 public:
  // `noise_px`: std. dev. of the noise per coordinate; `seed`: the noise's own generator.
  TruthJointsSource(const platform::ScenarioCamera& camera, double noise_px, std::uint64_t seed)
      : camera_(camera),
        noise_(0.0f, static_cast<float>(noise_px)),
        rng_(seed),
        noisy_(noise_px > 0) {}

  bool locate(const platform::FrameView& frame, TrackedFrame& out) override {
    const platform::SimTruth& truth = camera_.truth(frame.slot);
    out.sequence = frame.sequence;
    out.timestamp_ns = frame.timestamp_ns;
    for (std::size_t j = 0; j < out.joints.size(); ++j) {
      out.joints[j] = truth.joints2[j];
      if (noisy_) {
        // Drawn in order (argument order is unspecified): the same take on the host and the board.
        const float du = noise_(rng_);
        out.joints[j] += Eigen::Vector2f(du, noise_(rng_));
      }
      out.confidence[j] = 1.0f;
    }
    out.evidence.clear();
    out.found = true;
    return true;
  }
  const char* name() const override { return "sim truth"; }

 private:
  const platform::ScenarioCamera& camera_;
  std::normal_distribution<float> noise_;
  std::mt19937_64 rng_;
  bool noisy_;
};

}  // namespace mocap::firmware
