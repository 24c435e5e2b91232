// The simulated camera: films the simulated dancer at a fixed rate in simulated time (it owns the
// time: each frame moves the SimClock to its timestamp), with scripted faults, and keeps each
// frame's true joints for tests and for the stand-in joint source (TruthJointsSource).
//
// Until the renderer (mocap_sim, platform/sim) lands, frames are a plain background with the
// dancer drawn as a stick figure: enough for the review video, not for a tracker.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "mocap/core/body_model.h"
#include "mocap/platform/camera.h"
#include "mocap/platform/clock.h"
#include "mocap/platform/sim_dancer.h"

namespace mocap::platform {

struct SimCameraFaults {
  struct Stall {
    std::int64_t t_ns = 0;
    std::int64_t duration_ns = 0;
  };
  struct Drop {
    std::int64_t t_ns = 0;
    int count = 0;
  };
  std::vector<Stall> stalls;  // no frames for a while (the sensor keeps counting)
  std::vector<Drop> drops;    // `count` frames from t never arrive
  std::int64_t loss_ns = -1;  // the camera disappears at this time (-1: never)
};

struct SimTruth {
  std::int64_t sequence = -1;
  Joints3 joints3{};  // camera frame, px
  Joints2 joints2{};  // image px, noise-free
  bool calibrating = false;
};

class SimCamera final : public Camera {
 public:
  // Allocates its frame slots here.
  SimCamera(SimClock& clock, const SimDancer& dancer, double fps, SimCameraFaults faults,
            int width = 640, int height = 480);

  Status start() override;
  void stop() override {}
  // Moves the clock to the next frame's time (or to the deadline, or to the loss), renders it.
  FrameWait next_frame(FrameView& out, std::int64_t timeout_ns) override;
  void release(const FrameView& frame) override;
  CameraStats stats() const override { return stats_; }
  std::string error() const override;
  std::string name() const override { return "sim"; }

  // Truth of the frame in `slot` (as returned by next_frame). Allocates nothing.
  const SimTruth& truth(int slot) const { return truth_[static_cast<std::size_t>(slot)]; }
  std::int64_t frame_time_ns(std::int64_t sequence) const;

 private:
  bool skipped(std::int64_t t_ns) const;
  void render(int slot, const Joints2& joints);

  static constexpr int kSlots = 3;
  SimClock& clock_;
  const SimDancer& dancer_;
  double fps_;
  SimCameraFaults faults_;
  int width_;
  int height_;
  bool started_ = false;
  bool lost_ = false;
  std::int64_t next_sequence_ = 0;
  int next_slot_ = 0;
  std::array<bool, kSlots> busy_{};
  std::array<cv::Mat, kSlots> images_;
  std::array<SimTruth, kSlots> truth_{};
  cv::Mat background_;
  CameraStats stats_{};
};

}  // namespace mocap::platform
