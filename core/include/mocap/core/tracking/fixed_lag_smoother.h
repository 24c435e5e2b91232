// Fixed-lag Kalman smoother of the 2D joints (paper §3.3): a constant-velocity Kalman filter per
// joint coordinate, with measurement noise from the joint's confidence and outlier gating (an
// innovation beyond `gate` standard deviations is treated as missing; two in a row that agree
// with each other are a real move, and the joint's track restarts there), followed by a
// Rauch-Tung-Striebel pass over the last `lag` frames. A frame is final `lag` frames after it
// arrives: use the decoder's lag, so that the two stages share one latency budget. Fixed memory.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "mocap/core/body_model.h"
#include "mocap/core/image_evidence.h"
#include "mocap/core/tracking/body_joints.h"

namespace mocap::tracking {

// One frame from the tracker, raw or smoothed.
struct TrackedFrame {
  std::int64_t frame = 0;
  BodyJoints joints;
  ImageEvidence evidence;
  bool all_parts_found = false;
  int outliers = 0;  // joints the smoother's gate rejected (smoothed frames only)
  // sqrt of the face blob's area when it was seen whole this frame, px; NaN otherwise. Through
  // a pinhole camera it grows as the dancer comes nearer (core BodyScale, the upper body).
  float face_size = std::numeric_limits<float>::quiet_NaN();
};

struct SmootherOptions {
  BodyKind body = BodyKind::upper;
  int lag = 10;
  float measurement_px = 2.0f;   // std. dev. of a fully confident joint, px
  float acceleration_px = 8.0f;  // std. dev. of the velocity change per frame, px/frame
  float gate = 4.0f;             // innovation gate, standard deviations
};

class FixedLagSmoother {
 public:
  explicit FixedLagSmoother(const SmootherOptions& options);
  // Feeds a raw frame; when frame `in.frame - lag` is final, writes it to `out` and returns true.
  bool push(const TrackedFrame& in, TrackedFrame& out);
  // After the last frame: the next pending frame; false when none is left.
  bool flush(TrackedFrame& out);
  void reset();

 private:
  struct AxisState {
    Eigen::Vector2f x{0, 0};  // position, velocity
    Eigen::Matrix2f P = Eigen::Matrix2f::Identity();
  };
  struct Slot {
    TrackedFrame frame;
    std::array<AxisState, 2 * kJointCount> filtered, predicted;
    std::array<bool, 2 * kJointCount> rejected{};  // the coordinate's measurement was gated out
    int outliers = 0;
  };
  void smooth_oldest(TrackedFrame& out);
  Slot& slot(std::int64_t i) {
    return ring_[static_cast<std::size_t>(i % static_cast<std::int64_t>(ring_.size()))];
  }

  SmootherOptions options_;
  std::vector<Slot> ring_;
  std::int64_t pushed_ = 0, emitted_ = 0;
  std::array<bool, 2 * kJointCount> started_{};
};

}  // namespace mocap::tracking
