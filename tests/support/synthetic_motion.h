// Hand-made motions with known answers for decoder tests: a standing figure in the camera frame
// (px; x right, y up, z toward the camera) whose left forearm swings through the image plane.
#pragma once

#include <cmath>
#include <vector>

#include "mocap/core/body_model.h"
#include "mocap/core/frame_geometry.h"

namespace mocap::test {

// A relaxed standing pose facing the camera, 400 px tall, neck at (320, -140, 0) (image v = 140).
inline Joints3 standing_pose() {
  Joints3 p{};
  p.fill(Eigen::Vector3f::Zero());
  auto set = [&](Joint j, float x, float y, float z) { p[index(j)] = Eigen::Vector3f(x, y, z); };
  set(Joint::neck, 320, -140, 0);
  set(Joint::head, 320, -140 + 70, 5);
  set(Joint::left_shoulder, 320 + 50, -150, -5);
  set(Joint::right_shoulder, 320 - 50, -150, -5);
  set(Joint::left_elbow, 320 + 60, -150 - 72, 10);
  set(Joint::right_elbow, 320 - 60, -150 - 72, 10);
  set(Joint::left_wrist, 320 + 65, -222 - 55, 30);
  set(Joint::right_wrist, 320 - 65, -222 - 55, 30);
  set(Joint::waist, 320, -140 - 115, -10);
  set(Joint::left_hip, 320 + 38, -255, -10);
  set(Joint::right_hip, 320 - 38, -255, -10);
  set(Joint::left_knee, 320 + 40, -255 - 98, 15);
  set(Joint::right_knee, 320 - 40, -255 - 98, 15);
  set(Joint::left_ankle, 320 + 40, -353 - 98, -10);
  set(Joint::right_ankle, 320 - 40, -353 - 98, -10);
  return p;
}

// The left forearm (58 px) turns in the y-z plane from pointing forward-down (theta = start) to
// backward-down, `step` degrees a frame; at theta = 90 it points straight down, in the plane.
inline std::vector<Joints3> forearm_swing(int frames, float start_deg, float step_deg) {
  std::vector<Joints3> out;
  const Joints3 base = standing_pose();
  constexpr float kPi = 3.14159265f;
  for (int k = 0; k < frames; ++k) {
    Joints3 p = base;
    const float theta = (start_deg + step_deg * static_cast<float>(k)) * kPi / 180.0f;
    const Eigen::Vector3f forearm(0, -58.0f * std::sin(theta), 58.0f * std::cos(theta));
    p[index(Joint::left_wrist)] = p[index(Joint::left_elbow)] + forearm;
    out.push_back(p);
  }
  return out;
}

// The image joints of camera-frame poses (u, v) = (x, -y).
inline Joints2 project(const Joints3& pose) {
  Joints2 px{};
  for (int j = 0; j < kJointCount; ++j) px[j] = Eigen::Vector2f(pose[j].x(), -pose[j].y());
  return px;
}

}  // namespace mocap::test
