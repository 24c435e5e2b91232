// One frame's links as the reconstruction sees them: the 2D link vectors and the unsigned depth
// offset that a known link length leaves for each (paper §4.1).
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "mocap/core/body_model.h"

namespace mocap {

struct LinkLengths {
  std::array<float, kMaxLinks> px{};  // true 3D length of each link, image pixels
};

struct FrameGeometry {
  Eigen::Vector2f neck_px{0, 0};  // the root, in image pixels
  float height_px = 0;            // body height implied by the link lengths (anthropometry), px
  std::array<Eigen::Vector2f, kMaxLinks> d2{};  // child - parent in the camera frame (x, y), px
  // |depth offset| the decoder works with: sqrt(L^2 - l^2), or 0 for one-state links.
  std::array<float, kMaxLinks> dz{};
  // |depth offset| as seen, for every link: sqrt(L^2 - l^2), 0 only if l >= L (the clamp).
  std::array<float, kMaxLinks> dz_seen{};
  // Links whose offset is below the plane threshold have one state (dz = 0, sign meaningless);
  // bit l set = link l has two distinct candidate signs in this frame.
  std::uint16_t two_state_mask = 0;
};

// Bit l of a flip mask set = link l's child is nearer the camera than its parent (+dz).
using FlipMask = std::uint16_t;

// Options for turning 2D joints into a FrameGeometry.
struct GeometryOptions {
  BodyKind body = BodyKind::upper;
  // A link whose depth offset is below this share of its length is treated as lying in the image
  // plane: its two signs give nearly the same pose, so it gets one state.
  float plane_fraction = 0.0f;
  // Expected 2D joint noise (px). Below |dz| ~ sqrt(2 L sigma) the 2D length carries no depth
  // (a 1 px error in l moves dz by L / dz px), so such links get one state too.
  float noise_px = 1.0f;
  // That depth, sqrt(2 L sigma), is scaled by a share (per body) before it is compared. Below 1
  // the search decides the signs of links nearer the plane too, where the 2D length says little
  // but the learned prior still does. Chosen on training clips only (scripts/reacquire-sweep
  // --extra '--resolution R'). Upper body (re-acquisition 128 nats, prior weight 32, the
  // defaults then): R = 1, 0.75, 0.5, 0.25, 0 gave +0.011 to +0.015 at 0.5 and no more below it
  // (33 -> 57 us a frame). Full body (--reacquire 1024 --weights 64, the defaults now), flip
  // accuracy init none / truth: R = 1 0.798 / 0.826, 0.75 0.803 / 0.837, 0.6 0.807 / 0.837,
  // 0.5 0.811 / 0.838, 0.4 0.811 / 0.836, 0.3 0.811 / 0.835, while its nodes grow 4,806 ->
  // 9,222 -> 11,334 -> 12,858 (R = 1 to 0.5) and its decode 380 -> 630 -> 750 -> 830 us a frame
  // (mocap bench). So 0.5, as for the upper body: the best on training, and inside the full
  // body's 1 ms (1,000 frames/s) on a quiet core, 10% dearer than 0.6 side by side
  // (docs/PERFORMANCE.md has the runs, and the loaded ones above 1 ms).
  // Without a prior it did not help (docs/ACCURACY.md, "Failed").
  float resolution_share_upper = 0.5f;
  float resolution_share_full = 0.5f;
  float resolution_share() const {
    return body == BodyKind::upper ? resolution_share_upper : resolution_share_full;
  }
  void set_resolution_share(float share) { resolution_share_upper = resolution_share_full = share; }
};

// Computes the frame's link vectors and depth offsets. A projection longer than the link (noise,
// or a length not yet seen in full) gives dz = 0: the link lies in the image plane.
FrameGeometry make_geometry(const Joints2& px, const LinkLengths& lengths,
                            const GeometryOptions& options);

// The 3D pose of a flip mask as the decoder sees it: camera frame, pixels, neck at (u, -v, 0).
// One-state links lie in the image plane (dz = 0), whatever their bit.
Joints3 pose_from_mask(const FrameGeometry& g, FlipMask mask, BodyKind body);

// The 3D pose with every link at its seen depth offset (dz_seen) and the sign its bit gives: what
// a reconstruction outputs once it has decided the signs of one-state links too.
Joints3 pose_from_signs(const FrameGeometry& g, FlipMask signs, BodyKind body);

// The 3D pose with each link at the given signed depth offset (px).
Joints3 pose_from_depths(const FrameGeometry& g, const std::array<float, kMaxLinks>& dz,
                         BodyKind body);

// The signed depth offset of link l under a mask.
inline float signed_dz(const FrameGeometry& g, FlipMask mask, int l) {
  return (mask >> l & 1U) ? g.dz[l] : -g.dz[l];
}

// The mask of a known 3D pose: bit l set where link l's child is nearer the camera.
FlipMask mask_from_pose(const Joints3& pose, BodyKind body);

}  // namespace mocap
