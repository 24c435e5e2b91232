// The simulated dancer's motion (see dancer_motion.h).
#include "mocap/platform/dancer_motion.h"

#include <algorithm>
#include <cmath>

#include "mocap/core/scene.h"
#include "mocap/core/scene_from_bvh.h"

namespace mocap::platform {
namespace {

// Facing the camera, arms straight out to the sides, legs straight down: every link in the
// image plane, so its 2D length is its true length. Centred in the image.
Joints3 make_t_pose(const LinkLengths& l, const std::array<float, kMaxLinks>& drop) {
  Joints3 p{};
  auto at = [&p](Joint j) -> Eigen::Vector3f& { return p[index(j)]; };
  auto len = [&l](int link) { return l.px[static_cast<std::size_t>(link)]; };
  at(Joint::neck) = {0, 0, 0};
  // A trunk link from `from`, sideways by `side` (+1 left, -1 right, 0 none), down by its drop.
  auto trunk = [&](Joint j, Joint from, int link_index, float side) {
    const float d = drop[static_cast<std::size_t>(link_index)];
    const float across = std::sqrt(std::max(0.0f, 1.0f - d * d));
    at(j) = at(from) + len(link_index) * Eigen::Vector3f(side * across, -d, 0);
  };
  at(Joint::head) = {0, len(link::head), 0};
  trunk(Joint::left_shoulder, Joint::neck, link::left_clavicle, 1);
  trunk(Joint::right_shoulder, Joint::neck, link::right_clavicle, -1);
  at(Joint::left_elbow) =
      at(Joint::left_shoulder) + Eigen::Vector3f(len(link::left_upper_arm), 0, 0);
  at(Joint::left_wrist) = at(Joint::left_elbow) + Eigen::Vector3f(len(link::left_forearm), 0, 0);
  at(Joint::right_elbow) =
      at(Joint::right_shoulder) - Eigen::Vector3f(len(link::right_upper_arm), 0, 0);
  at(Joint::right_wrist) = at(Joint::right_elbow) - Eigen::Vector3f(len(link::right_forearm), 0, 0);
  at(Joint::waist) = {0, -len(link::torso), 0};
  trunk(Joint::left_hip, Joint::waist, link::left_pelvis, 1);
  trunk(Joint::right_hip, Joint::waist, link::right_pelvis, -1);
  at(Joint::left_knee) = at(Joint::left_hip) - Eigen::Vector3f(0, len(link::left_thigh), 0);
  at(Joint::right_knee) = at(Joint::right_hip) - Eigen::Vector3f(0, len(link::right_thigh), 0);
  at(Joint::left_ankle) = at(Joint::left_knee) - Eigen::Vector3f(0, len(link::left_shank), 0);
  at(Joint::right_ankle) = at(Joint::right_knee) - Eigen::Vector3f(0, len(link::right_shank), 0);
  Eigen::Vector3f lo = p[0], hi = p[0];
  for (const auto& j : p) {
    lo = lo.cwiseMin(j);
    hi = hi.cwiseMax(j);
  }
  const Eigen::Vector3f centre(kImageWidth / 2.0f, -kImageHeight / 2.0f, 0.0f);
  const Eigen::Vector3f shift = centre - (lo + hi) / 2.0f;
  for (auto& j : p) j += Eigen::Vector3f(shift.x(), shift.y(), 0.0f);
  return p;
}

}  // namespace

Result<DancerMotion> DancerMotion::from_bvh(const std::string& bvh_text,
                                            const DancerMotionOptions& options) {
  SceneOptions scene_options;
  scene_options.body = BodyKind::full;
  scene_options.fps = options.fps;
  scene_options.noise_px = 0;
  BvhSceneOptions bvh_options;
  bvh_options.map = options.map;
  auto loaded = scene_from_bvh(bvh_text, scene_options, bvh_options);
  if (!loaded) return Error{loaded.error()};
  Scene* scene = &loaded->scene;
  if (scene->truth.size() < 2) return Error{"BVH: the clip is shorter than two camera frames"};

  DancerMotion d;
  d.options_ = options;
  d.frames_ = std::move(scene->truth);
  // Each link's length: the median over the clip (BVH bones are rigid; the median ignores the
  // odd frame where a mapped joint is not exactly at its bone's end).
  std::vector<float> lengths(d.frames_.size());
  for (int l = 0; l < kMaxLinks; ++l) {
    const auto& link = kLinks[static_cast<std::size_t>(l)];
    for (std::size_t f = 0; f < d.frames_.size(); ++f)
      lengths[f] = (d.frames_[f][index(link.child)] - d.frames_[f][index(link.parent)]).norm();
    std::nth_element(lengths.begin(), lengths.begin() + static_cast<long>(lengths.size() / 2),
                     lengths.end());
    d.lengths_.px[static_cast<std::size_t>(l)] = lengths[lengths.size() / 2];
  }
  // How far each clavicle and pelvis link points down in the clip (median share of its length),
  // so that the calibration pose stands as tall as the dancer does.
  std::array<float, kMaxLinks> drop{};
  for (const int l :
       {link::left_clavicle, link::right_clavicle, link::left_pelvis, link::right_pelvis}) {
    const auto& link = kLinks[static_cast<std::size_t>(l)];
    for (std::size_t f = 0; f < d.frames_.size(); ++f) {
      const Eigen::Vector3f v = d.frames_[f][index(link.child)] - d.frames_[f][index(link.parent)];
      lengths[f] = v.norm() > 1e-6f ? std::clamp(-v.y() / v.norm(), -0.9f, 0.9f) : 0.0f;
    }
    std::nth_element(lengths.begin(), lengths.begin() + static_cast<long>(lengths.size() / 2),
                     lengths.end());
    drop[static_cast<std::size_t>(l)] = lengths[lengths.size() / 2];
  }
  d.t_pose_ = make_t_pose(d.lengths_, drop);
  return d;
}

void DancerMotion::set_calibration_times(std::vector<std::int64_t> times_ns) {
  std::sort(times_ns.begin(), times_ns.end());
  holds_ = std::move(times_ns);
}

double DancerMotion::clip_time(std::int64_t t_ns, double& since_hold_end_s, bool& in_hold) const {
  const double t = static_cast<double>(t_ns) * 1e-9;
  double paused = 0;
  double covered_until = -1e300;  // end of the merged holds so far
  in_hold = false;
  since_hold_end_s = 1e300;
  for (const std::int64_t h_ns : holds_) {
    const double h = static_cast<double>(h_ns) * 1e-9;
    if (h > t) break;
    const double start = std::max(h, covered_until);
    const double end = h + options_.calibration_s;
    if (end > start) paused += std::min(end, t) - start;
    covered_until = std::max(covered_until, end);
  }
  if (covered_until > t)
    in_hold = true;
  else
    since_hold_end_s = t - covered_until;
  return t - paused;
}

bool DancerMotion::calibrating_at(std::int64_t t_ns) const {
  double since = 0;
  bool in_hold = false;
  clip_time(t_ns, since, in_hold);
  return in_hold;
}

Joints3 DancerMotion::pose_at(std::int64_t t_ns) const {
  double since = 0;
  bool in_hold = false;
  const double ct = clip_time(t_ns, since, in_hold);
  if (in_hold) return t_pose_;
  // The clip loops, so that an hour-long run has a dancer all along.
  const auto n = static_cast<double>(frames_.size());
  const double x = std::fmod(std::max(ct, 0.0) * options_.fps, n);
  const auto i = static_cast<std::size_t>(x);
  const std::size_t k = (i + 1) % frames_.size();
  const auto w = static_cast<float>(x - static_cast<double>(i));
  Joints3 p{};
  for (std::size_t j = 0; j < p.size(); ++j) p[j] = (1 - w) * frames_[i][j] + w * frames_[k][j];
  if (since < options_.blend_s) {
    const auto b = static_cast<float>(since / options_.blend_s);
    for (std::size_t j = 0; j < p.size(); ++j) p[j] = (1 - b) * t_pose_[j] + b * p[j];
  }
  return p;
}

}  // namespace mocap::platform
