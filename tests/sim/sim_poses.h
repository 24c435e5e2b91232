// Test poses for the simulated camera, in make_scene's 640x480 protocol frame.
#pragma once

#include "mocap/core/anthropometry.h"
#include "mocap/sim/pose_source.h"

namespace mocap::sim::test {

inline constexpr float kHeightPx = 400;

// The calibration T-pose of a nominal 400 px person, neck at image (320, 110).
inline Joints3 tpose() {
  return make_tpose(nominal_lengths(kHeightPx, BodyKind::full), Eigen::Vector3f(320, -110, 0),
                    true);
}

inline Eigen::Vector2f image_of(const Eigen::Vector3f& p) { return {p.x(), -p.y()}; }

}  // namespace mocap::sim::test
