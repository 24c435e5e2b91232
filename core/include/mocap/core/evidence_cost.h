// Scoring candidate poses against the image's depth cues (image_evidence.h): which part is in
// front where two parts overlap in the image, and how far nearer a part is from its image size.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "mocap/core/body_model.h"
#include "mocap/core/frame_geometry.h"
#include "mocap/core/image_evidence.h"

namespace mocap {

// Depth (z, camera frame px, + toward the camera) of link `l` of `pose` at image point `at_px`
// (u right, v down). A limb is its segment: z at the point of the segment nearest `at` in the
// image. The torso link (neck-waist) stands for the torso's front: the plane through both
// shoulders and the waist, evaluated at `at` (the segment if the three points are in a line).
float link_depth_at(const Joints3& pose, int l, const Eigen::Vector2f& at_px);

// Negative log-likelihood (nats) of the cues given the pose: for each cue,
// -log(c sigmoid(d / s) + (1 - c) sigmoid(-d / s)) with d = depth(front) - depth(back) at the
// cue's point, c its confidence and s `softness_px`. Cues naming links outside `body` are
// ignored. Allocates nothing.
float occlusion_cost(const Joints3& pose, const ImageEvidence& evidence, BodyKind body,
                     float softness_px);

// The scale cues (image_evidence.h) as a cost on a frame's flip masks. A cue measures
// d = z(joint) - z(reference), which is a signed sum of the depth offsets of the links between
// the two joints; the candidate gives the signs of those that are two-state and their offsets,
// and a one-state link (its sign is not the search's) adds +-dz_seen with either sign equally
// likely, so the likelihood is averaged over those: without that, its offset counted as 0 would
// bias every candidate alike, and a heavily weighted cue would "correct" the bias by flipping
// another link. Per cue and sign combination: -log(mean exp(-(d - depth)^2 / (2 sigma^2)) +
// kScaleOutlier) + log(1 + kScaleOutlier), an outlier floor for a part half hidden or changing
// shape, so a cue costs 0 where the pose agrees and at most about 4.6 nats. Tabulated per frame
// over the signs of each cue's links (at most 2^7 entries), so a candidate costs a lookup per
// cue. Fixed memory. Cues naming joints outside the body, or not finite, are ignored.
inline constexpr float kScaleOutlier = 0.01f;

class ScaleCueCost {
 public:
  static constexpr int kMaxPathLinks = 7;  // wrist to the other side's ankle

  // `length_sigma_px`: the std. dev. of a 2D link length (sqrt(2) x the joints' noise). The
  // candidate's predicted d carries that noise through each offset, dz = sqrt(L^2 - l^2), by
  // l / dz (bounded near the plane); its variance adds to the cue's own.
  void prepare(const FrameGeometry& g, const ImageEvidence& evidence, BodyKind body,
               float length_sigma_px = 0.0f);
  float cost(FlipMask mask) const;
  int cues() const { return cues_; }

 private:
  struct Cue {
    std::array<std::int8_t, kMaxPathLinks> links{};  // the two-state links, table index bits
    int count = 0;
    std::array<float, 1 << kMaxPathLinks> table{};
  };
  std::array<Cue, kMaxScaleCues> cue_{};
  int cues_ = 0;
};

}  // namespace mocap
