// The calibration pose: detection, link lengths, the first pose and scale (see calibration.h).
#include "mocap/core/calibration.h"

#include <algorithm>
#include <cmath>

#include "mocap/core/anthropometry.h"
#include "mocap/core/link_lengths.h"
#include "mocap/core/scene.h"

namespace mocap {
namespace {

constexpr int kMaxWindow = 1024;
// Held still: every joint within this share of the body height of its median position.
constexpr float kStillShare = 0.04f;
// The pose must be held from within the window's first fifth (0.2 s of the usual 1 s): the
// first frame or two after the dancer moves into it are the tracker catching up.
constexpr float kLatestStartShare = 0.2f;

Eigen::Vector2f at(const Joints2& p, Joint j) { return p[index(j)]; }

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

// Not calibrated: what the decision saw, nothing more.
Calibration not_calibrated(int held, int window_frames, int first) {
  Calibration c;
  c.pose_frames = held;
  c.window_frames = window_frames;
  c.first_pose_frame = first;
  return c;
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
  if (n == 0) return c;
  const auto frame = [&window](int f) -> const Joints2& {
    return window[static_cast<std::size_t>(f)];
  };
  std::array<bool, kMaxWindow> pose{};
  int looks = 0;
  for (int f = 0; f < n; ++f) {
    pose[static_cast<std::size_t>(f)] = looks_like_calibration_pose(frame(f), body);
    looks += pose[static_cast<std::size_t>(f)] ? 1 : 0;
  }
  c.pose_frames = looks;
  if (looks * 10 < n * 6) return c;

  const int links = link_count(body);
  const int joints = joint_count(body);
  std::array<float, kMaxWindow> values{};
  auto pose_values = [&](auto value_of) {
    int m = 0;
    for (int f = 0; f < n; ++f)
      if (pose[static_cast<std::size_t>(f)])
        values[static_cast<std::size_t>(m++)] = value_of(frame(f));
    return median(std::span<float>(values.data(), static_cast<std::size_t>(m)));
  };
  auto measure_lengths = [&] {
    for (int l = 0; l < links; ++l) {
      const Link& link = kLinks[static_cast<std::size_t>(l)];
      c.lengths.px[static_cast<std::size_t>(l)] = pose_values(
          [&](const Joints2& p) { return (at(p, link.child) - at(p, link.parent)).norm(); });
    }
  };
  measure_lengths();

  // Held still: the frames with every joint near its median position. Frames that look like the
  // pose but are not there yet (the tracker settling after the dancer moved into it) drop out.
  const float height_px = c.lengths.px[link::head] + c.lengths.px[link::torso] +
                          c.lengths.px[link::left_thigh] + c.lengths.px[link::left_shank];
  Joints2 centre{};
  for (int j = 0; j < joints; ++j) {
    const auto jj = static_cast<Joint>(j);
    centre[static_cast<std::size_t>(j)] = {
        pose_values([&](const Joints2& p) { return at(p, jj).x(); }),
        pose_values([&](const Joints2& p) { return at(p, jj).y(); })};
  }
  int held = 0, first = -1;
  for (int f = 0; f < n; ++f) {
    bool still = pose[static_cast<std::size_t>(f)];
    for (int j = 0; still && j < joints; ++j)
      still = (at(frame(f), static_cast<Joint>(j)) - centre[static_cast<std::size_t>(j)]).norm() <=
              kStillShare * height_px;
    pose[static_cast<std::size_t>(f)] = still;
    if (still && first < 0) first = f;
    held += still ? 1 : 0;
  }
  c.pose_frames = held;
  c.first_pose_frame = first;
  if (held * 10 < n * 6 || first < 0 ||
      static_cast<float>(first) > kLatestStartShare * static_cast<float>(n))
    return not_calibrated(held, n, first);
  measure_lengths();  // over the held frames only
  if (body == BodyKind::full) {
    c.floor_row = pose_values([](const Joints2& p) {
      return std::max(at(p, Joint::left_ankle).y(), at(p, Joint::right_ankle).y());
    });
  }
  // Left and right are the same length in the model (anthropometry, and the decoder assumes so).
  average_left_right(c.lengths, body);

  // The pose with the calibrated lengths: directions from the first held frame's 2D links, every
  // depth 0 (in the image plane); its height gives the scale.
  const Joints2& start = frame(first);
  c.initial_pose[index(Joint::neck)] =
      Eigen::Vector3f(at(start, Joint::neck).x(), -at(start, Joint::neck).y(), 0);
  for (int l = 0; l < links; ++l) {
    const Link& link = kLinks[static_cast<std::size_t>(l)];
    Eigen::Vector2f d = at(start, link.child) - at(start, link.parent);
    d = Eigen::Vector2f(d.x(), -d.y()).normalized() * c.lengths.px[static_cast<std::size_t>(l)];
    c.initial_pose[index(link.child)] =
        c.initial_pose[index(link.parent)] + Eigen::Vector3f(d.x(), d.y(), 0);
  }
  // Scale: standing, head to the lower ankle is kHeadToAnkleM of kSubjectHeightM; the upper body
  // uses the anthropometric share of head + torso.
  const auto y = [&c](Joint j) { return c.initial_pose[index(j)].y(); };
  const double extent_px = body == BodyKind::full ? y(Joint::head) - std::min(y(Joint::left_ankle),
                                                                              y(Joint::right_ankle))
                                                  : y(Joint::head) - y(Joint::waist);
  const double share = body == BodyKind::full ? kHeadToAnkleM / kSubjectHeightM
                                              : static_cast<double>(anthro::kHead + anthro::kTorso);
  if (!(extent_px > 1.0)) return not_calibrated(held, n, first);
  c.metres_per_pixel = dancer_height_m * share / extent_px;
  c.calibrated = true;
  return c;
}

}  // namespace mocap
