// Feasibility predicates on 3D poses: joint-angle limits (paper §4.2.2) and collisions between
// limb capsules (paper §4.2.3), for pruning candidate flip masks.
#pragma once

#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "mocap/core/body_model.h"

namespace mocap {

struct ConstraintContext {
  float height_px;  // body height in px (from height_from_lengths); <= 0: unknown scale
};

// One feasibility test on a pose (camera frame, px; see body_model.h).
//
// `links` is the bitmask of every link on the chains from the neck to each joint the predicate
// reads (bit i = kLinks[i]). The predicate reads no other joint, so its answer does not depend on
// any other link's depth sign, and it may be evaluated on a pose whose other links are not yet
// chosen. Each mask spans at most 8 links.
//
// `feasible` is a plain function: thread safe, allocates nothing, no trigonometry (dot products
// against precomputed cosines), a few dozen flops. Degenerate geometry gives "feasible": zero
// lengths, a torso frame that cannot be built (shoulder or hip line along the torso), a limb
// folded too little to have a bending direction, or an unknown scale (height_px <= 0) for
// collisions. A constraint never rejects a pose because of numerical noise.
struct BodyConstraint {
  const char* name;  // e.g. "left_elbow_flexion", "left_forearm_vs_torso"
  std::uint16_t links;
  bool (*feasible)(const Joints3& pose, const ConstraintContext& ctx);
};

// The joint limits of a body, then its collisions. Each returns static storage (a span valid for
// the program's lifetime). The full body's lists extend the upper body's.
std::span<const BodyConstraint> joint_limit_constraints(BodyKind body);
std::span<const BodyConstraint> collision_constraints(BodyKind body);

// --- Geometry the predicates are built from (public for tests and for other cost terms) ---------

// The person's forward direction (unit) from a lateral vector pointing to the person's LEFT
// (left_shoulder - right_shoulder, or left_hip - right_hip) and an up vector (neck - waist):
// forward = lateral x up. With x right, y up, z toward the camera, a person facing the camera has
// their left shoulder at +x, so forward = +x cross +y = +z, toward the camera. Returns zero if the
// two vectors are nearly parallel or zero, since then no frame can be built.
Eigen::Vector3f body_forward(const Eigen::Vector3f& lateral, const Eigen::Vector3f& up);

// Closest points of segments [p0, p1] and [q0, q1]: p0 + s (p1 - p0) and q0 + t (q1 - q0), with
// s, t in [0, 1]. Robust to zero-length segments (points) and parallel segments (Ericson,
// "Real-Time Collision Detection", 2005, §5.1.9).
struct SegmentClosest {
  float distance_sq;
  float s;
  float t;
};
SegmentClosest closest_between_segments(const Eigen::Vector3f& p0, const Eigen::Vector3f& p1,
                                        const Eigen::Vector3f& q0, const Eigen::Vector3f& q1);

// A capsule whose radius tapers linearly from ra at a to rb at b (a body part, for collisions).
struct Capsule {
  Eigen::Vector3f a;
  Eigen::Vector3f b;
  float ra;
  float rb;
};

}  // namespace mocap
