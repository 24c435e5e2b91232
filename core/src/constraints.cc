// Joint-angle limits and capsule collisions as pose feasibility predicates (paper §4.2.2-4.2.3).
//
// Limits come from AAOS, "Joint Motion: Method of Measuring and Recording" (1965), average adult
// ranges, and from Kapandji, "The Physiology of the Joints", Vol. 1 (upper limb), for the shoulder
// girdle. They are widened where dancers go past the general population or where our stick-figure
// frames see more motion than the one joint measures. Each widening is stated with its reason.
// Every predicate rejects only a definite violation: NaN, degenerate or ambiguous geometry passes.
#include "mocap/core/constraints.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <initializer_list>
#include <numbers>

#include <Eigen/Geometry>

#include "joint_at.h"
#include "mocap/core/anthropometry.h"

namespace mocap {
namespace {

using Vec3 = Eigen::Vector3f;

// --- Compile-time trigonometry, so that limits read in degrees and cost nothing at run time ------

constexpr double cos_deg(double deg) {
  while (deg > 180.0) deg -= 360.0;
  while (deg < -180.0) deg += 360.0;
  const double x = deg * std::numbers::pi / 180.0;
  const double x2 = x * x;
  double term = 1.0;
  double sum = 1.0;
  for (int k = 1; k <= 20; ++k) {  // |x| <= pi: the 20th term is below 1e-30
    term *= -x2 / ((2.0 * k - 1.0) * (2.0 * k));
    sum += term;
  }
  return sum;
}
constexpr float cosd(double deg) { return static_cast<float>(cos_deg(deg)); }
constexpr float sind(double deg) { return static_cast<float>(cos_deg(90.0 - deg)); }
constexpr float cos2d(double deg) {
  const double c = cos_deg(deg);
  return static_cast<float>(c * c);
}
static_assert(cosd(60) > 0.4999f && cosd(60) < 0.5001f);
static_assert(sind(30) > 0.4999f && sind(30) < 0.5001f);
static_assert(cosd(180) < -0.9999f);

// --- Limits --------------------------------------------------------------------------------------

// Elbow: AAOS flexion 0-150 deg. Measured here as the included angle between the upper arm and
// forearm directions (0 = straight). +5 deg for keypoint noise; no dancer widening, because
// flexion is stopped by the forearm meeting the biceps, not by flexibility. Hyperextension can't be
// told apart from flexion without the hand's orientation, so there is no lower limit.
constexpr float kElbowMaxFlexionCos = cosd(150 + 5);

// Knee: AAOS flexion 0-135 deg, widened by 25 deg to 160. Full squats, kneeling and a grand plié
// load the knee past its active range, into passive flexion stopped by the calf meeting the thigh.
constexpr float kKneeMaxFlexionCos = cosd(135 + 25);

// Knee direction: the knee bends only one way. The shank leaves the thigh line toward the back of
// the thigh. "Back of the thigh" is the pelvis's backward direction, carried along with the thigh
// when the hip flexes or abducts. The hip's axial rotation turns it: AAOS external 45 deg and
// internal 45 deg. Ballet turnout points a bent knee sideways (about 90 deg external), so we allow
// external 90 + 25 = 115 deg and internal 45 + 25 = 70 deg. The extra 25 deg covers the
// transport's approximation (a swing, ignoring Codman's paradox) and noise.
// Below 20 deg of bend the direction is noise, and dancers' knees hyperextend by up to about
// 10-15 deg, so a nearly straight leg always passes.
constexpr float kKneeDirectionMinFlexionCos = cosd(20);
constexpr float kKneeMaxExternalCos = cosd(115), kKneeMaxExternalSin = sind(115);
constexpr float kKneeMaxInternalCos = cosd(-70), kKneeMaxInternalSin = sind(-70);
// The carried frame is undefined when the thigh points straight up the trunk; within 1 + cos of
// that (about 25 deg) the test is skipped.
constexpr float kKneeMinTransport = 1.0f + cosd(155);

// Head vs torso: AAOS cervical flexion 45, extension 45, lateral bending 45 deg, measured between
// the head link (neck -> top of head) and the torso link (waist -> neck). The torso link is a chord
// through the thoracic and lumbar spine, so trunk bending adds to the cervical range seen here.
// Widened by 25 deg for flexion (to 70), 35 deg for extension (to 80; dancers' cambré back extends
// the upper thoracic spine as well) and 20 deg for lateral bending (to 65).
constexpr float kHeadMaxFlexionCos = cosd(45 + 25);
constexpr float kHeadMaxExtensionCos = cosd(45 + 35);
constexpr float kHeadMaxLateralCos = cosd(45 + 20);

// Clavicle (neck -> shoulder) vs the torso. Kapandji (Vol. 1, shoulder girdle) has the lateral end
// of the clavicle rising about 10 cm and dropping about 3 cm. Over a 15 cm clavicle that is about
// 40 deg of elevation and 12 deg of depression, measured from the plane perpendicular to the torso
// link. We allow 40 + 20 = 60 deg up and 12 + 48 = 60 deg down. The extra covers side bends, which
// tilt the waist->neck chord against the shoulder girdle, keypoint noise, and above all where
// skeletons put the neck: Daz/Poser and Bandai-Namco place it part-way up the neck, so the
// neck-to-shoulder line slopes down far more than the clavicle. Measured with `mocap eval`
// (truth_violations) on the CMU clips, 50/25 rejected the true pose in up to 74% of a clip's
// frames.
constexpr float kClavicleMaxElevationSin = sind(40 + 20);
constexpr float kClavicleMaxDepressionSin = sind(12 + 48);

// The two clavicles: Kapandji's protraction (the lateral end moves about 10 cm forward, about
// 40 deg) on both sides brings them to 180 - 2 x 40 = 100 deg apart; 10 deg more for noise, so at
// least 90 deg apart.
constexpr float kClaviclesMaxCos = cosd(180 - 2 * 40 - 10);

// How far a limb may point behind the trunk's frontal plane, by the direction it points in that
// plane. Stored as cos^2 of the largest angle behind the plane, for a limb pointing down, up, out
// to its own side or across the body.
struct BehindLimit {
  float down, up, lateral, medial;
};

// Shoulder: AAOS extension 60 deg (arm down and back) and horizontal extension 45 deg (arm out
// and back). Overhead, full flexion (180) leaves the arm in the frontal plane. Each is widened by
// 15 deg: dancers exceed the population averages, and our frame rides on the shoulder line, so
// scapular retraction shows up as arm motion. The arm may go 30 deg behind the plane overhead
// (thoracic extension and scapular elevation). Across the body behind the back is blocked by the
// trunk: 30 deg.
constexpr BehindLimit kShoulderBehind{cos2d(60 + 15), cos2d(0 + 30), cos2d(45 + 15), cos2d(30)};

// Hip: AAOS extension is 30 deg. An arabesque reads as ~70 deg behind the trunk's frontal plane
// (leg horizontal, torso tilted ~20 deg forward), and a penché arabesque as ~90 deg (trunk and
// lifted leg in one line), so below the trunk's transverse plane the thigh is not limited at all.
// The test then rejects only a thigh pointing behind and above: up toward the head behind the
// body. À la seconde at full height stays within ~20-30 deg of the frontal plane, so the limit
// there is 40 deg. Out to the side 75 deg (an arabesque with some abduction), across the body
// 45 deg.
constexpr BehindLimit kHipBehind{cos2d(90), cos2d(40), cos2d(75), cos2d(45)};

// Forearm vs thigh: only the distal 60% of the thigh. The proximal part lies inside the hip and
// buttock mass around the hip keypoint. A relaxed hand rests against the side of the hip there in
// the most common stance (the wrist hangs at crotch height, 0.485H vs 0.482H), and no round
// capsule fits that region.
constexpr float kThighCollisionStart = 0.4f;

// --- Geometry helpers ----------------------------------------------------------------------------

// A vector shorter than 1e-4 H (1e-6 px with no scale) has no direction.
float tiny_sq(const ConstraintContext& ctx) {
  const float t = ctx.height_px > 0.0f ? 1e-4f * ctx.height_px : 1e-6f;
  return t * t;
}

bool unit(const Vec3& v, float tiny2, Vec3& out) {
  const float n2 = v.squaredNorm();
  if (!(n2 > tiny2)) return false;  // also NaN
  out = v / std::sqrt(n2);
  return true;
}

// The person's frame: unit, right handed, forward = lateral x up (see body_forward()).
struct Frame {
  Vec3 lateral;  // toward the person's left
  Vec3 up;
  Vec3 forward;
};

// Below this sine between the lateral and up vectors the person's facing is undefined (~11.5 deg).
constexpr float kMinFrameSine = 0.2f;

bool make_frame(const Vec3& lateral, const Vec3& up, float tiny2, Frame& f) {
  Vec3 u;
  Vec3 l;
  if (!unit(up, tiny2, u) || !unit(lateral, tiny2, l)) return false;
  const Vec3 forward = l.cross(u);
  const float s2 = forward.squaredNorm();
  if (!(s2 > kMinFrameSine * kMinFrameSine)) return false;
  f.forward = forward / std::sqrt(s2);
  f.up = u;
  f.lateral = u.cross(f.forward);  // lateral made orthogonal to up
  return true;
}

bool shoulder_frame(const Joints3& p, float tiny2, Frame& f) {
  return make_frame(at(p, Joint::left_shoulder) - at(p, Joint::right_shoulder),
                    at(p, Joint::neck) - at(p, Joint::waist), tiny2, f);
}
bool hip_frame(const Joints3& p, float tiny2, Frame& f) {
  return make_frame(at(p, Joint::left_hip) - at(p, Joint::right_hip),
                    at(p, Joint::neck) - at(p, Joint::waist), tiny2, f);
}

// Whether the angle between a and b is at most the angle whose cosine is min_cos.
bool angle_within(const Vec3& a, const Vec3& b, float min_cos, float tiny2) {
  const float aa = a.squaredNorm();
  const float bb = b.squaredNorm();
  if (!(aa > tiny2) || !(bb > tiny2)) return true;
  return !(a.dot(b) < min_cos * std::sqrt(aa * bb));
}

// Whether unit direction d (of a limb on side `side`: +1 left, -1 right) is within `limit` of
// the frontal plane. Pointing behind it by more than beta is b = -d.f > sin(beta), i.e.
// r^2 < cos^2(beta) with r^2 = uc^2 + lc^2 its squared projection on the frontal plane. beta
// depends on the projection's direction. Its cos^2 is the blend of the limits weighted by the
// squared direction cosines, (uc^2 Cv + lc^2 Cs) / r^2, which is continuous in the direction.
// Multiplying through by r^2 leaves no division.
bool behind_within(const Vec3& d, const Frame& f, float side, const BehindLimit& limit) {
  const float back = -d.dot(f.forward);
  if (!(back > 0.0f)) return true;
  const float uc = d.dot(f.up);
  const float lc = side * d.dot(f.lateral);
  const float cv = uc < 0.0f ? limit.down : limit.up;
  const float cs = lc >= 0.0f ? limit.lateral : limit.medial;
  const float r2 = uc * uc + lc * lc;
  if (r2 < 1e-8f) {  // straight back: rejected unless some direction has no limit at all
    return !(std::min({limit.down, limit.up, limit.lateral, limit.medial}) > 0.0f);
  }
  return !(r2 * r2 < uc * uc * cv + lc * lc * cs);
}

// Joints of one side.
enum class Side : std::uint8_t { left, right };
constexpr float sign(Side s) { return s == Side::left ? 1.0f : -1.0f; }
constexpr Joint shoulder_of(Side s) {
  return s == Side::left ? Joint::left_shoulder : Joint::right_shoulder;
}
constexpr Joint elbow_of(Side s) {
  return s == Side::left ? Joint::left_elbow : Joint::right_elbow;
}
constexpr Joint wrist_of(Side s) {
  return s == Side::left ? Joint::left_wrist : Joint::right_wrist;
}
constexpr Joint hip_of(Side s) { return s == Side::left ? Joint::left_hip : Joint::right_hip; }
constexpr Joint knee_of(Side s) { return s == Side::left ? Joint::left_knee : Joint::right_knee; }
constexpr Joint ankle_of(Side s) {
  return s == Side::left ? Joint::left_ankle : Joint::right_ankle;
}

// Every link on the chains from the neck to the given joints.
constexpr std::uint16_t chain_mask(std::initializer_list<Joint> joints) {
  unsigned mask = 0;
  for (Joint j : joints)
    for (int l = link_to(j); l >= 0; l = link_to(kLinks[l].parent)) mask |= 1U << l;
  return static_cast<std::uint16_t>(mask);
}

// --- Joint limits --------------------------------------------------------------------------------

template <Side S>
bool elbow_flexion(const Joints3& p, const ConstraintContext& ctx) {
  const Vec3 upper = at(p, elbow_of(S)) - at(p, shoulder_of(S));
  const Vec3 fore = at(p, wrist_of(S)) - at(p, elbow_of(S));
  return angle_within(upper, fore, kElbowMaxFlexionCos, tiny_sq(ctx));
}

template <Side S>
bool knee_flexion(const Joints3& p, const ConstraintContext& ctx) {
  const Vec3 thigh = at(p, knee_of(S)) - at(p, hip_of(S));
  const Vec3 shank = at(p, ankle_of(S)) - at(p, knee_of(S));
  return angle_within(thigh, shank, kKneeMaxFlexionCos, tiny_sq(ctx));
}

template <Side S>
bool knee_direction(const Joints3& p, const ConstraintContext& ctx) {
  const float tiny2 = tiny_sq(ctx);
  Frame f;
  Vec3 t;
  Vec3 s;
  if (!hip_frame(p, tiny2, f) || !unit(at(p, knee_of(S)) - at(p, hip_of(S)), tiny2, t) ||
      !unit(at(p, ankle_of(S)) - at(p, knee_of(S)), tiny2, s)) {
    return true;
  }
  if (!(t.dot(s) < kKneeDirectionMinFlexionCos)) return true;  // nearly straight
  // Carry the pelvis frame along with the thigh: the rotation taking the trunk's down direction
  // to the thigh, R = I + [w]x + [w]x^2 / (1 + c), with w = down x t and c = down . t.
  const Vec3 down = -f.up;
  const float c = down.dot(t);
  if (!(1.0f + c > kKneeMinTransport)) return true;
  const Vec3 w = down.cross(t);
  const auto carry = [&](const Vec3& v) -> Vec3 {
    const Vec3 wv = w.cross(v);
    return v + wv + w.cross(wv) / (1.0f + c);
  };
  const Vec3 anterior = carry(f.forward);
  const Vec3 outward = sign(S) * carry(f.lateral);
  // The knee's front faces away from where the shank leaves the thigh line.
  const Vec3 front = s.dot(t) * t - s;
  const float x = front.dot(anterior);  // along the knee's neutral facing
  const float y = front.dot(outward);   // toward external rotation
  // Forbidden: the wedge from the external limit, counter-clockwise through straight back, to the
  // internal limit (a 175 deg wedge, so two half-plane tests).
  const bool past_external = kKneeMaxExternalCos * y - kKneeMaxExternalSin * x > 0.0f;
  const bool past_internal = x * kKneeMaxInternalSin - y * kKneeMaxInternalCos > 0.0f;
  return !(past_external && past_internal);
}

bool head_vs_torso(const Joints3& p, const ConstraintContext& ctx) {
  const float tiny2 = tiny_sq(ctx);
  Frame f;
  Vec3 h;
  if (!shoulder_frame(p, tiny2, f) || !unit(at(p, Joint::head) - at(p, Joint::neck), tiny2, h))
    return true;
  const float uc = h.dot(f.up);
  if (uc <= 0.0f) return false;  // 90 deg or more from the torso: past every limit
  const float fc = h.dot(f.forward);
  const float lc = h.dot(f.lateral);
  const float cf = fc >= 0.0f ? kHeadMaxFlexionCos : kHeadMaxExtensionCos;
  // Past the limit: uc < cos(limit), with cos(limit) blended by squared direction cosines in the
  // transverse plane, (fc^2 cf + lc^2 cl) / r^2, multiplied through by r^2.
  const float r2 = fc * fc + lc * lc;
  return !(uc * r2 < fc * fc * cf + lc * lc * kHeadMaxLateralCos);
}

template <Side S>
bool clavicle_elevation(const Joints3& p, const ConstraintContext& ctx) {
  const float tiny2 = tiny_sq(ctx);
  Vec3 c;
  Vec3 u;
  if (!unit(at(p, shoulder_of(S)) - at(p, Joint::neck), tiny2, c) ||
      !unit(at(p, Joint::neck) - at(p, Joint::waist), tiny2, u)) {
    return true;
  }
  const float elevation_sin = c.dot(u);
  return !(elevation_sin > kClavicleMaxElevationSin || elevation_sin < -kClavicleMaxDepressionSin);
}

bool clavicles_opposite(const Joints3& p, const ConstraintContext& ctx) {
  const Vec3 left = at(p, Joint::left_shoulder) - at(p, Joint::neck);
  const Vec3 right = at(p, Joint::right_shoulder) - at(p, Joint::neck);
  const float ll = left.squaredNorm();
  const float rr = right.squaredNorm();
  const float tiny2 = tiny_sq(ctx);
  if (!(ll > tiny2) || !(rr > tiny2)) return true;
  return !(left.dot(right) > kClaviclesMaxCos * std::sqrt(ll * rr));
}

template <Side S>
bool shoulder_extension(const Joints3& p, const ConstraintContext& ctx) {
  const float tiny2 = tiny_sq(ctx);
  Frame f;
  Vec3 d;
  if (!shoulder_frame(p, tiny2, f) || !unit(at(p, elbow_of(S)) - at(p, shoulder_of(S)), tiny2, d))
    return true;
  return behind_within(d, f, sign(S), kShoulderBehind);
}

template <Side S>
bool hip_extension(const Joints3& p, const ConstraintContext& ctx) {
  const float tiny2 = tiny_sq(ctx);
  Frame f;
  Vec3 d;
  if (!hip_frame(p, tiny2, f) || !unit(at(p, knee_of(S)) - at(p, hip_of(S)), tiny2, d)) return true;
  return behind_within(d, f, sign(S), kHipBehind);
}

// --- Collisions ----------------------------------------------------------------------------------

// Whether two capsules, shrunk to kCapsuleTolerance, are apart. For tapered capsules the radii
// are taken at the closest points of the axes: exact for uniform capsules, and close for gentle
// tapers, which is all we have.
bool apart(const Capsule& p, const Capsule& q) {
  const SegmentClosest c = closest_between_segments(p.a, p.b, q.a, q.b);
  const float r = kCapsuleTolerance * (p.ra + (p.rb - p.ra) * c.s + q.ra + (q.rb - q.ra) * c.t);
  return !(c.distance_sq < r * r);
}

Capsule forearm_capsule(const Joints3& p, Side s, float h) {
  return {at(p, elbow_of(s)), at(p, wrist_of(s)), kCapsuleRadii.forearm_elbow * h,
          kCapsuleRadii.forearm_wrist * h};
}
Capsule torso_capsule(const Joints3& p, float h) {
  const float r = kCapsuleRadii.torso * h;
  return {at(p, Joint::neck), at(p, Joint::waist), r, r};
}
Capsule head_capsule(const Joints3& p, float h) {
  // A sphere on the head link, head_centre_below_top below the top of the head (at most the
  // whole link, for a short one).
  const Vec3& top = at(p, Joint::head);
  const Vec3 link = at(p, Joint::neck) - top;
  const float length = link.norm();
  const float r = kCapsuleRadii.head * h;
  Vec3 centre = top;
  if (length > 0.0f)
    centre += link * (std::min(kCapsuleRadii.head_centre_below_top * h, length) / length);
  return {centre, centre, r, r};
}
Capsule thigh_capsule(const Joints3& p, Side s, float h) {
  return {at(p, hip_of(s)), at(p, knee_of(s)), kCapsuleRadii.thigh_hip * h,
          kCapsuleRadii.thigh_knee * h};
}
Capsule distal_thigh_capsule(const Joints3& p, Side s, float h) {
  Capsule c = thigh_capsule(p, s, h);
  c.a += kThighCollisionStart * (c.b - c.a);
  c.ra += kThighCollisionStart * (c.rb - c.ra);
  return c;
}
Capsule shank_capsule(const Joints3& p, Side s, float h) {
  return {at(p, knee_of(s)), at(p, ankle_of(s)), kCapsuleRadii.shank_knee * h,
          kCapsuleRadii.shank_ankle * h};
}

// Whether collisions can be judged: a scale is known, and every link on the chains read has a
// length. A link not yet measured has length 0 and collapses its joints onto its parent, which
// would put e.g. an elbow inside the torso.
bool judgeable(const Joints3& p, const ConstraintContext& ctx, std::uint16_t links) {
  if (!(ctx.height_px > 0.0f)) return false;
  const float tiny2 = tiny_sq(ctx);
  for (int l = 0; l < kMaxLinks; ++l) {
    if (!(links >> l & 1U)) continue;
    const Vec3 d = at(p, kLinks[l].child) - at(p, kLinks[l].parent);
    if (!(d.squaredNorm() > tiny2)) return false;
  }
  return true;
}

template <Side S>
bool forearm_vs_torso(const Joints3& p, const ConstraintContext& ctx) {
  constexpr std::uint16_t kReads = chain_mask({wrist_of(S), Joint::waist});
  const float h = ctx.height_px;
  return !judgeable(p, ctx, kReads) || apart(forearm_capsule(p, S, h), torso_capsule(p, h));
}

template <Side S>
bool forearm_vs_head(const Joints3& p, const ConstraintContext& ctx) {
  constexpr std::uint16_t kReads = chain_mask({wrist_of(S), Joint::head});
  const float h = ctx.height_px;
  return !judgeable(p, ctx, kReads) || apart(forearm_capsule(p, S, h), head_capsule(p, h));
}

bool forearm_vs_forearm(const Joints3& p, const ConstraintContext& ctx) {
  constexpr std::uint16_t kReads = chain_mask({Joint::left_wrist, Joint::right_wrist});
  const float h = ctx.height_px;
  return !judgeable(p, ctx, kReads) ||
         apart(forearm_capsule(p, Side::left, h), forearm_capsule(p, Side::right, h));
}

template <Side Arm, Side Leg>
bool forearm_vs_thigh(const Joints3& p, const ConstraintContext& ctx) {
  constexpr std::uint16_t kReads = chain_mask({wrist_of(Arm), knee_of(Leg)});
  const float h = ctx.height_px;
  return !judgeable(p, ctx, kReads) ||
         apart(forearm_capsule(p, Arm, h), distal_thigh_capsule(p, Leg, h));
}

bool thigh_vs_thigh(const Joints3& p, const ConstraintContext& ctx) {
  constexpr std::uint16_t kReads = chain_mask({Joint::left_knee, Joint::right_knee});
  const float h = ctx.height_px;
  return !judgeable(p, ctx, kReads) ||
         apart(thigh_capsule(p, Side::left, h), thigh_capsule(p, Side::right, h));
}

bool shank_vs_shank(const Joints3& p, const ConstraintContext& ctx) {
  constexpr std::uint16_t kReads = chain_mask({Joint::left_ankle, Joint::right_ankle});
  const float h = ctx.height_px;
  return !judgeable(p, ctx, kReads) ||
         apart(shank_capsule(p, Side::left, h), shank_capsule(p, Side::right, h));
}

// --- Tables --------------------------------------------------------------------------------------

using J = Joint;
constexpr Side L = Side::left;
constexpr Side R = Side::right;

// The upper body's constraints come first, so that its list is a prefix of the full body's.
constexpr int kUpperJointLimits = 8;
constexpr std::array<BodyConstraint, 14> kJointLimits{{
    {"head_vs_torso", chain_mask({J::head, J::left_shoulder, J::right_shoulder, J::waist}),
     head_vs_torso},
    {"left_clavicle_elevation", chain_mask({J::left_shoulder, J::waist}), clavicle_elevation<L>},
    {"right_clavicle_elevation", chain_mask({J::right_shoulder, J::waist}), clavicle_elevation<R>},
    {"clavicles_opposite", chain_mask({J::left_shoulder, J::right_shoulder}), clavicles_opposite},
    {"left_shoulder_extension",
     chain_mask({J::left_elbow, J::left_shoulder, J::right_shoulder, J::waist}),
     shoulder_extension<L>},
    {"right_shoulder_extension",
     chain_mask({J::right_elbow, J::left_shoulder, J::right_shoulder, J::waist}),
     shoulder_extension<R>},
    {"left_elbow_flexion", chain_mask({J::left_wrist}), elbow_flexion<L>},
    {"right_elbow_flexion", chain_mask({J::right_wrist}), elbow_flexion<R>},
    // Full body only.
    {"left_hip_extension", chain_mask({J::left_knee, J::left_hip, J::right_hip}), hip_extension<L>},
    {"right_hip_extension", chain_mask({J::right_knee, J::left_hip, J::right_hip}),
     hip_extension<R>},
    {"left_knee_flexion", chain_mask({J::left_ankle}), knee_flexion<L>},
    {"right_knee_flexion", chain_mask({J::right_ankle}), knee_flexion<R>},
    {"left_knee_direction", chain_mask({J::left_ankle, J::left_hip, J::right_hip}),
     knee_direction<L>},
    {"right_knee_direction", chain_mask({J::right_ankle, J::left_hip, J::right_hip}),
     knee_direction<R>},
}};

constexpr int kUpperCollisions = 5;
constexpr std::array<BodyConstraint, 11> kCollisions{{
    {"left_forearm_vs_torso", chain_mask({J::left_wrist, J::waist}), forearm_vs_torso<L>},
    {"right_forearm_vs_torso", chain_mask({J::right_wrist, J::waist}), forearm_vs_torso<R>},
    {"left_forearm_vs_head", chain_mask({J::left_wrist, J::head}), forearm_vs_head<L>},
    {"right_forearm_vs_head", chain_mask({J::right_wrist, J::head}), forearm_vs_head<R>},
    {"forearm_vs_forearm", chain_mask({J::left_wrist, J::right_wrist}), forearm_vs_forearm},
    // Full body only.
    {"left_forearm_vs_left_thigh", chain_mask({J::left_wrist, J::left_knee}),
     forearm_vs_thigh<L, L>},
    {"left_forearm_vs_right_thigh", chain_mask({J::left_wrist, J::right_knee}),
     forearm_vs_thigh<L, R>},
    {"right_forearm_vs_left_thigh", chain_mask({J::right_wrist, J::left_knee}),
     forearm_vs_thigh<R, L>},
    {"right_forearm_vs_right_thigh", chain_mask({J::right_wrist, J::right_knee}),
     forearm_vs_thigh<R, R>},
    {"thigh_vs_thigh", chain_mask({J::left_knee, J::right_knee}), thigh_vs_thigh},
    {"shank_vs_shank", chain_mask({J::left_ankle, J::right_ankle}), shank_vs_shank},
}};

constexpr bool fits(std::span<const BodyConstraint> list, BodyKind body) {
  const unsigned allowed = (1U << link_count(body)) - 1U;
  return std::ranges::all_of(list, [allowed](const BodyConstraint& c) {
    return (c.links & ~allowed) == 0 && std::popcount(c.links) <= 8;
  });
}
static_assert(fits(std::span(kJointLimits).first(kUpperJointLimits), BodyKind::upper));
static_assert(fits(std::span(kCollisions).first(kUpperCollisions), BodyKind::upper));
static_assert(fits(kJointLimits, BodyKind::full) && fits(kCollisions, BodyKind::full));

}  // namespace

std::span<const BodyConstraint> joint_limit_constraints(BodyKind body) {
  const std::span<const BodyConstraint> all(kJointLimits);
  return body == BodyKind::upper ? all.first(kUpperJointLimits) : all;
}

std::span<const BodyConstraint> collision_constraints(BodyKind body) {
  const std::span<const BodyConstraint> all(kCollisions);
  return body == BodyKind::upper ? all.first(kUpperCollisions) : all;
}

Eigen::Vector3f body_forward(const Eigen::Vector3f& lateral, const Eigen::Vector3f& up) {
  Frame f;
  if (!make_frame(lateral, up, 0.0f, f)) return Vec3::Zero();
  return f.forward;
}

SegmentClosest closest_between_segments(const Eigen::Vector3f& p0, const Eigen::Vector3f& p1,
                                        const Eigen::Vector3f& q0, const Eigen::Vector3f& q1) {
  const Vec3 d1 = p1 - p0;
  const Vec3 d2 = q1 - q0;
  const Vec3 r = p0 - q0;
  const float a = d1.squaredNorm();
  const float e = d2.squaredNorm();
  const float f = d2.dot(r);
  // Relative thresholds: a segment is a point if it is tiny next to the other; parallel if the
  // sine of the angle between them is below 1e-3.
  const float point_eps = 1e-12f * (a + e);
  float s = 0.0f;
  float t = 0.0f;
  if (a <= point_eps && e <= point_eps) {
    // Both points.
  } else if (a <= point_eps) {
    t = std::clamp(f / e, 0.0f, 1.0f);
  } else {
    const float c = d1.dot(r);
    if (e <= point_eps) {
      s = std::clamp(-c / a, 0.0f, 1.0f);
    } else {
      const float b = d1.dot(d2);
      const float denom = a * e - b * b;
      // Parallel: any s works; 0 is as good as any, and t below then finds the closest point.
      s = denom > 1e-6f * a * e ? std::clamp((b * f - c * e) / denom, 0.0f, 1.0f) : 0.0f;
      t = (b * s + f) / e;
      if (t < 0.0f) {
        t = 0.0f;
        s = std::clamp(-c / a, 0.0f, 1.0f);
      } else if (t > 1.0f) {
        t = 1.0f;
        s = std::clamp((b - c) / a, 0.0f, 1.0f);
      }
    }
  }
  const Vec3 gap = (p0 + s * d1) - (q0 + t * d2);
  return {gap.squaredNorm(), s, t};
}

}  // namespace mocap
