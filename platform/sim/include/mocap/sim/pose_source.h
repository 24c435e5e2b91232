// Where the simulated dancer's pose comes from: a pluggable source of Joints3 for a time.
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include "mocap/core/body_model.h"
#include "mocap/core/frame_geometry.h"

namespace mocap::sim {

// Poses are in the camera frame of mocap::make_scene (core/scene.h): pixels of a 640x480
// protocol image, x right, y up, z toward the camera, seen at (u, v) = (x, -y). Leg joints
// (hips, knees, ankles) that are NaN, or all exactly zero (as make_scene leaves them for the upper
// body), mean "no legs": the dancer is drawn without them.
class PoseSource {
 public:
  virtual ~PoseSource() = default;
  // The pose at time t (seconds, >= 0). Must not allocate (called every frame).
  [[nodiscard]] virtual Joints3 pose_at(double t_s) const = 0;
  // Length of the performance, seconds (the camera reports finished() after it).
  [[nodiscard]] virtual double duration_s() const = 0;
};

// A clip resampled at a fixed rate (e.g. Scene::truth at Scene::fps): linear interpolation
// between frames, the last frame held after the end. Copies the frames at construction.
class ClipPoses final : public PoseSource {
 public:
  ClipPoses(std::vector<Joints3> frames, double fps);
  [[nodiscard]] Joints3 pose_at(double t_s) const override;
  [[nodiscard]] double duration_s() const override;
  [[nodiscard]] const std::vector<Joints3>& frames() const { return frames_; }

 private:
  std::vector<Joints3> frames_;
  double fps_;
};

// One pose for ever (a calibration pose, a test pose).
class StillPose final : public PoseSource {
 public:
  StillPose(Joints3 pose, double duration_s) : pose_(std::move(pose)), duration_(duration_s) {}
  [[nodiscard]] Joints3 pose_at(double) const override { return pose_; }
  [[nodiscard]] double duration_s() const override { return duration_; }

 private:
  Joints3 pose_;
  double duration_;
};

// Any function of time (borrowed callers' lambdas). The function must not allocate.
class FunctionPoses final : public PoseSource {
 public:
  FunctionPoses(std::function<Joints3(double)> f, double duration_s)
      : f_(std::move(f)), duration_(duration_s) {}
  [[nodiscard]] Joints3 pose_at(double t_s) const override { return f_(t_s); }
  [[nodiscard]] double duration_s() const override { return duration_; }

 private:
  std::function<Joints3(double)> f_;
  double duration_;
};

// What the box's dancer does when RECORD is pressed: stands in the calibration T-pose for
// `hold_s`, moves into the clip's first pose over `blend_s` (joints linearly interpolated), then
// performs the clip. The clip is borrowed and must outlive this.
class CalibrationThenClip final : public PoseSource {
 public:
  CalibrationThenClip(const PoseSource& clip, double hold_s = 1.0, double blend_s = 0.5);
  [[nodiscard]] Joints3 pose_at(double t_s) const override;
  [[nodiscard]] double duration_s() const override;
  [[nodiscard]] const Joints3& tpose() const { return tpose_; }

 private:
  const PoseSource* clip_;
  double hold_s_, blend_s_;
  Joints3 tpose_;
};

// The calibration T-pose with these link lengths: facing the camera (the subject's left at +x),
// upright, arms straight out to the sides, legs straight down, the neck at `neck`. Links of
// length zero (e.g. no legs) give joints at their parent; set `legs` false to leave the leg
// joints zero ("no legs", as above).
Joints3 make_tpose(const LinkLengths& lengths, const Eigen::Vector3f& neck, bool legs);

// The T-pose of the skeleton in `reference` (usually the clip's first frame): its link lengths,
// standing with the lower ankle where the reference's lower ankle is (feet on the same floor) and
// the neck above the reference's neck; without legs, the neck at the reference's neck.
Joints3 make_tpose(const Joints3& reference);

// All joints at the origin (Eigen leaves Joints3{} uninitialised).
Joints3 zero_joints();

// True if `pose` has legs in the sense above.
bool has_legs(const Joints3& pose);

}  // namespace mocap::sim
