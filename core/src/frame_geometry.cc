// Link vectors, depth offsets and flip-mask poses of one frame.
#include "mocap/core/frame_geometry.h"

#include <algorithm>
#include <cmath>

#include "mocap/core/anthropometry.h"

namespace mocap {

FrameGeometry make_geometry(const Joints2& px, const LinkLengths& lengths,
                            const GeometryOptions& options) {
  FrameGeometry g;
  g.neck_px = px[index(Joint::neck)];
  g.height_px = height_from_lengths(lengths, options.body);
  const int links = link_count(options.body);
  for (int l = 0; l < links; ++l) {
    const Link& k = kLinks[l];
    const Eigen::Vector2f d = px[index(k.child)] - px[index(k.parent)];
    g.d2[l] = Eigen::Vector2f(d.x(), -d.y());  // image v points down, camera y up
    const float length = lengths.px[l];
    const float projected_sq = d.squaredNorm();
    const float dz_sq = length * length - projected_sq;
    g.dz[l] = g.dz_seen[l] = dz_sq > 0 ? std::sqrt(dz_sq) : 0.0f;
    const float resolution =
        options.resolution_share() * std::sqrt(2.0f * length * std::max(options.noise_px, 0.0f));
    const float threshold = std::max(options.plane_fraction * length, resolution);
    if (g.dz[l] > threshold) {
      g.two_state_mask = static_cast<std::uint16_t>(g.two_state_mask | 1U << l);
    } else {
      // The sign is unknowable here; 0 has the same expected error as a guessed sign (|dz|)
      // with none of its variance.
      g.dz[l] = 0.0f;
    }
  }
  return g;
}

namespace {

Joints3 chain(const FrameGeometry& g, FlipMask mask, BodyKind body,
              const std::array<float, kMaxLinks>& dz) {
  Joints3 pose{};
  pose.fill(Eigen::Vector3f::Zero());
  pose[index(Joint::neck)] = Eigen::Vector3f(g.neck_px.x(), -g.neck_px.y(), 0.0f);
  const int links = link_count(body);
  for (int l = 0; l < links; ++l) {  // parents come before children
    const Link& k = kLinks[l];
    const float z = (mask >> l & 1U) ? dz[l] : -dz[l];
    pose[index(k.child)] = pose[index(k.parent)] + Eigen::Vector3f(g.d2[l].x(), g.d2[l].y(), z);
  }
  return pose;
}

}  // namespace

Joints3 pose_from_mask(const FrameGeometry& g, FlipMask mask, BodyKind body) {
  return chain(g, mask, body, g.dz);
}

Joints3 pose_from_signs(const FrameGeometry& g, FlipMask signs, BodyKind body) {
  return chain(g, signs, body, g.dz_seen);
}

Joints3 pose_from_depths(const FrameGeometry& g, const std::array<float, kMaxLinks>& dz,
                         BodyKind body) {
  return chain(g, static_cast<FlipMask>((1U << kMaxLinks) - 1), body, dz);
}

FlipMask mask_from_pose(const Joints3& pose, BodyKind body) {
  FlipMask mask = 0;
  const int links = link_count(body);
  for (int l = 0; l < links; ++l) {
    if (pose[index(kLinks[l].child)].z() > pose[index(kLinks[l].parent)].z())
      mask = static_cast<FlipMask>(mask | 1U << l);
  }
  return mask;
}

}  // namespace mocap
