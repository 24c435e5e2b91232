// 2D joints from the tracked parts' ellipses (see body_joints.h).
#include "mocap/core/tracking/body_joints.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace mocap::tracking {
namespace {

JointFlag flag_of(const PartState& s) {
  switch (s.status) {
    case PartStatus::found: return JointFlag::seen;
    case PartStatus::predicted: return JointFlag::predicted;
    case PartStatus::lost: return JointFlag::lost;
  }
  return JointFlag::lost;
}

JointFlag worst(JointFlag a, JointFlag b) { return std::max(a, b); }

// A forearm blob's axis, pointing away from the shoulder.
Eigen::Vector2f away_from(const Ellipse& e, const Eigen::Vector2f& shoulder) {
  return e.axis.dot(e.centre - shoulder) >= 0 ? e.axis : Eigen::Vector2f(-e.axis);
}

}  // namespace

JointEstimator::JointEstimator(BodyKind body, const JointModel& model)
    : body_(body), model_(model) {
  for (auto& j : last_) j.setZero();
}

bool JointEstimator::body_frame(const PartTracker& parts, Frame& f) const {
  const PartState& belt = parts.part(Part::belt);
  const PartState& head = parts.part(Part::head);
  if (belt.status == PartStatus::lost || head.status == PartStatus::lost) {
    if (!has_frame_) return false;
    f = last_frame_;
    if (belt.status != PartStatus::lost) f.origin = belt.ellipse.centre;
    return true;
  }
  f.origin = belt.ellipse.centre;
  const Eigen::Vector2f up = head.ellipse.centre - f.origin;
  f.unit = std::max(up.norm(), 1.0f);
  f.e_v = -up / f.unit;
  f.e_h = Eigen::Vector2f(f.e_v.y(), -f.e_v.x());
  f.belt_half = belt.ellipse.half_length() * std::abs(belt.ellipse.axis.dot(f.e_h));
  // A belt partly hidden (a hand across it, shade) is shorter than it is: use its usual width
  // for the body's size then.
  const bool whole =
      belt.status == PartStatus::found && !belt.merged && belt.area_seen >= 0.8f * belt.area_ref;
  if (!whole && belt_ratio_ > 0) f.belt_half = belt_ratio_ * f.unit;
  return true;
}

void JointEstimator::estimate(const PartTracker& parts, BodyJoints& out) {
  out.joints = last_;
  out.confidence.fill(0.0f);
  out.flags.fill(JointFlag::lost);
  Frame f;
  if (!body_frame(parts, f)) return;
  {
    const PartState& b = parts.part(Part::belt);
    if (b.status == PartStatus::found && b.area_seen >= 0.8f * b.area_ref &&
        parts.part(Part::head).status == PartStatus::found) {
      const float r = f.belt_half / f.unit;
      belt_ratio_ = belt_ratio_ <= 0 ? r : 0.95f * belt_ratio_ + 0.05f * r;
    }
  }
  last_frame_ = f;
  has_frame_ = true;
  const PartState& belt = parts.part(Part::belt);
  const PartState& head = parts.part(Part::head);
  const auto at = [&](const Eigen::Vector2f& from, const BodyOffset& o) {
    return Eigen::Vector2f(from + f.unit * (o.h * f.e_h + o.v * f.e_v));
  };
  const auto set = [&](Joint j, const Eigen::Vector2f& p, float c, JointFlag fl) {
    out.joints[index(j)] = p;
    out.confidence[index(j)] = fl == JointFlag::lost ? 0.0f : c;
    out.flags[index(j)] = fl;
  };
  const float c_body = std::min(belt.confidence, head.confidence);
  const JointFlag f_body = worst(flag_of(belt), flag_of(head));
  if (head.status != PartStatus::lost)
    set(Joint::head, at(head.ellipse.centre, model_.head), head.confidence, flag_of(head));
  const Eigen::Vector2f neck = at(f.origin, model_.neck);
  set(Joint::neck, neck, c_body, f_body);
  set(Joint::waist, at(f.origin, model_.waist), belt.confidence, flag_of(belt));
  const float sw = model_.shoulder_width * f.belt_half;
  const Eigen::Vector2f drop = model_.shoulder_drop * f.unit * f.e_v;
  const Eigen::Vector2f ls = neck + sw * f.e_h + drop, rs = neck - sw * f.e_h + drop;
  set(Joint::left_shoulder, ls, c_body, f_body);
  set(Joint::right_shoulder, rs, c_body, f_body);
  const float hw = model_.hip_width * f.belt_half;
  const Eigen::Vector2f hip_c = f.origin + model_.hip_drop * f.unit * f.e_v;
  const Eigen::Vector2f lh = hip_c + hw * f.e_h, rh = hip_c - hw * f.e_h;
  quad_ = {ls, rs, rh, lh};
  has_torso_ = true;
  const auto arm = [&](Part hand, const Eigen::Vector2f& shoulder, Joint elbow, Joint wrist) {
    const PartState& s = parts.part(hand);
    if (s.status == PartStatus::lost) return;
    const Eigen::Vector2f a = away_from(s.ellipse, shoulder);
    const float l = s.ellipse.half_length();
    set(elbow, s.ellipse.centre - model_.elbow_along * l * a, s.confidence, flag_of(s));
    set(wrist, s.ellipse.centre + model_.wrist_along * l * a, s.confidence, flag_of(s));
  };
  arm(Part::left_hand, ls, Joint::left_elbow, Joint::left_wrist);
  arm(Part::right_hand, rs, Joint::right_elbow, Joint::right_wrist);
  if (body_ == BodyKind::full) {
    set(Joint::left_hip, lh, belt.confidence, flag_of(belt));
    set(Joint::right_hip, rh, belt.confidence, flag_of(belt));
    const auto leg = [&](Part foot, const Eigen::Vector2f& hip, Joint knee, Joint ankle) {
      const PartState& s = parts.part(foot);
      if (s.status == PartStatus::lost) return;
      const Eigen::Vector2f an = at(s.ellipse.centre, model_.ankle);
      set(ankle, an, s.confidence, flag_of(s));
      // No knee is seen under the costume: halfway, with low confidence.
      set(knee, 0.5f * (hip + an), 0.5f * s.confidence, worst(flag_of(s), JointFlag::predicted));
    };
    leg(Part::left_foot, lh, Joint::left_knee, Joint::left_ankle);
    leg(Part::right_foot, rh, Joint::right_knee, Joint::right_ankle);
  }
  last_ = out.joints;
}

bool JointEstimator::calibrate(const PartTracker& parts, const Joints2& truth) {
  for (Part p : {Part::head, Part::left_hand, Part::right_hand, Part::belt})
    if (parts.part(p).status != PartStatus::found) return false;
  Frame f;
  has_frame_ = false;
  if (!body_frame(parts, f)) return false;
  const auto local = [&](const Eigen::Vector2f& d) {
    return BodyOffset{d.dot(f.e_h) / f.unit, d.dot(f.e_v) / f.unit};
  };
  const auto T = [&](Joint j) { return truth[index(j)]; };
  JointModel m = model_;
  m.head = local(T(Joint::head) - parts.part(Part::head).ellipse.centre);
  m.neck = local(T(Joint::neck) - f.origin);
  m.waist = local(T(Joint::waist) - f.origin);
  const Eigen::Vector2f neck = T(Joint::neck);
  const float half = std::max(f.belt_half, 1.0f);
  m.shoulder_width = 0.5f *
                     (std::abs((T(Joint::left_shoulder) - neck).dot(f.e_h)) +
                      std::abs((T(Joint::right_shoulder) - neck).dot(f.e_h))) /
                     half;
  m.shoulder_drop =
      0.5f *
      ((T(Joint::left_shoulder) - neck).dot(f.e_v) + (T(Joint::right_shoulder) - neck).dot(f.e_v)) /
      f.unit;
  float elbow = 0, wrist = 0;
  for (auto [hand, shoulder, e, w] :
       {std::tuple{Part::left_hand, Joint::left_shoulder, Joint::left_elbow, Joint::left_wrist},
        std::tuple{Part::right_hand, Joint::right_shoulder, Joint::right_elbow,
                   Joint::right_wrist}}) {
    const Ellipse& el = parts.part(hand).ellipse;
    const Eigen::Vector2f a = away_from(el, T(shoulder));
    const float l = std::max(el.half_length(), 1.0f);
    elbow += -(T(e) - el.centre).dot(a) / l * 0.5f;
    wrist += (T(w) - el.centre).dot(a) / l * 0.5f;
  }
  m.elbow_along = elbow;
  m.wrist_along = wrist;
  if (body_ == BodyKind::full) {
    const Eigen::Vector2f o = f.origin;
    m.hip_width = 0.5f *
                  (std::abs((T(Joint::left_hip) - o).dot(f.e_h)) +
                   std::abs((T(Joint::right_hip) - o).dot(f.e_h))) /
                  half;
    m.hip_drop = 0.5f *
                 ((T(Joint::left_hip) - o).dot(f.e_v) + (T(Joint::right_hip) - o).dot(f.e_v)) /
                 f.unit;
    if (parts.part(Part::left_foot).status == PartStatus::found &&
        parts.part(Part::right_foot).status == PartStatus::found) {
      const BodyOffset la =
          local(T(Joint::left_ankle) - parts.part(Part::left_foot).ellipse.centre);
      const BodyOffset ra =
          local(T(Joint::right_ankle) - parts.part(Part::right_foot).ellipse.centre);
      m.ankle = {0.5f * (la.h + ra.h), 0.5f * (la.v + ra.v)};
    }
  }
  model_ = m;
  return true;
}

}  // namespace mocap::tracking
