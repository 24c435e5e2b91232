// The body model's 15 joints from BlazePose's 33 points, and the network's depths as the
// decoder's depth evidence.
//
// Joints: each is a base point (a landmark, or the midpoint of two: the ears for the head, the
// shoulders for the neck, the hips for the waist) plus a fixed offset a S + b U, where U runs
// from the hips' midpoint to the shoulders' midpoint and S from the left to the right shoulder
// (upper body) or hip (lower body), so that the offset turns and foreshortens with the body. The
// (a, b) are learned on training clips (`mocap keypoint-fit`; docs/TRACKING.md) for the joints
// BlazePose has no point for (the head joint is the top of the head, the waist lies above the
// hips' midpoint); the limbs' points are the skeleton's joints.
//
// Depth: the network gives each point's depth relative to the hips (smaller is nearer), from its
// 3D world points or its 2D points' own depth (pose_landmarks.h). For each link, the child's
// depth against its parent's, scaled to the decoder's px, is a ScaleCue (image_evidence.h) with a
// fixed sigma, so a large depth difference is decisive and a small one says little. Scale and
// sigma are learned on the same training clips, for each source.
#pragma once

#include <array>
#include <cstdint>

#include "mocap/core/body_model.h"
#include "mocap/core/image_evidence.h"
#include "mocap/core/keypoints/pose_landmarks.h"

namespace mocap::keypoints {

struct JointOffset {
  float a = 0;  // along S (left to right shoulder or hip)
  float b = 0;  // along U (hips to shoulders)
};

// Network depth (px) to the decoder's depth (px, + toward the camera): z = -scale z_network,
// give or take sigma_px.
struct DepthCalibration {
  float scale = 1;
  float sigma_px = 1;
};

struct KeypointJointModel {
  // Per body joint (body_model.h order). Defaults: fitted on the cmu_more training clips as the
  // simulated camera films them (`mocap keypoint-fit`; docs/TRACKING.md).
  std::array<JointOffset, kJointCount> offset = kFittedOffsets;
  DepthCalibration depth = kFittedWorldDepth;  // for the depth source in use

  static const std::array<JointOffset, kJointCount> kFittedOffsets;
  static const DepthCalibration kFittedWorldDepth;     // from the world points
  static const DepthCalibration kFittedLandmarkDepth;  // from the 2D points' own depth
};

// The base point of each body joint (before its offset), and its network depth.
struct JointBases {
  Joints2 point{};
  std::array<float, kJointCount> z{};
  std::array<float, kJointCount> visibility{};
  Eigen::Vector2f up{0, 0};          // U
  Eigen::Vector2f side_upper{0, 0};  // S for the head, neck, arms
  Eigen::Vector2f side_lower{0, 0};  // S for the waist, hips, legs
};
JointBases joint_bases(const PoseLandmarks& landmarks);

// The joints: bases plus the model's offsets.
Joints2 joints_from_bases(const JointBases& bases, const KeypointJointModel& model);

// One ScaleCue per link of `body` (child against parent).
static_assert(kMaxScaleCues >= kMaxLinks);
void depth_cues(const JointBases& bases, const KeypointJointModel& model, BodyKind body,
                ImageEvidence& evidence);

// Least squares for the offsets and the depth scale: add frames (the bases with the true 2D
// joints, and the true depth of each joint, decoder px, + toward the camera), then solve.
class KeypointJointFit {
 public:
  void add(const JointBases& bases, const Joints2& truth,
           const std::array<float, kJointCount>* truth_z);
  // Adds another fit's frames (fits of clips run apart).
  void merge(const KeypointJointFit& other);
  // The fitted model: the offsets of the joints in `joints` (bit i: joint i; by default those
  // BlazePose has no point for), the others `start`'s, as are those of joints never added.
  // Depth needs truth_z frames.
  static constexpr std::uint32_t kDerivedJoints =
      1U << index(Joint::head) | 1U << index(Joint::neck) | 1U << index(Joint::waist);
  KeypointJointModel solve(const KeypointJointModel& start,
                           std::uint32_t joints = kDerivedJoints) const;
  long long frames() const { return frames_; }
  // Root-mean-square 2D error (px) over the added joints, with no offsets and with `model`'s.
  double rms_px(const KeypointJointModel& model) const;
  double rms_without_offsets_px() const;
  // The depth fit's residual std. dev. (px) at `model`'s depth scale.
  double depth_rms_px(const KeypointJointModel& model) const;

 private:
  struct Normal {  // 2x2 normal equations of one joint's (a, b)
    double saa = 0, sab = 0, sbb = 0, ra = 0, rb = 0, rr = 0, n = 0;
  };
  std::array<Normal, kJointCount> normal_{};
  double depth_xy_ = 0, depth_xx_ = 0, depth_yy_ = 0, depth_n_ = 0;
  long long frames_ = 0;
};

}  // namespace mocap::keypoints
