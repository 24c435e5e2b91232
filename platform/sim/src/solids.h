// The dancer's body as solids (internal): round cones (capsules with two radii) and ellipsoids,
// sized from anthropometry, and their exact orthographic ray intersection.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "mocap/core/body_model.h"
#include "mocap/sim/dancer_renderer.h"

namespace mocap::sim::detail {

struct Solid {
  enum class Kind : std::uint8_t { round_cone, ellipsoid } kind = Kind::round_cone;
  BodyPart part = BodyPart::head;
  // Round cone: spheres of radius ra at a and rb at b, and the cone tangent to both.
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double ra = 0, rb = 0;
  // Ellipsoid: centre a; m maps a point's offset from the centre to the unit sphere.
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  // Bounding box in the image plane (x, y), inclusive.
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0, ztop = 0;
};

struct Hit {
  double z;                // depth of the front surface (toward the camera is larger)
  Eigen::Vector3d normal;  // unit, outward
};

Solid round_cone(BodyPart part, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra,
                 double rb);
// Axes: unit columns of `axes` (orthonormal), semi-axes along them.
Solid ellipsoid(BodyPart part, const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes,
                const Eigen::Vector3d& semi_axes);

// The front surface of `s` along the ray looking down -z through (x, y), if any.
bool intersect(const Solid& s, double x, double y, Hit& hit);

inline constexpr int kMaxSolids = kBodyPartCount;
struct Solids {
  std::array<Solid, kMaxSolids> items;
  int count = 0;
};

// The body of `pose` (image px) with sizes as shares of `height_px`, each part's times the
// magnification of the joints it joins (a pinhole camera's; all 1 for an orthographic one).
// Legs only when `legs`.
void build_solids(const Joints3& pose, double height_px, const Magnification& magnification,
                  bool legs, Solids& out);

// Bit (1 << BodyPart) of each solid a joint joins: the joint is visible where one of them is in
// front.
std::uint32_t joint_parts(Joint j);

}  // namespace mocap::sim::detail
