// 2D joints from the tracked parts (paper §3.2-3.3): the ends of a forearm blob's major axis give
// the elbow and (a set share along it) the wrist; the face gives the head and, towards the belt,
// the neck; the belt gives the waist and hips; the shoulders come from the paper's heuristic
// (above the belt's ends, level with the neck's lower end); feet give the ankles and the knees
// lie between hips and ankles. Offsets are in a body frame (origin at the belt, down towards it
// from the face, in units of the face-to-belt distance), with defaults from anthropometry, or
// calibrated from one known pose (the paper's first-frame assumption; `--init truth`).
#pragma once

#include <array>
#include <cstdint>

#include "mocap/core/body_model.h"
#include "mocap/core/tracking/parts.h"

namespace mocap::tracking {

enum class JointFlag : std::uint8_t {
  seen,       // from a part seen in this frame
  predicted,  // from a predicted part (occluded, or briefly missing)
  lost,       // no estimate: the last known position is repeated
};

// Offsets (h along the body's sideways axis, to the image right when the body is upright; v
// down the body), in units of the face-to-belt distance.
struct BodyOffset {
  float h = 0, v = 0;
};

// Defaults: the mean of the offsets calibrated (JointEstimator::calibrate) on the first frames of
// CMU 05_05 and 05_10 as the simulated camera films them (`mocap track-eval --init truth` reports
// "joint_model"). The body's proportions are the renderer's (ANSUR II / Winter shares), so they
// hold for a dancer of ordinary build; a real box calibrates on the dancer (--init truth).
struct JointModel {
  BodyOffset head{0.0f, -0.28f};   // from the face centre (the head joint is the top of the head)
  BodyOffset neck{0.0f, -0.59f};   // from the belt centre
  float shoulder_width = 2.3f;     // shoulder |h| = this x the belt's half length (paper: 1)
  float shoulder_drop = -0.07f;    // shoulder v below the neck, units
  BodyOffset waist{0.0f, -0.01f};  // from the belt centre
  float hip_width = 1.1f;          // hip |h| = this x the belt's half length
  float hip_drop = 0.22f;          // hip v below the belt, units
  // Along a forearm blob's axis from its centre, in half lengths (sqrt(3 major)): the elbow at
  // -elbow_along (the end nearer the shoulder), the wrist at +wrist_along.
  float elbow_along = 1.13f;
  float wrist_along = -0.02f;
  BodyOffset ankle{0.0f, -0.09f};  // from the foot centre
};

struct BodyJoints {
  Joints2 joints{};
  std::array<float, kJointCount> confidence{};
  std::array<JointFlag, kJointCount> flags{};
};

class JointEstimator {
 public:
  JointEstimator(BodyKind body, const JointModel& model);

  // This frame's joints from the parts; joints whose parts are lost keep their last position.
  void estimate(const PartTracker& parts, BodyJoints& out);
  // Sets the model's offsets so that the current parts give `truth` exactly (as far as the model
  // can express it). Returns false (and changes nothing) unless the face, both hands and the belt
  // are seen; the ankle offset is fitted only when both feet are seen too.
  bool calibrate(const PartTracker& parts, const Joints2& truth);
  const JointModel& model() const { return model_; }
  // The torso outline of the last estimate: left shoulder, right shoulder, right hip, left hip.
  const std::array<Eigen::Vector2f, 4>& torso_quad() const { return quad_; }
  bool has_torso() const { return has_torso_; }

 private:
  struct Frame {
    Eigen::Vector2f origin, e_h, e_v;
    float unit;
    float belt_half;  // belt half length along e_h, px
  };
  bool body_frame(const PartTracker& parts, Frame& f) const;

  BodyKind body_;
  JointModel model_;
  Joints2 last_{};
  Frame last_frame_{};
  bool has_frame_ = false;
  float belt_ratio_ = 0;  // usual belt half length / face-to-belt distance
  std::array<Eigen::Vector2f, 4> quad_{};
  bool has_torso_ = false;
};

}  // namespace mocap::tracking
