// Body solids: sizes (core/anthropometry.h shares of height) and the ray intersections.
#include "solids.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "mocap/core/anthropometry.h"

namespace mocap::sim::detail {

namespace {
using Eigen::Vector3d;

Vector3d at(const Joints3& p, Joint j) { return p[index(j)].cast<double>(); }

Vector3d unit_or(const Vector3d& v, const Vector3d& fallback) {
  const double n = v.norm();
  return n > 1e-9 ? Vector3d(v / n) : fallback;
}

// Orthonormal frame with `up` exact and `side` made perpendicular to it; columns side, up, front.
Eigen::Matrix3d body_axes(const Vector3d& up, const Vector3d& side_hint) {
  Vector3d side = side_hint - side_hint.dot(up) * up;
  side = unit_or(side, unit_or(Vector3d::UnitX() - up.x() * up, Vector3d::UnitZ()));
  Eigen::Matrix3d axes;
  axes.col(0) = side;
  axes.col(1) = up;
  axes.col(2) = side.cross(up);
  return axes;
}
}  // namespace

Solid round_cone(BodyPart part, const Vector3d& a, const Vector3d& b, double ra, double rb) {
  Solid s;
  s.kind = Solid::Kind::round_cone;
  s.part = part;
  s.a = a;
  s.b = b;
  s.ra = ra;
  s.rb = rb;
  s.x0 = std::min(a.x() - ra, b.x() - rb);
  s.x1 = std::max(a.x() + ra, b.x() + rb);
  s.y0 = std::min(a.y() - ra, b.y() - rb);
  s.y1 = std::max(a.y() + ra, b.y() + rb);
  s.ztop = std::max(a.z() + ra, b.z() + rb) + 1;
  return s;
}

Solid ellipsoid(BodyPart part, const Vector3d& centre, const Eigen::Matrix3d& axes,
                const Vector3d& semi_axes) {
  Solid s;
  s.kind = Solid::Kind::ellipsoid;
  s.part = part;
  s.a = centre;
  s.m = semi_axes.cwiseInverse().asDiagonal() * axes.transpose();
  // Half-extent along world axis i: the norm of row i of axes * diag(semi_axes).
  const Eigen::Matrix3d scaled = axes * semi_axes.asDiagonal();
  const Vector3d half(scaled.row(0).norm(), scaled.row(1).norm(), scaled.row(2).norm());
  s.x0 = centre.x() - half.x();
  s.x1 = centre.x() + half.x();
  s.y0 = centre.y() - half.y();
  s.y1 = centre.y() + half.y();
  s.ztop = centre.z() + half.z() + 1;
  return s;
}

namespace {
// Sphere of radius r at c, ray (x, y, ztop) - t z.
bool sphere_hit(const Vector3d& c, double r, double x, double y, double ztop, Hit& hit) {
  const double dx = x - c.x(), dy = y - c.y();
  const double h = r * r - dx * dx - dy * dy;
  if (h < 0) return false;
  const double dz = std::sqrt(h);
  if (ztop - (c.z() + dz) < 0) return false;
  hit.z = c.z() + dz;
  hit.normal = Vector3d(dx, dy, dz) / r;
  return true;
}

// Round cone, after Inigo Quilez's analytic ray / rounded cone intersection (iquilezles.org,
// "intersectors"), with the ray direction fixed to -z.
bool round_cone_hit(const Solid& s, double x, double y, Hit& hit) {
  const Vector3d ba = s.b - s.a;
  const Vector3d oa(x - s.a.x(), y - s.a.y(), s.ztop - s.a.z());
  const double rr = s.ra - s.rb;
  const double m0 = ba.squaredNorm();
  const double d2 = m0 - rr * rr;
  if (d2 <= 1e-9 * std::max(1.0, m0)) {  // one sphere holds the other
    return s.ra >= s.rb ? sphere_hit(s.a, s.ra, x, y, s.ztop, hit)
                        : sphere_hit(s.b, s.rb, x, y, s.ztop, hit);
  }
  const double m1 = ba.dot(oa);
  const double m2 = -ba.z();
  const double m3 = -oa.z();
  const double m5 = oa.squaredNorm();
  const double k2 = d2 - m2 * m2;
  const double k1 = d2 * m3 - m1 * m2 + m2 * rr * s.ra;
  const double k0 = d2 * m5 - m1 * m1 + m1 * rr * s.ra * 2.0 - m0 * s.ra * s.ra;
  // The front surface is the nearest of: the cone's two roots (the infinite double cone has two
  // nappes; keep a root only where it touches the tangent band between the spheres) and the two
  // end spheres. Every candidate lies on or inside the solid, so the nearest is the surface.
  bool found = false;
  Hit best{-std::numeric_limits<double>::infinity(), Vector3d::UnitZ()};
  auto body = [&](double t) {
    const double band = m1 - s.ra * rr + t * m2;
    if (!(band > 0 && band < d2) || !(s.ztop - t > best.z)) return;
    const Vector3d p = oa - Vector3d(0, 0, t);
    best.z = s.ztop - t;
    best.normal = (d2 * p - ba * band).normalized();
    found = true;
  };
  const double h = k1 * k1 - k0 * k2;
  if (std::abs(k2) > 1e-12 * d2) {
    if (h >= 0) {
      const double root = std::sqrt(h);
      body((-root - k1) / k2);
      body((root - k1) / k2);
    }
  } else if (std::abs(k1) > 0) {
    body(-k0 / (2 * k1));
  }
  Hit cap{};
  if (sphere_hit(s.a, s.ra, x, y, s.ztop, cap) && cap.z > best.z) best = cap, found = true;
  if (sphere_hit(s.b, s.rb, x, y, s.ztop, cap) && cap.z > best.z) best = cap, found = true;
  if (!found) return false;
  hit = best;
  return true;
}

bool ellipsoid_hit(const Solid& s, double x, double y, Hit& hit) {
  const Vector3d q0 = s.m * Vector3d(x - s.a.x(), y - s.a.y(), s.ztop - s.a.z());
  const Vector3d w = -s.m.col(2);
  const double a = w.squaredNorm(), b = q0.dot(w), c = q0.squaredNorm() - 1;
  const double h = b * b - a * c;
  if (h < 0) return false;
  const double t = (-b - std::sqrt(h)) / a;
  hit.z = s.ztop - t;
  hit.normal = (s.m.transpose() * (q0 + t * w)).normalized();
  return true;
}
}  // namespace

bool intersect(const Solid& s, double x, double y, Hit& hit) {
  if (x < s.x0 || x > s.x1 || y < s.y0 || y > s.y1) return false;
  return s.kind == Solid::Kind::round_cone ? round_cone_hit(s, x, y, hit)
                                           : ellipsoid_hit(s, x, y, hit);
}

void build_solids(const Joints3& pose, double height_px, const Magnification& magnification,
                  bool legs, Solids& out) {
  // The body height at a joint's depth.
  const auto H = [&](Joint j) { return height_px * static_cast<double>(magnification[index(j)]); };
  const CapsuleRadii& r = kCapsuleRadii;
  out.count = 0;
  auto add = [&out](const Solid& s) { out.items[out.count++] = s; };

  const Vector3d head = at(pose, Joint::head), neck = at(pose, Joint::neck);
  const Vector3d ls = at(pose, Joint::left_shoulder), rs = at(pose, Joint::right_shoulder);
  const Vector3d waist = at(pose, Joint::waist);
  const Vector3d shoulder_line = ls - rs;

  // Head: an ellipsoid half the head's height (chin to top) tall, its top at the head joint
  // (slightly above, so the joint's own pixel is on the head).
  const Vector3d head_up = unit_or(head - neck, Vector3d::UnitY());
  const Eigen::Matrix3d head_axes = body_axes(head_up, shoulder_line);
  const double head_half_height = r.head_centre_below_top * H(Joint::head);
  const Vector3d head_centre = head - head_up * head_half_height;
  add(ellipsoid(BodyPart::head, head_centre, head_axes,
                Vector3d(r.head * H(Joint::head), head_half_height * 1.06,
                         ansur::kHeadLength / 2 / ansur::kStature * H(Joint::head))));
  // Neck: ANSUR neck circumference ~ 380 mm.
  add(round_cone(BodyPart::neck, neck, head_centre, 0.033 * H(Joint::neck),
                 0.033 * H(Joint::head)));

  // Torso: a chest and an abdomen ellipsoid along neck -> waist, as wide as the shoulders.
  const Vector3d torso = neck - waist;
  const double torso_len = torso.norm();
  const Vector3d up = unit_or(torso, Vector3d::UnitY());
  const Eigen::Matrix3d torso_axes = body_axes(up, shoulder_line);
  const double clavicle = 0.5 * ((ls - neck).norm() + (rs - neck).norm());
  const double chest_half_width = std::max(0.09 * H(Joint::neck), 0.85 * clavicle);
  const double depth = r.torso * H(Joint::waist);
  add(ellipsoid(BodyPart::chest, neck - up * (0.36 * torso_len), torso_axes,
                Vector3d(chest_half_width, 0.5 * torso_len, depth)));
  const Vector3d lh = at(pose, Joint::left_hip), rh = at(pose, Joint::right_hip);
  const double hip_half_width = legs ? 0.5 * (lh - rh).norm() : 0.0;
  const double abdomen_half_width = std::max(0.85 * chest_half_width, 1.25 * hip_half_width);
  const Eigen::Matrix3d pelvis_axes = legs ? body_axes(up, lh - rh) : torso_axes;
  const double abdomen_half_height = 0.42 * torso_len, abdomen_rise = 0.25 * torso_len;
  add(ellipsoid(BodyPart::abdomen, waist + up * abdomen_rise, pelvis_axes,
                Vector3d(abdomen_half_width, abdomen_half_height, 0.92 * depth)));
  // Belt: a flat band round the abdomen at the waist joint, a little proud of the dress.
  const double fall = abdomen_rise / abdomen_half_height;
  const double section = std::sqrt(std::max(0.0, 1 - fall * fall));
  add(ellipsoid(BodyPart::belt, waist, pelvis_axes,
                Vector3d(1.07 * section * abdomen_half_width, 0.028 * H(Joint::waist),
                         1.12 * section * 0.92 * depth)));

  // Arms: costume sleeves to the elbow, bare forearms and hands.
  const struct {
    Joint shoulder, elbow, wrist;
    BodyPart clavicle, upper, fore, hand;
  } arms[2] = {
      {Joint::left_shoulder, Joint::left_elbow, Joint::left_wrist, BodyPart::clavicle_left,
       BodyPart::upper_arm_left, BodyPart::forearm_left, BodyPart::hand_left},
      {Joint::right_shoulder, Joint::right_elbow, Joint::right_wrist, BodyPart::clavicle_right,
       BodyPart::upper_arm_right, BodyPart::forearm_right, BodyPart::hand_right},
  };
  for (const auto& arm : arms) {
    const Vector3d s = at(pose, arm.shoulder), e = at(pose, arm.elbow), w = at(pose, arm.wrist);
    add(round_cone(arm.clavicle, neck, s, 1.15 * r.upper_arm * H(Joint::neck),
                   r.upper_arm * H(arm.shoulder)));
    add(round_cone(arm.upper, s, e, r.upper_arm * H(arm.shoulder),
                   1.05 * r.forearm_elbow * H(arm.elbow)));
    add(round_cone(arm.fore, e, w, r.forearm_elbow * H(arm.elbow), r.forearm_wrist * H(arm.wrist)));
    // Hand: about 0.108 H long (Winter Fig. 4.1), palm centre ~0.05 H past the wrist.
    const Vector3d along = unit_or(w - e, -Vector3d::UnitY());
    const double hand = H(arm.wrist);
    add(round_cone(arm.hand, w + along * (0.02 * hand), w + along * (0.07 * hand), 0.024 * hand,
                   0.02 * hand));
  }

  if (!legs) return;
  // Legs: costume (the dancer's trousers) to the ankle, bare feet pointing the way she faces.
  const Vector3d facing = unit_or(
      Vector3d((lh - rh).cross(Vector3d::UnitY()).x(), 0, (lh - rh).cross(Vector3d::UnitY()).z()),
      Vector3d::UnitZ());
  const struct {
    Joint hip, knee, ankle;
    BodyPart thigh, shank, foot;
  } leg_parts[2] = {
      {Joint::left_hip, Joint::left_knee, Joint::left_ankle, BodyPart::thigh_left,
       BodyPart::shank_left, BodyPart::foot_left},
      {Joint::right_hip, Joint::right_knee, Joint::right_ankle, BodyPart::thigh_right,
       BodyPart::shank_right, BodyPart::foot_right},
  };
  for (const auto& leg : leg_parts) {
    const Vector3d h = at(pose, leg.hip), k = at(pose, leg.knee), a = at(pose, leg.ankle);
    add(round_cone(leg.thigh, h, k, r.thigh_hip * H(leg.hip), r.thigh_knee * H(leg.knee)));
    add(round_cone(leg.shank, k, a, r.shank_knee * H(leg.knee),
                   1.15 * r.shank_ankle * H(leg.ankle)));
    // Foot: ~0.152 H long (Winter), the ankle ~0.04 H above the sole, a quarter from the heel.
    const double foot = H(leg.ankle);
    const Vector3d sole = a - Vector3d::UnitY() * (0.02 * foot);
    add(round_cone(leg.foot, sole - facing * (0.02 * foot), sole + facing * (0.1 * foot),
                   0.024 * foot, 0.018 * foot));
  }
}

std::uint32_t joint_parts(Joint j) {
  auto bit = [](BodyPart p) { return std::uint32_t{1} << static_cast<int>(p); };
  switch (j) {
    case Joint::head: return bit(BodyPart::head);
    case Joint::neck:
      return bit(BodyPart::neck) | bit(BodyPart::chest) | bit(BodyPart::clavicle_left) |
             bit(BodyPart::clavicle_right);
    case Joint::left_shoulder:
      return bit(BodyPart::clavicle_left) | bit(BodyPart::upper_arm_left) | bit(BodyPart::chest);
    case Joint::right_shoulder:
      return bit(BodyPart::clavicle_right) | bit(BodyPart::upper_arm_right) | bit(BodyPart::chest);
    case Joint::left_elbow: return bit(BodyPart::upper_arm_left) | bit(BodyPart::forearm_left);
    case Joint::right_elbow: return bit(BodyPart::upper_arm_right) | bit(BodyPart::forearm_right);
    case Joint::left_wrist: return bit(BodyPart::forearm_left) | bit(BodyPart::hand_left);
    case Joint::right_wrist: return bit(BodyPart::forearm_right) | bit(BodyPart::hand_right);
    case Joint::waist: return bit(BodyPart::belt) | bit(BodyPart::abdomen);
    case Joint::left_hip: return bit(BodyPart::thigh_left) | bit(BodyPart::abdomen);
    case Joint::right_hip: return bit(BodyPart::thigh_right) | bit(BodyPart::abdomen);
    case Joint::left_knee: return bit(BodyPart::thigh_left) | bit(BodyPart::shank_left);
    case Joint::right_knee: return bit(BodyPart::thigh_right) | bit(BodyPart::shank_right);
    case Joint::left_ankle: return bit(BodyPart::shank_left) | bit(BodyPart::foot_left);
    case Joint::right_ankle: return bit(BodyPart::shank_right) | bit(BodyPart::foot_right);
  }
  return 0;
}

}  // namespace mocap::sim::detail
