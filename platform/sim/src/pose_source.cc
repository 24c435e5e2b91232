// Pose sources: a resampled clip, the calibration T-pose, and the two in sequence.
#include "mocap/sim/pose_source.h"

#include <algorithm>
#include <cmath>

#include "mocap/core/link_lengths.h"

namespace mocap::sim {

Joints3 zero_joints() {
  Joints3 p;
  p.fill(Eigen::Vector3f::Zero());
  return p;
}

namespace {
Joints3 lerp(const Joints3& a, const Joints3& b, float w) {
  Joints3 out;
  for (int j = 0; j < kJointCount; ++j) out[j] = a[j] + w * (b[j] - a[j]);
  return out;
}
}  // namespace

ClipPoses::ClipPoses(std::vector<Joints3> frames, double fps)
    : frames_(std::move(frames)), fps_(fps) {}

Joints3 ClipPoses::pose_at(double t_s) const {
  if (frames_.empty()) return zero_joints();
  const double f = std::clamp(t_s * fps_, 0.0, static_cast<double>(frames_.size() - 1));
  const auto i = static_cast<std::size_t>(std::floor(f));
  if (i + 1 >= frames_.size()) return frames_.back();
  return lerp(frames_[i], frames_[i + 1], static_cast<float>(f - static_cast<double>(i)));
}

double ClipPoses::duration_s() const {
  return frames_.empty() ? 0.0 : static_cast<double>(frames_.size() - 1) / fps_;
}

CalibrationThenClip::CalibrationThenClip(const PoseSource& clip, double hold_s, double blend_s)
    : clip_(&clip), hold_s_(hold_s), blend_s_(blend_s), tpose_(make_tpose(clip.pose_at(0))) {}

Joints3 CalibrationThenClip::pose_at(double t_s) const {
  if (t_s <= hold_s_) return tpose_;
  if (t_s < hold_s_ + blend_s_)
    return lerp(tpose_, clip_->pose_at(0), static_cast<float>((t_s - hold_s_) / blend_s_));
  return clip_->pose_at(t_s - hold_s_ - blend_s_);
}

double CalibrationThenClip::duration_s() const { return hold_s_ + blend_s_ + clip_->duration_s(); }

bool has_legs(const Joints3& pose) {
  bool all_zero = true;
  for (int j = index(Joint::left_hip); j < kJointCount; ++j) {
    if (!pose[j].allFinite()) return false;
    all_zero = all_zero && pose[j].isZero(0);
  }
  return !all_zero;
}

Joints3 make_tpose(const LinkLengths& lengths, const Eigen::Vector3f& neck, bool legs) {
  using Eigen::Vector3f;
  const auto& l = lengths.px;
  Joints3 p = zero_joints();
  auto set = [&p](Joint j, const Vector3f& v) { p[index(j)] = v; };
  auto get = [&p](Joint j) { return p[index(j)]; };
  set(Joint::neck, neck);
  set(Joint::head, neck + Vector3f(0, l[link::head], 0));
  // The subject faces the camera, so her left is +x.
  set(Joint::left_shoulder, neck + Vector3f(l[link::left_clavicle], 0, 0));
  set(Joint::left_elbow, get(Joint::left_shoulder) + Vector3f(l[link::left_upper_arm], 0, 0));
  set(Joint::left_wrist, get(Joint::left_elbow) + Vector3f(l[link::left_forearm], 0, 0));
  set(Joint::right_shoulder, neck - Vector3f(l[link::right_clavicle], 0, 0));
  set(Joint::right_elbow, get(Joint::right_shoulder) - Vector3f(l[link::right_upper_arm], 0, 0));
  set(Joint::right_wrist, get(Joint::right_elbow) - Vector3f(l[link::right_forearm], 0, 0));
  set(Joint::waist, neck - Vector3f(0, l[link::torso], 0));
  if (!legs) return p;
  // Hip joints sit out and down from the pelvis centre (about 0.8 and 0.6 of the link).
  set(Joint::left_hip, get(Joint::waist) + l[link::left_pelvis] * Vector3f(0.8f, -0.6f, 0));
  set(Joint::right_hip, get(Joint::waist) + l[link::right_pelvis] * Vector3f(-0.8f, -0.6f, 0));
  set(Joint::left_knee, get(Joint::left_hip) - Vector3f(0, l[link::left_thigh], 0));
  set(Joint::right_knee, get(Joint::right_hip) - Vector3f(0, l[link::right_thigh], 0));
  set(Joint::left_ankle, get(Joint::left_knee) - Vector3f(0, l[link::left_shank], 0));
  set(Joint::right_ankle, get(Joint::right_knee) - Vector3f(0, l[link::right_shank], 0));
  return p;
}

Joints3 make_tpose(const Joints3& reference) {
  const bool legs = has_legs(reference);
  const Eigen::Vector3f& neck = reference[index(Joint::neck)];
  LinkLengths lengths = lengths_of(reference, legs ? BodyKind::full : BodyKind::upper);
  for (float& px : lengths.px)
    if (!std::isfinite(px)) px = 0;  // a missing joint: its link has no length
  Joints3 t = make_tpose(lengths, neck, legs);
  if (!legs) return t;
  const auto lowest = [](const Joints3& p) {
    return std::min(p[index(Joint::left_ankle)].y(), p[index(Joint::right_ankle)].y());
  };
  const float lift = lowest(reference) - lowest(t);
  for (auto& j : t) j.y() += lift;
  return t;
}

}  // namespace mocap::sim
