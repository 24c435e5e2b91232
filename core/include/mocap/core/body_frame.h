// The trunk's frame and frames carried along a limb, shared by the learned and the anatomical
// priors. No trigonometry, no allocation.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mocap {

// Right handed, unit: lateral toward the person's left, up along the trunk, forward = lateral x up
// (toward the camera for a person facing it; see body_forward() in constraints.h).
struct BodyFrame {
  Eigen::Vector3f lateral;
  Eigen::Vector3f up;
  Eigen::Vector3f forward;
  Eigen::Vector3f local(const Eigen::Vector3f& v) const {
    return {v.dot(lateral), v.dot(up), v.dot(forward)};
  }
};

// Below this sine between the lateral and up vectors the body's facing is undefined (~11.5 deg),
// the same bound as the hard constraints' frames.
inline constexpr float kMinBodyFrameSine = 0.2f;

// From a left-pointing lateral vector (left minus right shoulder or hip) and an up vector (neck
// minus waist); the lateral axis is made orthogonal to up. False if either is zero or they are
// within the sine bound of parallel.
bool make_body_frame(const Eigen::Vector3f& lateral, const Eigen::Vector3f& up, BodyFrame& f);

// A carried frame is undefined when the limb points straight up its parent frame; within 1 + cos
// of that (about 18 deg) carried() gives up.
inline constexpr float kMinCarry = 0.05f;

// `v` seen in frame `f` carried by the smallest rotation R that takes f's down direction onto
// `limb` (a swing: a hanging limb's frame is f itself): the coordinates in f of R^T v, with
// R^T v = v - w x v + w x (w x v) / (1 + c), w = down x limb_hat, c = down . limb_hat (Rodrigues
// without trigonometry). `carry` (optional) receives 1 + c in [0, 2]: how far the limb is from the
// singular direction. False if `limb` or `v` is zero or the limb is within kMinCarry of straight
// up.
bool carried(const BodyFrame& f, const Eigen::Vector3f& limb, const Eigen::Vector3f& v,
             Eigen::Vector3f& out, float* carry = nullptr);

}  // namespace mocap
