// Hand-built test poses for the priors: a person standing facing the camera, and its variants.
// (Not named standing_pose: synthetic_motion.h has one, and two inline functions of one name in
// one test binary are an ODR violation; the linker kept the wrong one in unoptimised builds.)
// Camera frame, px (x right, y up, z toward the camera), 400 px tall, proportions of
// anthropometry.h.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mocap/core/body_model.h"

namespace mocap::test {

inline constexpr float kTestHeightPx = 400.0f;

// Arms hanging at the sides, legs straight, head up; the person's left at +x. No limb lies
// exactly along an axis of the trunk's frame (so no direction sits on a histogram bin boundary).
inline Joints3 standing_person() {
  Joints3 p{};
  const auto set = [&](Joint j, float x, float y, float z) { p[index(j)] = {x, y, z}; };
  set(Joint::neck, 0, 100, 0);
  set(Joint::head, 0, 173, 0);
  set(Joint::left_shoulder, 52, 100, 0);
  set(Joint::right_shoulder, -52, 100, 0);
  set(Joint::left_elbow, 54, 26, 0);
  set(Joint::right_elbow, -54, 26, 0);
  set(Joint::left_wrist, 55, -32, 3);
  set(Joint::right_wrist, -55, -32, 3);
  set(Joint::waist, 0, -15, 0);
  set(Joint::left_hip, 38, -15, 0);
  set(Joint::right_hip, -38, -15, 0);
  set(Joint::left_knee, 39, -113, 2);
  set(Joint::right_knee, -39, -113, 2);
  set(Joint::left_ankle, 38.5f, -211, 0);
  set(Joint::right_ankle, -38.5f, -211, 0);
  return p;
}

// Arms straight out to the sides: the calibration pose.
inline Joints3 t_pose() {
  Joints3 p = standing_person();
  p[index(Joint::left_elbow)] = {52 + 74, 100, 0};
  p[index(Joint::left_wrist)] = {52 + 74 + 58, 100, 0};
  p[index(Joint::right_elbow)] = {-52 - 74, 100, 0};
  p[index(Joint::right_wrist)] = {-52 - 74 - 58, 100, 0};
  return p;
}

// The whole pose rotated about the neck.
inline Joints3 rotated(const Joints3& pose, const Eigen::AngleAxisf& r) {
  Joints3 out = pose;
  const Eigen::Vector3f neck = pose[index(Joint::neck)];
  for (Eigen::Vector3f& v : out) v = neck + r * (v - neck);
  return out;
}

// Moves joint `j` to parent + offset, keeping everything else.
inline Joints3 with(Joints3 pose, Joint j, Joint parent, const Eigen::Vector3f& offset) {
  pose[index(j)] = pose[index(parent)] + offset;
  return pose;
}

}  // namespace mocap::test
