// Anatomical priors: soft costs past the normal ranges of motion.
#include "mocap/core/anatomical_prior.h"

#include <algorithm>
#include <cmath>

#include "mocap/core/anthropometry.h"
#include "mocap/core/body_frame.h"
#include "mocap/core/constraints.h"

namespace mocap {
namespace {

using Vec3 = Eigen::Vector3f;

const Vec3& at(const Joints3& p, Joint j) { return p[index(j)]; }

// Half a squared excess in units of `scale`: a Gaussian tail beyond the normal range, so one
// `scale` past it costs 0.5 nats, two cost 2, three 4.5.
float tail(float excess, float scale) {
  if (!(excess > 0.0f)) return 0.0f;
  const float x = excess / scale;
  return 0.5f * x * x;
}

// --- The normal ranges (the hard constraints in constraints.cc hold the widened limits) --------

// Knee: AAOS (1965) gives 0 deg extension with up to 10 deg hyperextension (genu recurvatum) as
// normal. A shank ahead of its thigh line by more than that, in the thigh's carried frame (whose
// forward axis hip rotation turns by at most 45 deg in AAOS, which keeps a bent shank's forward
// component <= 0), is the knee bent the wrong way. sin(10 deg) = 0.174; scale sin(10 deg).
constexpr float kKneeForwardFree = 0.174f, kKneeForwardScale = 0.174f;

// Elbow: the forearm bends toward the front of the upper arm; humeral rotation (AAOS internal
// 70, external 90 deg) turns that direction by up to about 90 deg, to medial or lateral, never
// behind. In the upper arm's carried frame a bent forearm's backward component is <= 0 for those
// rotations; 20 deg of slack for the swing approximation (Codman's paradox) and noise:
// sin(20 deg) = 0.34; scale 0.25. The carried frame is only meaningful for an arm below the
// horizontal (1 + c >= 1), so the cost fades out with 1 + c toward the arm raised overhead.
constexpr float kElbowBackFree = 0.34f, kElbowBackScale = 0.25f;

// Head: AAOS cervical flexion 45, extension 45, lateral bending 45 deg; measured, like the hard
// limit head_vs_torso, between the head link and the trunk's up axis. cos(45 deg) = 0.707;
// scale 0.15 (about 12 deg more costs 0.5 nats).
constexpr float kHeadMinCos = 0.707f, kHeadCosScale = 0.15f;

// Trunk lean back: AAOS thoracolumbar extension 25 deg; a standing dancer's cambré goes further
// (the hard limits allow it), so the normal range here is 30 deg of the trunk leaning back from
// the vertical: world up has a forward component of sin(30 deg) = 0.5 in the trunk's frame.
// Forward lean is left free: bending over (trunk flexion, AAOS 80 deg, plus hip flexion) is
// common in dance and in the training clips alike. Scale 0.2.
constexpr float kLeanBackFree = 0.5f, kLeanBackScale = 0.2f;

// Collisions: capsules of ANSUR II radii (anthropometry.h). Pressed-together limbs have their
// axes about 0.8 of the summed full-size radii apart (the measurement noted at
// kCapsuleTolerance), and the hard constraints reject below kCapsuleTolerance (0.5). In between
// the cost rises, to 2 nats at the hard limit: scale = half of (0.8 - 0.5) of the summed radii.
constexpr float kCollisionFree = 0.8f;
constexpr float kCollisionScale = (kCollisionFree - kCapsuleTolerance) / 2;

// Facing: in a rehearsal the dancer faces the room the camera looks into; the trunk's forward
// axis turned more than 100 deg from the camera (cos -0.17) means facing away. Scale 0.3. Under
// orthography the sign of the facing's z component is fixed by the 2D alone, so this term only
// acts through the trunk's depth offsets (how oblique the trunk is); docs/PRIOR.md.
constexpr float kFacingMinCos = -0.17f, kFacingScale = 0.3f;

struct Capsule {
  Vec3 a, b;
  float ra, rb;
};

// Overlap cost of two capsules (radii taken at the closest points of their axes).
float overlap(const Capsule& p, const Capsule& q) {
  const SegmentClosest c = closest_between_segments(p.a, p.b, q.a, q.b);
  const float r = p.ra + (p.rb - p.ra) * c.s + q.ra + (q.rb - q.ra) * c.t;
  const float d = std::sqrt(c.distance_sq);
  return tail(kCollisionFree * r - d, kCollisionScale * r);
}

bool has_length(const Joints3& p, Joint a, Joint b) {
  return (at(p, a) - at(p, b)).squaredNorm() > 1e-12f;
}

float collisions(const Joints3& p, BodyKind body, float h) {
  const CapsuleRadii& r = kCapsuleRadii;
  const Capsule torso{at(p, Joint::neck), at(p, Joint::waist), r.torso * h, r.torso * h};
  if (!has_length(p, Joint::neck, Joint::waist)) return 0.0f;
  float sum = 0;
  for (auto [elbow, wrist] : {std::pair{Joint::left_elbow, Joint::left_wrist},
                              std::pair{Joint::right_elbow, Joint::right_wrist}}) {
    if (!has_length(p, elbow, wrist)) continue;
    const Capsule forearm{at(p, elbow), at(p, wrist), r.forearm_elbow * h, r.forearm_wrist * h};
    sum += overlap(forearm, torso);
  }
  if (body == BodyKind::full) {
    const Capsule left{at(p, Joint::left_knee), at(p, Joint::left_ankle), r.shank_knee * h,
                       r.shank_ankle * h};
    const Capsule right{at(p, Joint::right_knee), at(p, Joint::right_ankle), r.shank_knee * h,
                        r.shank_ankle * h};
    if (has_length(p, Joint::left_knee, Joint::left_ankle) &&
        has_length(p, Joint::right_knee, Joint::right_ankle))
      sum += overlap(left, right);
  }
  return sum;
}

// The backward component of a distal link (forearm, shank) in its proximal link's carried frame.
bool bent_back(const BodyFrame& f, const Vec3& proximal, const Vec3& distal, float& back,
               float& carry) {
  Vec3 local;
  if (!carried(f, proximal, distal, local, &carry)) return false;
  back = -local.z() / local.norm();
  return true;
}

}  // namespace

std::string_view anatomy_term_name(AnatomyTerm t) {
  switch (t) {
    case AnatomyTerm::knee_forward: return "knee_forward";
    case AnatomyTerm::elbow_backward: return "elbow_backward";
    case AnatomyTerm::head_tilt: return "head_tilt";
    case AnatomyTerm::trunk_lean_back: return "trunk_lean_back";
    case AnatomyTerm::collision: return "collision";
    case AnatomyTerm::facing: return "facing";
  }
  return "?";
}

std::array<float, kAnatomyTermCount> anatomy_terms(const Joints3& p, BodyKind body,
                                                   float height_px) {
  std::array<float, kAnatomyTermCount> out{};
  const auto term = [&](AnatomyTerm t) -> float& { return out[static_cast<std::size_t>(t)]; };
  const Vec3 up = at(p, Joint::neck) - at(p, Joint::waist);
  BodyFrame t;
  if (make_body_frame(at(p, Joint::left_shoulder) - at(p, Joint::right_shoulder), up, t)) {
    const Vec3 head = at(p, Joint::head) - at(p, Joint::neck);
    if (head.squaredNorm() > 1e-12f) term(AnatomyTerm::head_tilt) =
        tail(kHeadMinCos - head.dot(t.up) / head.norm(), kHeadCosScale);
    term(AnatomyTerm::trunk_lean_back) = tail(t.forward.y() - kLeanBackFree, kLeanBackScale);
    term(AnatomyTerm::facing) = tail(kFacingMinCos - t.forward.z(), kFacingScale);
    for (auto [s, e, w] : {std::tuple{Joint::left_shoulder, Joint::left_elbow, Joint::left_wrist},
                           std::tuple{Joint::right_shoulder, Joint::right_elbow,
                                      Joint::right_wrist}}) {
      float back = 0, carry = 0;
      if (bent_back(t, at(p, e) - at(p, s), at(p, w) - at(p, e), back, carry))
        term(AnatomyTerm::elbow_backward) +=
            std::min(carry, 1.0f) * tail(back - kElbowBackFree, kElbowBackScale);
    }
  }
  BodyFrame h;
  if (body == BodyKind::full &&
      make_body_frame(at(p, Joint::left_hip) - at(p, Joint::right_hip), up, h)) {
    for (auto [hip, knee, ankle] :
         {std::tuple{Joint::left_hip, Joint::left_knee, Joint::left_ankle},
          std::tuple{Joint::right_hip, Joint::right_knee, Joint::right_ankle}}) {
      float back = 0, carry = 0;
      if (bent_back(h, at(p, knee) - at(p, hip), at(p, ankle) - at(p, knee), back, carry))
        term(AnatomyTerm::knee_forward) += tail(-back - kKneeForwardFree, kKneeForwardScale);
    }
  }
  if (height_px > 0.0f) term(AnatomyTerm::collision) = collisions(p, body, height_px);
  return out;
}

float AnatomicalPrior::cost(const Joints3& pose, const FrameGeometry& g) const {
  const auto terms = anatomy_terms(pose, options_.body, g.height_px);
  float sum = 0;
  for (int i = 0; i < kAnatomyTermCount; ++i)
    sum += options_.term_weight[static_cast<std::size_t>(i)] * terms[static_cast<std::size_t>(i)];
  return options_.weight * sum;
}

}  // namespace mocap
