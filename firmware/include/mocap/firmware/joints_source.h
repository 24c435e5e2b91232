// Where a frame's 2D joints come from: the tracker (TrackerJointsSource, the default on the box
// and the simulated platform), or on the simulated platform the camera's truth (TruthJointsSource).
#pragma once

#include <array>

#include "mocap/core/body_model.h"
#include "mocap/core/image_evidence.h"
#include "mocap/platform/camera.h"

namespace mocap::firmware {

struct TrackedFrame {
  Joints2 joints{};                             // image px, u right, v down
  std::array<float, kJointCount> confidence{};  // per joint, in [0, 1]
  ImageEvidence evidence{};                     // depth order cues for the decoder
  bool found = false;                           // a dancer is in view
};

class JointsSource {
 public:
  virtual ~JointsSource() = default;
  // Fills `out` for the frame. Called on the processing thread; must not allocate.
  virtual void locate(const platform::FrameView& frame, TrackedFrame& out) = 0;
  virtual const char* name() const = 0;
};

}  // namespace mocap::firmware
