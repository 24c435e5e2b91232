// The calibration moment at the start of a take: the dancer stands facing the camera, arms out
// to the sides, for about a second. Every link then lies in the image plane, so its 2D length is
// its true length (the decoder's known lengths); no depth sign is known.
#pragma once

#include <array>
#include <span>

#include "mocap/core/body_model.h"
#include "mocap/core/frame_geometry.h"

namespace mocap {

struct Calibration {
  bool calibrated = false;
  LinkLengths lengths{};  // px
  // The first held frame: camera frame, px, z = 0, links at `lengths`; gives the scale (zeros
  // until calibrated; `{}` would leave Eigen's vectors unset).
  Joints3 initial_pose = [] {
    Joints3 p;
    p.fill(Eigen::Vector3f::Zero());
    return p;
  }();
  double metres_per_pixel = 0;
  // Full body: the lower ankle's image row, px (v down), the median over the held frames; where
  // the floor is at the calibration distance (core BodyScale's reference). 0 for the upper body.
  float floor_row = 0;
  int pose_frames = 0;  // frames of the window held in the calibration pose
  int window_frames = 0;
  int first_pose_frame = -1;  // the first of them (`initial_pose` has its directions)
};

// Whether one frame's 2D joints look like the calibration pose: arms out to the sides (the
// subject's left arm toward image right) and near horizontal, head above the neck, and for the
// full body legs straight down.
bool looks_like_calibration_pose(const Joints2& px, BodyKind body);

// Decides from the take's first frames. A frame is held in the pose when it looks like it and
// every joint is within 4 % of the body height of its median over those frames. Calibrated when
// at least 60 % of the window is held in the pose, starting within the window's first fifth.
// Lengths are the per-link medians over the held frames, left and right made equal;
// `initial_pose` is the first held frame's (all depths 0); the scale makes the dancer
// `dancer_height_m` tall. Allocates nothing.
Calibration calibrate(std::span<const Joints2> window, BodyKind body, double dancer_height_m);

}  // namespace mocap
