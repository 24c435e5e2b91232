// Scene synthesis: scale, camera, placement, resampling and noise of the evaluation protocol.
#include "mocap/core/scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross

namespace mocap {
namespace {

using Joints3d = std::array<Eigen::Vector3d, kJointCount>;

// A clip time closer than this (in clip frames) to a clip frame is that frame: resampling to a
// rate that divides the clip's rate must give the clip's frames exactly, not blends of them.
constexpr double kFrameSnap = 1e-9;

std::string frame_joint(std::size_t frame, Joint j) {
  return "frame " + std::to_string(frame) + ", joint " + std::string(joint_name(j));
}

bool finite(const Eigen::Vector3f& p) { return p.allFinite(); }

// Unit horizontal (XZ) direction of left - right, or zero when the line is (nearly) vertical or
// missing.
Eigen::Vector3d horizontal_direction(const Eigen::Vector3f& left, const Eigen::Vector3f& right,
                                     double min_length) {
  if (!finite(left) || !finite(right)) return Eigen::Vector3d::Zero();
  Eigen::Vector3d d = (left - right).cast<double>();
  d.y() = 0;
  const double n = d.norm();
  return n > min_length ? Eigen::Vector3d(d / n) : Eigen::Vector3d::Zero();
}

}  // namespace

Result<Scene> make_scene(const std::vector<Joints3>& model_positions_clip_units, double frame_time,
                         const SceneOptions& options) {
  const std::vector<Joints3>& clip = model_positions_clip_units;
  if (clip.empty()) return Error{"scene: the clip has no frames"};
  if (!(frame_time > 0) || !std::isfinite(frame_time)) {
    return Error{"scene: the clip's frame time must be positive, got " +
                 std::to_string(frame_time)};
  }
  if (!(options.fps > 0) || !std::isfinite(options.fps)) {
    return Error{"scene: the output frame rate must be positive, got " +
                 std::to_string(options.fps)};
  }
  if (!(options.noise_px >= 0) || !std::isfinite(options.noise_px)) {
    return Error{"scene: the noise must be a non-negative number of pixels, got " +
                 std::to_string(options.noise_px)};
  }
  if (!std::isfinite(options.yaw_deg)) return Error{"scene: the camera yaw must be finite"};
  if (!(options.perspective_distance_px >= 0) || !std::isfinite(options.perspective_distance_px)) {
    return Error{"scene: the camera distance must be a non-negative number of pixels, got " +
                 std::to_string(options.perspective_distance_px)};
  }

  const int joints = joint_count(options.body);
  const int head = index(Joint::head);
  const int left_ankle = index(Joint::left_ankle);
  const int right_ankle = index(Joint::right_ankle);

  // Every body joint is needed in every frame, and the ankles for the scale even when they are
  // not body joints.
  for (std::size_t f = 0; f < clip.size(); ++f) {
    for (const Joint j : {Joint::left_ankle, Joint::right_ankle}) {
      if (!finite(clip[f][index(j)])) {
        return Error{"scene: " + frame_joint(f, j) +
                     " is missing (NaN); the ankles set the subject's scale, even for the upper "
                     "body"};
      }
    }
    for (int j = 0; j < joints; ++j) {
      if (!finite(clip[f][j])) {
        return Error{"scene: " + frame_joint(f, static_cast<Joint>(j)) + " is missing (NaN)"};
      }
    }
  }

  // Scale: the tallest the subject is over the clip, head above the lower ankle, is 1.62 m.
  double height = -std::numeric_limits<double>::infinity();
  for (const Joints3& p : clip) {
    const double lower_ankle = std::min(p[left_ankle].y(), p[right_ankle].y());
    height = std::max(height, static_cast<double>(p[head].y()) - lower_ankle);
  }
  if (!(height > 0)) return Error{"scene: zero height: the head is never above the lower ankle"};
  const double px_per_unit = kHeadToAnkleM / kSubjectHeightM * kSubjectHeightPx / height;

  // Facing, from the first frame: the left-minus-right lines of the hips and shoulders, made
  // horizontal. With Y up and right-handed, a subject whose left is +X faces +Z, that is
  // facing = left x up.
  const Joints3& first = clip.front();
  const double min_line = 1e-6 * height;
  const Eigen::Vector3d left =
      horizontal_direction(first[index(Joint::left_shoulder)], first[index(Joint::right_shoulder)],
                           min_line) +
      horizontal_direction(first[index(Joint::left_hip)], first[index(Joint::right_hip)], min_line);
  if (left.norm() < 1e-6) {
    return Error{
        "scene: cannot tell which way the subject faces in the first frame: the "
        "shoulder and hip lines are vertical, missing, or opposed"};
  }
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d facing = left.cross(up).normalized();

  // Camera axes in clip coordinates. The camera sits on the facing side (its z axis, toward the
  // camera, is the facing direction), orbited by the yaw about the vertical; x = up x z keeps
  // the frame right-handed and puts the subject's left at +x, the image's right.
  const double yaw = options.yaw_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d cam_z(std::cos(yaw) * facing.x() + std::sin(yaw) * facing.z(), 0,
                              -std::sin(yaw) * facing.x() + std::cos(yaw) * facing.z());
  const Eigen::Vector3d cam_x = up.cross(cam_z);
  Eigen::Matrix3d cam_R_clip;
  cam_R_clip.row(0) = cam_x.transpose();
  cam_R_clip.row(1) = up.transpose();
  cam_R_clip.row(2) = cam_z.transpose();
  const Eigen::Matrix3d cam_S_clip = px_per_unit * cam_R_clip;

  // Clip frames in the camera frame, before placement; and the mean bounding-box centre.
  std::vector<Joints3d> cam(clip.size());
  std::vector<Eigen::Vector3d> centres(clip.size());
  Eigen::Vector3d centre_sum = Eigen::Vector3d::Zero();
  for (std::size_t f = 0; f < clip.size(); ++f) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (int j = 0; j < kJointCount; ++j) {
      if (j >= joints) {
        cam[f][j] = Eigen::Vector3d::Zero();
        continue;
      }
      cam[f][j] = cam_S_clip * clip[f][j].cast<double>();
      lo = lo.cwiseMin(cam[f][j]);
      hi = hi.cwiseMax(cam[f][j]);
    }
    centres[f] = 0.5 * (lo + hi);
    centre_sum += centres[f];
  }
  const Eigen::Vector3d image_centre(kImageWidth / 2.0, -kImageHeight / 2.0, 0.0);
  const Eigen::Vector3d shift = image_centre - centre_sum / static_cast<double>(clip.size());
  for (Joints3d& p : cam) {
    for (int j = 0; j < joints; ++j) p[j] += shift;
  }
  // The pinhole camera's distance from z = 0: the asked distance beyond the nearest centre.
  double distance = 0;
  if (options.perspective_distance_px > 0) {
    double nearest = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& c : centres) nearest = std::max(nearest, c.z() + shift.z());
    distance = options.perspective_distance_px + nearest;
    for (const Joints3d& p : cam)
      for (int j = 0; j < joints; ++j)
        if (!(p[j].z() < 0.9 * distance)) {
          return Error{"scene: the camera, " + std::to_string(options.perspective_distance_px) +
                       " px from the body, is too near: a joint comes within 10% of it"};
        }
  }

  // Resampling: output frame i at time i / fps, in clip frames s = i / (fps * frame_time).
  const double clip_frames_per_output = 1.0 / (options.fps * frame_time);
  const auto last = static_cast<double>(clip.size() - 1);
  const auto outputs =
      static_cast<std::size_t>(std::floor(last * options.fps * frame_time + kFrameSnap) + 1.0);

  Scene scene;
  scene.fps = options.fps;
  scene.mm_per_px = kMmPerPx;
  scene.camera_distance_px = distance;
  scene.source_frames = static_cast<int>(clip.size());
  scene.source_fps = 1.0 / frame_time;
  scene.truth.resize(outputs);
  scene.observed.resize(outputs);

  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> noise(0.0, options.noise_px > 0 ? options.noise_px : 1.0);
  const bool noisy = options.noise_px > 0;  // a zero std. dev. is outside the distribution's domain

  for (std::size_t i = 0; i < outputs; ++i) {
    const double s = std::min(static_cast<double>(i) * clip_frames_per_output, last);
    const double nearest = std::round(s);
    const bool on_frame = std::abs(s - nearest) <= kFrameSnap * std::max(1.0, s);
    const auto k = static_cast<std::size_t>(on_frame ? nearest : std::floor(s));
    const double w = on_frame ? 0.0 : s - std::floor(s);

    Joints3& truth = scene.truth[i];
    Joints2& observed = scene.observed[i];
    for (int j = 0; j < kJointCount; ++j) {
      if (j >= joints) {
        truth[j] = Eigen::Vector3f::Zero();
        observed[j] = Eigen::Vector2f::Zero();
        continue;
      }
      const Eigen::Vector3d p =
          on_frame ? cam[k][j] : Eigen::Vector3d((1.0 - w) * cam[k][j] + w * cam[k + 1][j]);
      truth[j] = p.cast<float>();
      double u = p.x();
      double v = -p.y();
      if (distance > 0) {
        const double enlarge = distance / (distance - p.z());
        u = image_centre.x() + (u - image_centre.x()) * enlarge;
        v = -image_centre.y() + (v + image_centre.y()) * enlarge;
      }
      if (noisy) {
        u += noise(rng);
        v += noise(rng);
      }
      observed[j] = Eigen::Vector2f(static_cast<float>(u), static_cast<float>(v));
    }
  }
  return scene;
}

}  // namespace mocap
