// Where a frame's 2D joints come from: the pose network (NetworkJointsSource, the default on the
// box and the simulated platform) or the skin-colour tracker (SkinJointsSource), or on the
// simulated platform the camera's truth (TruthJointsSource).
// A source may hand a frame's joints on some frames later (the tracker's fixed-lag smoother):
// each result names the camera frame it belongs to, and flush() gives the ones still held back.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "mocap/core/body_model.h"
#include "mocap/core/image_evidence.h"
#include "mocap/platform/camera.h"

namespace mocap::firmware {

struct TrackedFrame {
  std::int64_t sequence = -1;                   // the camera frame these joints belong to
  std::int64_t timestamp_ns = 0;                // its timestamp
  Joints2 joints{};                             // image px, u right, v down
  std::array<float, kJointCount> confidence{};  // per joint, in [0, 1]
  ImageEvidence evidence{};                     // depth order cues for the decoder
  // The face blob's size when seen whole (tracking::TrackedFrame), NaN otherwise or on a source
  // that does not measure it: the upper body's scale (core BodyScale).
  float face_size = std::numeric_limits<float>::quiet_NaN();
  bool found = false;  // a dancer is in view
};

class JointsSource {
 public:
  virtual ~JointsSource() = default;
  // Takes the frame. When the joints of a frame (this one, or for a delayed source the one
  // delay() frames before) are ready, fills `out` and returns true. Every frame given comes out
  // once, in order (with zero confidence if it could not be tracked). Called on the processing
  // thread; must not allocate.
  virtual bool locate(const platform::FrameView& frame, TrackedFrame& out) = 0;
  // The next frame still held back, oldest first (the end of a take); false when none is left.
  // Later frames go on from there. Must not allocate.
  virtual bool flush(TrackedFrame& /*out*/) { return false; }
  // Frames between a frame and its joints.
  virtual int delay() const { return 0; }
  virtual const char* name() const = 0;
};

}  // namespace mocap::firmware
