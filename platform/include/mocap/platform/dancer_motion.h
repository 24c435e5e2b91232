// The simulated dancer's motion, without pixels (sim::SimulatedCamera draws her): a BVH clip's
// motion in the camera frame (core's scene protocol, looped for long runs), interrupted by the
// calibration pose (facing the camera, arms out to the sides) for a while after every RECORD
// press, then blending back into the dance.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "mocap/core/body_model.h"
#include "mocap/core/frame_geometry.h"
#include "mocap/core/result.h"

namespace mocap::platform {

struct DancerMotionOptions {
  double fps = 30;             // the camera's rate: the clip is resampled to it
  double calibration_s = 1.2;  // how long the dancer holds the calibration pose
  double blend_s = 0.3;        // from the calibration pose back into the dance
  std::vector<std::pair<std::string, std::string>> map;  // model joint -> BVH joint overrides
};

class DancerMotion {
 public:
  // Parses the BVH text and builds the motion (allocates here only). Errors name the problem.
  static Result<DancerMotion> from_bvh(const std::string& bvh_text,
                                       const DancerMotionOptions& options);

  // The dancer takes the calibration pose at each of these times (ns, any order).
  void set_calibration_times(std::vector<std::int64_t> times_ns);

  // True 3D joints at time t (camera frame, px: x right, y up, z toward the camera), all 15
  // joints. Allocates nothing.
  Joints3 pose_at(std::int64_t t_ns) const;
  // Whether t falls in a calibration hold.
  bool calibrating_at(std::int64_t t_ns) const;
  // The clip's link lengths (px): the calibration pose is built from them.
  const LinkLengths& lengths() const { return lengths_; }
  Joints3 calibration_pose() const { return t_pose_; }

 private:
  DancerMotion() = default;
  // Clip time (s) at t: the time spent in calibration holds before t is taken off.
  double clip_time(std::int64_t t_ns, double& since_hold_end_s, bool& in_hold) const;

  DancerMotionOptions options_;
  std::vector<Joints3> frames_;      // the clip at options_.fps, camera frame, px
  std::vector<std::int64_t> holds_;  // sorted calibration start times
  LinkLengths lengths_{};
  Joints3 t_pose_{};
};

}  // namespace mocap::platform
