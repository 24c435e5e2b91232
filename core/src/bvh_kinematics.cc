// Forward kinematics of a BVH clip (bvh.h): every joint's position at a frame.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>

#include "mocap/core/bvh.h"

namespace mocap {
namespace bvh {
namespace {

// r = r * R_axis(degrees) in place, r a column-major 3x3. Written out by hand rather than as an
// Eigen product: it is the inner loop of every clip conversion, and unoptimised (Debug) Eigen
// products are ~50 times slower than this.
void post_rotate(double* r, int axis, double degrees) {
  const double a = degrees * (std::numbers::pi / 180.0);
  const double c = std::cos(a), s = std::sin(a);
  // Rotating about axis k mixes the other two columns p, q (cyclic order): p' = c p + s q,
  // q' = c q - s p.
  double* p = r + std::ptrdiff_t{3} * ((axis + 1) % 3);
  double* q = r + std::ptrdiff_t{3} * ((axis + 2) % 3);
  for (int i = 0; i < 3; ++i) {
    const double pv = p[i], qv = q[i];
    p[i] = c * pv + s * qv;
    q[i] = c * qv - s * pv;
  }
}

}  // namespace
}  // namespace bvh

void forward_kinematics(const BvhClip& clip, int frame, std::vector<Eigen::Vector3d>& world,
                        std::vector<Eigen::Matrix3d>& world_rotation) {
  const std::size_t n = clip.joints.size();
  if (world.size() != n) world.resize(n);
  if (world_rotation.size() != n) world_rotation.resize(n);
  // A clip from parse_bvh always passes these checks; a hand-built one might not, and reading
  // past `values` is worse than a NaN pose.
  bool valid = frame >= 0 && frame < clip.frames && clip.channel_count >= 0 &&
               clip.values.size() >= static_cast<std::size_t>(clip.frames) *
                                         static_cast<std::size_t>(clip.channel_count);
  for (std::size_t j = 0; j < n && valid; ++j) {
    const BvhJoint& joint = clip.joints[j];
    valid = joint.first_channel >= 0 &&
            static_cast<std::size_t>(joint.first_channel) + joint.channels.size() <=
                static_cast<std::size_t>(clip.channel_count);
  }
  if (!valid) {
    for (auto& p : world) p.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  const double* values = clip.frame_values(frame);
  for (std::size_t j = 0; j < n; ++j) {
    const BvhJoint& joint = clip.joints[j];
    const double* v = values + joint.first_channel;
    double t[3] = {joint.offset.x(), joint.offset.y(), joint.offset.z()};
    for (std::size_t k = 0; k < joint.channels.size(); ++k) {
      const auto c = static_cast<int>(joint.channels[k]);
      if (c <= static_cast<int>(BvhChannel::Zposition)) t[c] = v[k];
    }
    // world = parent_world * T * R1 * R2 * R3: translate in the parent's frame, then turn the
    // parent's rotation by each channel in the order listed. Parents precede children (file
    // order); a malformed parent index is treated as a root.
    double* r = world_rotation[j].data();
    const int parent = joint.parent;
    if (parent >= 0 && static_cast<std::size_t>(parent) < j) {
      const auto pj = static_cast<std::size_t>(parent);
      const double* pr = world_rotation[pj].data();
      for (int i = 0; i < 3; ++i) {
        world[j][i] = world[pj][i] + pr[i] * t[0] + pr[3 + i] * t[1] + pr[6 + i] * t[2];
      }
      std::copy(pr, pr + 9, r);
    } else {
      world[j] = Eigen::Vector3d(t[0], t[1], t[2]);
      world_rotation[j].setIdentity();
    }
    for (std::size_t k = 0; k < joint.channels.size(); ++k) {
      const auto c = static_cast<int>(joint.channels[k]);
      if (c >= static_cast<int>(BvhChannel::Xrotation)) {
        bvh::post_rotate(r, c - static_cast<int>(BvhChannel::Xrotation), v[k]);
      }
    }
  }
}

void forward_kinematics(const BvhClip& clip, int frame, std::vector<Eigen::Vector3d>& world) {
  std::vector<Eigen::Matrix3d> world_rotation;
  forward_kinematics(clip, frame, world, world_rotation);
}

}  // namespace mocap
