// The calibration pose: detection, link lengths, the known first pose (see calibration.h).
#include "mocap/firmware/calibration.h"

#include <algorithm>
#include <cmath>

#include "mocap/core/anthropometry.h"
#include "mocap/core/scene.h"

namespace mocap::firmware {
namespace {

constexpr int kMaxWindow = 1024;

Eigen::Vector2f at(const Joints2& p, Joint j) { return p[static_cast<std::size_t>(index(j))]; }

// A segment from a to b pointing along `dir` (unit, image axes) within ~25 degrees.
bool along(const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& dir) {
  const Eigen::Vector2f d = b - a;
  const float n = d.norm();
  return n > 1e-3f && d.dot(dir) / n > 0.9f;
}

float median(std::span<float> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

bool looks_like_calibration_pose(const Joints2& p, BodyKind body) {
  const Eigen::Vector2f right(1, 0), left(-1, 0), down(0, 1), up(0, -1);
  if (!along(at(p, Joint::neck), at(p, Joint::head), up)) return false;
  if (!along(at(p, Joint::neck), at(p, Joint::waist), down)) return false;
  // The subject's left is on the image's right when facing the camera.
  if (!along(at(p, Joint::left_shoulder), at(p, Joint::left_elbow), right) ||
      !along(at(p, Joint::left_elbow), at(p, Joint::left_wrist), right) ||
      !along(at(p, Joint::right_shoulder), at(p, Joint::right_elbow), left) ||
      !along(at(p, Joint::right_elbow), at(p, Joint::right_wrist), left))
    return false;
  if (body == BodyKind::full && (!along(at(p, Joint::left_hip), at(p, Joint::left_knee), down) ||
                                 !along(at(p, Joint::left_knee), at(p, Joint::left_ankle), down) ||
                                 !along(at(p, Joint::right_hip), at(p, Joint::right_knee), down) ||
                                 !along(at(p, Joint::right_knee), at(p, Joint::right_ankle), down)))
    return false;
  return true;
}

Calibration calibrate(std::span<const Joints2> window, BodyKind body, double dancer_height_m) {
  Calibration c;
  const int n = std::min(static_cast<int>(window.size()), kMaxWindow);
  c.window_frames = n;
  if (n == 0 || !looks_like_calibration_pose(window[0], body)) return c;
  std::array<bool, kMaxWindow> pose{};
  for (int f = 0; f < n; ++f) {
    pose[static_cast<std::size_t>(f)] =
        looks_like_calibration_pose(window[static_cast<std::size_t>(f)], body);
    c.pose_frames += pose[static_cast<std::size_t>(f)] ? 1 : 0;
  }
  if (c.pose_frames * 10 < n * 6) return c;

  const int links = link_count(body);
  const int joints = joint_count(body);
  std::array<float, kMaxWindow> values{};
  auto pose_values = [&](auto value_of) {
    int m = 0;
    for (int f = 0; f < n; ++f)
      if (pose[static_cast<std::size_t>(f)])
        values[static_cast<std::size_t>(m++)] = value_of(window[static_cast<std::size_t>(f)]);
    return median(std::span<float>(values.data(), static_cast<std::size_t>(m)));
  };
  for (int l = 0; l < links; ++l) {
    const Link& link = kLinks[static_cast<std::size_t>(l)];
    c.lengths.px[static_cast<std::size_t>(l)] = pose_values(
        [&](const Joints2& p) { return (at(p, link.child) - at(p, link.parent)).norm(); });
  }
  // Left and right are the same length in the model (anthropometry, and the decoder assumes so).
  auto pair = [&](int a, int b) {
    const float m = 0.5f * (c.lengths.px[static_cast<std::size_t>(a)] +
                            c.lengths.px[static_cast<std::size_t>(b)]);
    c.lengths.px[static_cast<std::size_t>(a)] = c.lengths.px[static_cast<std::size_t>(b)] = m;
  };
  pair(link::left_clavicle, link::right_clavicle);
  pair(link::left_upper_arm, link::right_upper_arm);
  pair(link::left_forearm, link::right_forearm);
  if (body == BodyKind::full) {
    pair(link::left_pelvis, link::right_pelvis);
    pair(link::left_thigh, link::right_thigh);
    pair(link::left_shank, link::right_shank);
  }

  // Held still: every joint near its median position.
  const float height_px = c.lengths.px[link::head] + c.lengths.px[link::torso] +
                          c.lengths.px[link::left_thigh] + c.lengths.px[link::left_shank];
  for (int j = 0; j < joints; ++j) {
    const auto jj = static_cast<Joint>(j);
    const float mu = pose_values([&](const Joints2& p) { return at(p, jj).x(); });
    const float mv = pose_values([&](const Joints2& p) { return at(p, jj).y(); });
    for (int f = 0; f < n; ++f)
      if (pose[static_cast<std::size_t>(f)] &&
          (at(window[static_cast<std::size_t>(f)], jj) - Eigen::Vector2f(mu, mv)).norm() >
              0.04f * height_px)
        return Calibration{false, {}, {}, 0, c.pose_frames, n};
  }

  // The first frame's pose with the calibrated lengths: directions from its 2D links, depth 0.
  const Joints2& first = window[0];
  c.initial_pose[static_cast<std::size_t>(index(Joint::neck))] =
      Eigen::Vector3f(at(first, Joint::neck).x(), -at(first, Joint::neck).y(), 0);
  for (int l = 0; l < links; ++l) {
    const Link& link = kLinks[static_cast<std::size_t>(l)];
    Eigen::Vector2f d = at(first, link.child) - at(first, link.parent);
    d = Eigen::Vector2f(d.x(), -d.y()).normalized() * c.lengths.px[static_cast<std::size_t>(l)];
    c.initial_pose[static_cast<std::size_t>(index(link.child))] =
        c.initial_pose[static_cast<std::size_t>(index(link.parent))] +
        Eigen::Vector3f(d.x(), d.y(), 0);
  }
  // Scale: standing, head to the lower ankle is kHeadToAnkleM of kSubjectHeightM; the upper body
  // uses the anthropometric share of head + torso.
  const auto y = [&c](Joint j) { return c.initial_pose[static_cast<std::size_t>(index(j))].y(); };
  const double extent_px = body == BodyKind::full ? y(Joint::head) - std::min(y(Joint::left_ankle),
                                                                              y(Joint::right_ankle))
                                                  : y(Joint::head) - y(Joint::waist);
  const double share = body == BodyKind::full ? kHeadToAnkleM / kSubjectHeightM
                                              : static_cast<double>(anthro::kHead + anthro::kTorso);
  if (!(extent_px > 1.0)) return Calibration{false, {}, {}, 0, c.pose_frames, n};
  c.metres_per_pixel = dancer_height_m * share / extent_px;
  c.calibrated = true;
  return c;
}

}  // namespace mocap::firmware
