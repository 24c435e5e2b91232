// Scoring candidate poses against the image's occlusion cues (image_evidence.h): which part is
// in front where two parts overlap in the image.
#pragma once

#include <Eigen/Core>

#include "mocap/core/body_model.h"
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

}  // namespace mocap
