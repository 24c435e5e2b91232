// Anatomical priors: soft costs past the normal ranges of motion.
#include "mocap/core/anatomical_prior.h"

#include <algorithm>
#include <cmath>

#include "joint_at.h"
#include "mocap/core/anthropometry.h"
#include "mocap/core/body_frame.h"
#include "mocap/core/constraints.h"

namespace mocap {
namespace {

using Vec3 = Eigen::Vector3f;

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

namespace {

// The parts of the anatomical cost: each reads a few links' signs (so the decoder's candidates
// can be served from per-frame tables) and belongs to one term.
enum class Part : std::uint8_t {
  head,
  lean,
  facing,
  left_elbow,
  right_elbow,
  left_forearm_torso,
  right_forearm_torso,
  left_knee,
  right_knee,
  shanks,
};
constexpr int kUpperParts = 7, kFullParts = 10;
constexpr std::array<AnatomyTerm, kFullParts> kPartTerm{
    AnatomyTerm::head_tilt,      AnatomyTerm::trunk_lean_back, AnatomyTerm::facing,
    AnatomyTerm::elbow_backward, AnatomyTerm::elbow_backward,  AnatomyTerm::collision,
    AnatomyTerm::collision,      AnatomyTerm::knee_forward,    AnatomyTerm::knee_forward,
    AnatomyTerm::collision};

constexpr std::uint16_t bits(std::initializer_list<int> links) {
  unsigned m = 0;
  for (int l : links) m |= 1U << l;
  return static_cast<std::uint16_t>(m);
}
using namespace link;
constexpr std::uint16_t kTrunk = bits({torso, left_clavicle, right_clavicle});
constexpr std::uint16_t kPelvis = bits({torso, left_pelvis, right_pelvis});
constexpr std::array<std::uint16_t, kFullParts> kPartLinks{
    kTrunk | bits({head}),
    kTrunk,
    kTrunk,
    kTrunk | bits({left_upper_arm, left_forearm}),
    kTrunk | bits({right_upper_arm, right_forearm}),
    bits({torso, left_clavicle, left_upper_arm, left_forearm}),
    bits({torso, right_clavicle, right_upper_arm, right_forearm}),
    kPelvis | bits({left_thigh, left_shank}),
    kPelvis | bits({right_thigh, right_shank}),
    kPelvis | bits({left_thigh, left_shank, right_thigh, right_shank}),
};
int part_count(BodyKind body) { return body == BodyKind::full ? kFullParts : kUpperParts; }

bool trunk_frame(const Joints3& p, BodyFrame& f) {
  return make_body_frame(at(p, Joint::left_shoulder) - at(p, Joint::right_shoulder),
                         at(p, Joint::neck) - at(p, Joint::waist), f);
}
bool pelvis_frame(const Joints3& p, BodyFrame& f) {
  return make_body_frame(at(p, Joint::left_hip) - at(p, Joint::right_hip),
                         at(p, Joint::neck) - at(p, Joint::waist), f);
}

float elbow(const Joints3& p, Joint s, Joint e, Joint w) {
  BodyFrame t;
  float back = 0, carry = 0;
  if (!trunk_frame(p, t) || !bent_back(t, at(p, e) - at(p, s), at(p, w) - at(p, e), back, carry))
    return 0.0f;
  return std::min(carry, 1.0f) * tail(back - kElbowBackFree, kElbowBackScale);
}

float knee(const Joints3& p, Joint hip, Joint k, Joint ankle) {
  BodyFrame h;
  float back = 0, carry = 0;
  if (!pelvis_frame(p, h) ||
      !bent_back(h, at(p, k) - at(p, hip), at(p, ankle) - at(p, k), back, carry))
    return 0.0f;
  return tail(-back - kKneeForwardFree, kKneeForwardScale);
}

Capsule forearm_capsule(const Joints3& p, Joint e, Joint w, float h) {
  return {at(p, e), at(p, w), kCapsuleRadii.forearm_elbow * h, kCapsuleRadii.forearm_wrist * h};
}
Capsule shank_capsule(const Joints3& p, Joint k, Joint a, float h) {
  return {at(p, k), at(p, a), kCapsuleRadii.shank_knee * h, kCapsuleRadii.shank_ankle * h};
}

float forearm_vs_torso(const Joints3& p, Joint e, Joint w, float h) {
  if (!(h > 0.0f) || !has_length(p, Joint::neck, Joint::waist) || !has_length(p, e, w)) return 0.0f;
  const float r = kCapsuleRadii.torso * h;
  return overlap(forearm_capsule(p, e, w, h), {at(p, Joint::neck), at(p, Joint::waist), r, r});
}

float shanks(const Joints3& p, float h) {
  if (!(h > 0.0f) || !has_length(p, Joint::left_knee, Joint::left_ankle) ||
      !has_length(p, Joint::right_knee, Joint::right_ankle))
    return 0.0f;
  return overlap(shank_capsule(p, Joint::left_knee, Joint::left_ankle, h),
                 shank_capsule(p, Joint::right_knee, Joint::right_ankle, h));
}

// One part's cost (unweighted nats).
float part_cost(Part part, const Joints3& p, float h) {
  BodyFrame t;
  switch (part) {
    case Part::head: {
      const Vec3 v = at(p, Joint::head) - at(p, Joint::neck);
      if (!trunk_frame(p, t) || !(v.squaredNorm() > 1e-12f)) return 0.0f;
      return tail(kHeadMinCos - v.dot(t.up) / v.norm(), kHeadCosScale);
    }
    case Part::lean:
      return trunk_frame(p, t) ? tail(t.forward.y() - kLeanBackFree, kLeanBackScale) : 0.0f;
    case Part::facing:
      return trunk_frame(p, t) ? tail(kFacingMinCos - t.forward.z(), kFacingScale) : 0.0f;
    case Part::left_elbow:
      return elbow(p, Joint::left_shoulder, Joint::left_elbow, Joint::left_wrist);
    case Part::right_elbow:
      return elbow(p, Joint::right_shoulder, Joint::right_elbow, Joint::right_wrist);
    case Part::left_forearm_torso:
      return forearm_vs_torso(p, Joint::left_elbow, Joint::left_wrist, h);
    case Part::right_forearm_torso:
      return forearm_vs_torso(p, Joint::right_elbow, Joint::right_wrist, h);
    case Part::left_knee: return knee(p, Joint::left_hip, Joint::left_knee, Joint::left_ankle);
    case Part::right_knee: return knee(p, Joint::right_hip, Joint::right_knee, Joint::right_ankle);
    case Part::shanks: return shanks(p, h);
  }
  return 0.0f;
}

// A part's share of the cost: its term's weight times its value (the overall weight comes last).
float weighted_part(const AnatomyOptions& o, int part, const Joints3& p, float h) {
  const AnatomyTerm term = kPartTerm[static_cast<std::size_t>(part)];
  return o.term_weight[static_cast<std::size_t>(term)] * part_cost(static_cast<Part>(part), p, h);
}

}  // namespace

std::array<float, kAnatomyTermCount> anatomy_terms(const Joints3& p, BodyKind body,
                                                   float height_px) {
  std::array<float, kAnatomyTermCount> out{};
  for (int part = 0; part < part_count(body); ++part)
    out[static_cast<std::size_t>(kPartTerm[static_cast<std::size_t>(part)])] +=
        part_cost(static_cast<Part>(part), p, height_px);
  return out;
}

AnatomicalPrior::AnatomicalPrior(const AnatomyOptions& options)
    : options_(options),
      tables_(std::span(kPartLinks).first(static_cast<std::size_t>(part_count(options.body))),
              options.body) {}

float AnatomicalPrior::direct(const Joints3& pose, float height_px) const {
  float sum = 0;
  for (int part = 0; part < part_count(options_.body); ++part)
    sum += weighted_part(options_, part, pose, height_px);
  return options_.weight * sum;
}

void AnatomicalPrior::prepare(const FrameGeometry& g) const {
  if (!tables_.holds(g))
    tables_.fill(g, [&](int part, const Joints3& p) {
      return weighted_part(options_, part, p, g.height_px);
    });
}

float AnatomicalPrior::cost(const Joints3& pose, const FrameGeometry& g) const {
  FlipMask mask = 0;
  if (!tables_.lookup(pose, mask)) {
    if (tables_.holds(g)) return direct(pose, g.height_px);  // not a pose of this frame
    prepare(g);
    if (!tables_.lookup(pose, mask)) return direct(pose, g.height_px);
  }
  return options_.weight * tables_.sum(mask);
}

}  // namespace mocap
