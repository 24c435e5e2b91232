// Tests of the joint-limit and collision predicates: hand-made feasible and infeasible poses,
// exactness of the link masks, and invariance to scale and to the direction the body faces.
#include "mocap/core/constraints.h"

#include <bit>
#include <cmath>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "mocap/core/anthropometry.h"

namespace mocap {
namespace {

using Vec3 = Eigen::Vector3f;
constexpr float kH = 1000.0f;  // body height of the test poses, px
constexpr float kPi = 3.14159265f;

// A pose from one direction per link (need not be unit), with nominal lengths for height kH.
// Camera frame: x right, y up, z toward the camera; neck at the origin.
using Directions = std::array<Vec3, kMaxLinks>;

Joints3 pose_from(const Directions& dirs, float height = kH) {
  Joints3 p{};
  for (auto& j : p) j.setZero();
  const auto ratios = nominal_ratios();
  for (int l = 0; l < kMaxLinks; ++l) {  // parents come before children
    p[index(kLinks[l].child)] =
        p[index(kLinks[l].parent)] + dirs[l].normalized() * (ratios[l] * height);
  }
  return p;
}

const Vec3 kUp{0, 1, 0}, kDown{0, -1, 0}, kRight{1, 0, 0}, kLeft{-1, 0, 0}, kFront{0, 0, 1},
    kBack{0, 0, -1};

// The person faces the camera: their left is image right (+x), their front is +z.
Directions standing_dirs() {
  Directions d{};
  d[link::head] = kUp;
  d[link::left_clavicle] = kRight;
  d[link::right_clavicle] = kLeft;
  d[link::left_upper_arm] = kDown;
  d[link::left_forearm] = kDown;
  d[link::right_upper_arm] = kDown;
  d[link::right_forearm] = kDown;
  d[link::torso] = kDown;
  d[link::left_pelvis] = kRight;
  d[link::right_pelvis] = kLeft;
  d[link::left_thigh] = kDown;
  d[link::right_thigh] = kDown;
  d[link::left_shank] = kDown;
  d[link::right_shank] = kDown;
  return d;
}

Directions t_pose_dirs() {
  Directions d = standing_dirs();
  d[link::left_upper_arm] = d[link::left_forearm] = kRight;
  d[link::right_upper_arm] = d[link::right_forearm] = kLeft;
  return d;
}

Directions arms_forward_dirs() {
  Directions d = standing_dirs();
  d[link::left_upper_arm] = d[link::left_forearm] = kFront;
  d[link::right_upper_arm] = d[link::right_forearm] = kFront;
  return d;
}

const BodyConstraint& find(std::string_view name) {
  for (const BodyConstraint& c : joint_limit_constraints(BodyKind::full))
    if (name == c.name) return c;
  for (const BodyConstraint& c : collision_constraints(BodyKind::full))
    if (name == c.name) return c;
  ADD_FAILURE() << "no constraint named " << name;
  static const BodyConstraint none{"none", 0,
                                   [](const Joints3&, const ConstraintContext&) { return true; }};
  return none;
}

std::vector<BodyConstraint> all_constraints(BodyKind body) {
  std::vector<BodyConstraint> all;
  for (const BodyConstraint& c : joint_limit_constraints(body)) all.push_back(c);
  for (const BodyConstraint& c : collision_constraints(body)) all.push_back(c);
  return all;
}

// Names of the constraints of `body` that reject the pose.
std::string violations(const Joints3& pose, BodyKind body, float height = kH) {
  std::string out;
  const ConstraintContext ctx{height};
  for (const BodyConstraint& c : all_constraints(body))
    if (!c.feasible(pose, ctx)) out += std::string(c.name) + " ";
  return out;
}

bool feasible(std::string_view name, const Joints3& pose, float height = kH) {
  return find(name).feasible(pose, ConstraintContext{height});
}

Joints3 transformed(const Joints3& pose, const Eigen::Matrix3f& rotation, float scale) {
  Joints3 out = pose;
  for (auto& j : out) j = scale * (rotation * j);
  return out;
}

// --- The torso frame's sign ---------------------------------------------------------------------

TEST(BodyForward, FacingTheCameraIsPlusZ) {
  const Joints3 p = pose_from(t_pose_dirs());
  const Vec3 lateral = p[index(Joint::left_shoulder)] - p[index(Joint::right_shoulder)];
  const Vec3 up = p[index(Joint::neck)] - p[index(Joint::waist)];
  EXPECT_GT(lateral.x(), 0.0f);  // a person facing the camera has their left at image right
  const Vec3 f = body_forward(lateral, up);
  EXPECT_NEAR(f.z(), 1.0f, 1e-6f);
  EXPECT_NEAR(f.x(), 0.0f, 1e-6f);
}

TEST(BodyForward, FacingAwayIsMinusZAndSideOnIsSideways) {
  // Turned 180 deg about the vertical: left shoulder at -x, front away from the camera.
  EXPECT_NEAR(body_forward(kLeft, kUp).z(), -1.0f, 1e-6f);
  // Turned to face image right (+x): their left shoulder is away from the camera (-z).
  EXPECT_NEAR(body_forward(kBack, kUp).x(), 1.0f, 1e-6f);
}

TEST(BodyForward, DegenerateFrameIsZero) {
  EXPECT_EQ(body_forward(Vec3::Zero(), kUp), Vec3::Zero());
  EXPECT_EQ(body_forward(kUp, kUp), Vec3::Zero());
  EXPECT_EQ(body_forward(kRight, Vec3::Zero()), Vec3::Zero());
}

// --- Closest points of segments -----------------------------------------------------------------

TEST(ClosestBetweenSegments, CrossingSegments) {
  const auto c = closest_between_segments({-1, 0, 0}, {1, 0, 0}, {0, -1, 2}, {0, 1, 2});
  EXPECT_NEAR(c.distance_sq, 4.0f, 1e-6f);
  EXPECT_NEAR(c.s, 0.5f, 1e-6f);
  EXPECT_NEAR(c.t, 0.5f, 1e-6f);
}

TEST(ClosestBetweenSegments, EndpointsAndParallelAndPoints) {
  // Closest at an endpoint of each.
  auto c = closest_between_segments({0, 0, 0}, {1, 0, 0}, {3, 1, 0}, {3, 5, 0});
  EXPECT_NEAR(c.distance_sq, 4.0f + 1.0f, 1e-5f);
  EXPECT_NEAR(c.s, 1.0f, 1e-6f);
  EXPECT_NEAR(c.t, 0.0f, 1e-6f);
  // Parallel, overlapping: distance is the offset.
  c = closest_between_segments({0, 0, 0}, {4, 0, 0}, {1, 3, 0}, {2, 3, 0});
  EXPECT_NEAR(c.distance_sq, 9.0f, 1e-5f);
  // Parallel, disjoint.
  c = closest_between_segments({0, 0, 0}, {1, 0, 0}, {3, 0, 0}, {4, 0, 0});
  EXPECT_NEAR(c.distance_sq, 4.0f, 1e-5f);
  // Point vs segment, point vs point.
  c = closest_between_segments({2, 2, 0}, {2, 2, 0}, {0, 0, 0}, {4, 0, 0});
  EXPECT_NEAR(c.distance_sq, 4.0f, 1e-5f);
  EXPECT_NEAR(c.t, 0.5f, 1e-6f);
  c = closest_between_segments({1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1});
  EXPECT_EQ(c.distance_sq, 0.0f);
}

TEST(ClosestBetweenSegments, MatchesBruteForceOnRandomSegments) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  constexpr int kSteps = 100;
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 p0(u(rng), u(rng), u(rng)), p1(u(rng), u(rng), u(rng));
    const Vec3 q0(u(rng), u(rng), u(rng)), q1(u(rng), u(rng), u(rng));
    float best = 1e30f;
    for (int i = 0; i <= kSteps; ++i)
      for (int j = 0; j <= kSteps; ++j) {
        const float s = static_cast<float>(i) / kSteps;
        const float t = static_cast<float>(j) / kSteps;
        best = std::min(best, (p0 + (p1 - p0) * s - q0 - (q1 - q0) * t).squaredNorm());
      }
    const auto c = closest_between_segments(p0, p1, q0, q1);
    EXPECT_LE(c.distance_sq, best + 1e-5f);
    // Never closer than the true minimum: the grid is within 2 x 0.01 x 2 of it (segments < 3.5).
    const float grid = 0.07f;
    const float true_min = std::max(0.0f, std::sqrt(best) - grid);
    EXPECT_GE(c.distance_sq, true_min * true_min - 1e-5f);
    // And the reported parameters give the reported distance.
    const Vec3 gap = p0 + (p1 - p0) * c.s - q0 - (q1 - q0) * c.t;
    EXPECT_NEAR(gap.squaredNorm(), c.distance_sq, 1e-5f);
  }
}

// --- Ordinary poses pass ------------------------------------------------------------------------

TEST(Constraints, OrdinaryPosesAreFeasible) {
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    EXPECT_EQ(violations(pose_from(standing_dirs()), body), "") << "standing";
    EXPECT_EQ(violations(pose_from(t_pose_dirs()), body), "") << "T-pose";
    EXPECT_EQ(violations(pose_from(arms_forward_dirs()), body), "") << "arms forward";
  }
}

TEST(Constraints, EverydayAndDancePosesAreFeasible) {
  std::vector<std::pair<const char*, Directions>> poses;
  Directions d = standing_dirs();
  // Arms folded across the chest: upper arms down and slightly forward, forearms across, the left
  // wrist pressed against the right forearm (axes 0.82 of the summed full-size radii apart).
  d[link::left_upper_arm] = Vec3(0, -1, 0.45f);
  d[link::right_upper_arm] = Vec3(0, -1, 0.45f);
  d[link::left_forearm] = Vec3(-1, 0.1f, 0.12f);
  d[link::right_forearm] = Vec3(1, 0.35f, 0.3f);
  poses.emplace_back("arms folded", d);
  // Legs together: knees touching (0.84 of the summed full-size radii apart), feet together.
  d = standing_dirs();
  d[link::left_thigh] = Vec3(-0.27f, -1, 0);
  d[link::right_thigh] = Vec3(0.27f, -1, 0);
  poses.emplace_back("legs together", d);
  // Hands on hips, elbows out.
  d = standing_dirs();
  d[link::left_upper_arm] = Vec3(1, -1, -0.1f);
  d[link::left_forearm] = Vec3(-0.6f, -1, 0.1f);
  d[link::right_upper_arm] = Vec3(-1, -1, -0.1f);
  d[link::right_forearm] = Vec3(0.6f, -1, 0.1f);
  poses.emplace_back("hands on hips", d);
  // Arms overhead (fifth position): upper arms up and out, forearms curving in above the head.
  d = standing_dirs();
  d[link::left_upper_arm] = Vec3(0.4f, 1, 0.2f);
  d[link::left_forearm] = Vec3(-0.6f, 1, 0.1f);
  d[link::right_upper_arm] = Vec3(-0.4f, 1, 0.2f);
  d[link::right_forearm] = Vec3(0.6f, 1, 0.1f);
  poses.emplace_back("arms overhead", d);
  // Sitting on a chair: thighs forward, shanks down, hands on the knees.
  d = standing_dirs();
  d[link::left_thigh] = d[link::right_thigh] = kFront;
  d[link::left_shank] = d[link::right_shank] = kDown;
  d[link::left_upper_arm] = d[link::right_upper_arm] = Vec3(0, -1, 0.4f);
  d[link::left_forearm] = d[link::right_forearm] = Vec3(0, -0.25f, 1);
  poses.emplace_back("sitting", d);
  // Deep squat: thighs forward and a little down, shanks back and down (knee flexion ~150 deg).
  d = standing_dirs();
  d[link::left_thigh] = d[link::right_thigh] = Vec3(0, -0.2f, 1);
  d[link::left_shank] = d[link::right_shank] = Vec3(0, -0.55f, -1);
  poses.emplace_back("deep squat", d);
  // Grand plié in turnout: thighs down and out, knees over the toes pointing sideways.
  d = standing_dirs();
  d[link::left_thigh] = Vec3(1, -0.7f, 0.1f);
  d[link::left_shank] = Vec3(-0.3f, -1, 0);
  d[link::right_thigh] = Vec3(-1, -0.7f, 0.1f);
  d[link::right_shank] = Vec3(0.3f, -1, 0);
  poses.emplace_back("turned-out plie", d);
  // Arabesque: working leg straight back, torso tilted forward, arms forward and to the side.
  d = standing_dirs();
  d[link::torso] = Vec3(0, -1, -0.35f);  // neck ahead of the waist
  d[link::head] = Vec3(0, 1, 0.3f);
  d[link::right_thigh] = d[link::right_shank] = kBack;
  d[link::left_upper_arm] = d[link::left_forearm] = Vec3(0, 0.2f, 1);
  d[link::right_upper_arm] = d[link::right_forearm] = Vec3(-1, 0.1f, -0.2f);
  poses.emplace_back("arabesque", d);
  // Penché arabesque: torso down in front, working leg straight up behind.
  d = standing_dirs();
  d[link::torso] = Vec3(0, 0.3f, -1);  // waist behind and above the neck... the neck is low
  d[link::head] = Vec3(0, -0.3f, 1);
  d[link::right_thigh] = d[link::right_shank] = Vec3(0, 1, -0.15f);
  poses.emplace_back("penche", d);
  // Kneeling upright: thighs down, shanks back along the floor.
  d = standing_dirs();
  d[link::left_shank] = d[link::right_shank] = kBack;
  poses.emplace_back("kneeling", d);
  // Head bowed and tilted, shoulders shrugged.
  d = standing_dirs();
  d[link::head] = Vec3(0.3f, 1, 0.8f);
  d[link::left_clavicle] = Vec3(1, 0.5f, 0.1f);
  d[link::right_clavicle] = Vec3(-1, 0.5f, 0.1f);
  poses.emplace_back("head bowed, shrug", d);
  for (const auto& [name, dirs] : poses)
    EXPECT_EQ(violations(pose_from(dirs), BodyKind::full), "") << name;
}

TEST(Constraints, FeasibilityDoesNotDependOnWhereTheBodyFaces) {
  // A dancer can turn anywhere: rotating the whole pose changes no answer.
  const std::vector<Directions> poses{standing_dirs(), t_pose_dirs(), arms_forward_dirs()};
  for (const Directions& d : poses) {
    const Joints3 p = pose_from(d);
    for (float yaw = 0.0f; yaw < 360.0f; yaw += 30.0f) {
      for (float pitch : {-60.0f, 0.0f, 45.0f}) {
        const Eigen::Matrix3f rot = (Eigen::AngleAxisf(pitch * kPi / 180, Vec3::UnitX()) *
                                     Eigen::AngleAxisf(yaw * kPi / 180, Vec3::UnitY()))
                                        .toRotationMatrix();
        EXPECT_EQ(violations(transformed(p, rot, 1.0f), BodyKind::full), "")
            << "yaw " << yaw << " pitch " << pitch;
      }
    }
  }
}

// --- Hand-made infeasible poses -----------------------------------------------------------------

TEST(Constraints, ElbowBentPastItsLimitIsRejected) {
  Directions d = standing_dirs();
  d[link::left_upper_arm] = kFront;  // pointing at the camera
  // Forearm at an included angle of 170 deg: folded back almost onto the upper arm.
  d[link::left_forearm] = Vec3(std::sin(170 * kPi / 180), 0, std::cos(170 * kPi / 180));
  const Joints3 p = pose_from(d);
  EXPECT_FALSE(feasible("left_elbow_flexion", p));
  EXPECT_EQ(violations(p, BodyKind::upper), "left_elbow_flexion ");
}

TEST(Constraints, ElbowLimitIsAt155Degrees) {
  for (float angle : {0.0f, 90.0f, 150.0f, 154.0f}) {
    Directions d = standing_dirs();
    d[link::left_upper_arm] = kFront;
    d[link::left_forearm] = Vec3(std::sin(angle * kPi / 180), 0, std::cos(angle * kPi / 180));
    EXPECT_TRUE(feasible("left_elbow_flexion", pose_from(d))) << angle;
  }
  Directions d = standing_dirs();
  d[link::right_upper_arm] = kFront;
  d[link::right_forearm] = Vec3(-std::sin(156 * kPi / 180), 0, std::cos(156 * kPi / 180));
  EXPECT_FALSE(feasible("right_elbow_flexion", pose_from(d)));
}

TEST(Constraints, KneeLimitIsAt160Degrees) {
  const auto knee_at = [](float angle) {
    Directions d = standing_dirs();
    d[link::left_thigh] = kFront;  // thigh raised forward
    // Shank bent down and back from the thigh line by `angle`.
    const float a = angle * kPi / 180;
    d[link::left_shank] = Vec3(0, -std::sin(a), std::cos(a));
    return pose_from(d);
  };
  EXPECT_TRUE(feasible("left_knee_flexion", knee_at(90)));
  EXPECT_TRUE(feasible("left_knee_flexion", knee_at(159)));
  EXPECT_FALSE(feasible("left_knee_flexion", knee_at(161)));
}

TEST(Constraints, KneeBentForwardIsRejected) {
  // Camera-facing body, straight thigh, shank going forward (toward the camera) from the knee.
  Directions d = standing_dirs();
  d[link::left_shank] = Vec3(0, -0.5f, 0.866f);
  const Joints3 p = pose_from(d);
  EXPECT_FALSE(feasible("left_knee_direction", p));
  EXPECT_EQ(violations(p, BodyKind::full), "left_knee_direction ");
  // The same bend backward is an ordinary knee.
  d[link::left_shank] = Vec3(0, -0.5f, -0.866f);
  EXPECT_EQ(violations(pose_from(d), BodyKind::full), "");
}

TEST(Constraints, KneeTurnedOutSidewaysPassesButTurnedInFarIsRejected) {
  Directions d = standing_dirs();
  // Left knee bent in the frontal plane, pointing out to the dancer's left: turnout.
  d[link::left_thigh] = Vec3(0.5f, -0.866f, 0);
  d[link::left_shank] = Vec3(-0.5f, -0.866f, 0);
  EXPECT_TRUE(feasible("left_knee_direction", pose_from(d)));
  // Right knee the same way: pointing out to the dancer's right (-x).
  d[link::right_thigh] = Vec3(-0.5f, -0.866f, 0);
  d[link::right_shank] = Vec3(0.5f, -0.866f, 0);
  EXPECT_TRUE(feasible("right_knee_direction", pose_from(d)));
  // Knee pointing across the body (90 deg internal rotation): rejected.
  d = standing_dirs();
  d[link::left_thigh] = Vec3(-0.3f, -0.954f, 0);
  d[link::left_shank] = Vec3(0.7f, -0.714f, 0);
  EXPECT_FALSE(feasible("left_knee_direction", pose_from(d)));
}

TEST(Constraints, ForearmThroughTheTorsoIsRejected) {
  Directions d = standing_dirs();
  // Upper arm hanging, forearm straight across through the body at chest height.
  d[link::left_forearm] = kLeft;
  Joints3 p = pose_from(d);
  EXPECT_FALSE(feasible("left_forearm_vs_torso", p));
  // The wrist placed inside the chest: behind the chest surface, at the torso's depth.
  d = standing_dirs();
  d[link::left_upper_arm] = Vec3(0, -0.5f, 0.866f);
  p = pose_from(d);
  p[index(Joint::left_wrist)] = Vec3(10, -150, 20);  // chest surface is ~72 px in front of the axis
  EXPECT_FALSE(feasible("left_forearm_vs_torso", p));
  // The same forearm in front of the chest, hand touching it, is fine.
  p[index(Joint::left_wrist)] = Vec3(10, -150, 95);
  EXPECT_TRUE(feasible("left_forearm_vs_torso", p));
}

TEST(Constraints, ForearmThroughTheHeadIsRejected) {
  Joints3 p = pose_from(standing_dirs());
  const Vec3 top = p[index(Joint::head)];
  p[index(Joint::left_elbow)] = top + Vec3(60, -60, 100);
  p[index(Joint::left_wrist)] = top + Vec3(-30, -70, 0);  // inside the skull
  EXPECT_FALSE(feasible("left_forearm_vs_head", p));
  p[index(Joint::left_wrist)] = top + Vec3(0, 40, 0);  // resting on top of the head
  EXPECT_TRUE(feasible("left_forearm_vs_head", p));
}

TEST(Constraints, LimbsThroughEachOtherAreRejected) {
  Directions d = standing_dirs();
  // Forearms crossing at the same depth: one passes through the other.
  d[link::left_upper_arm] = d[link::right_upper_arm] = Vec3(0, -1, 1);
  d[link::left_forearm] = Vec3(-1, 0, 0);
  d[link::right_forearm] = Vec3(1, 0, 0);
  EXPECT_FALSE(feasible("forearm_vs_forearm", pose_from(d)));
  // Arms folded with the left wrist sunk into the right forearm (0.58 of the summed radii apart):
  // real motion capture has pressed-together limbs this close (see kCapsuleTolerance), so it
  // passes.
  d = standing_dirs();
  d[link::left_upper_arm] = d[link::right_upper_arm] = Vec3(0, -1, 0.45f);
  d[link::left_forearm] = Vec3(-1, 0.12f, 0.15f);
  d[link::right_forearm] = Vec3(1, 0.32f, 0.25f);
  EXPECT_TRUE(feasible("forearm_vs_forearm", pose_from(d)));
  // Thighs crossing through each other.
  d = standing_dirs();
  d[link::left_thigh] = Vec3(-0.6f, -1, 0);
  d[link::right_thigh] = Vec3(0.6f, -1, 0);
  EXPECT_FALSE(feasible("thigh_vs_thigh", pose_from(d)));
  // Shanks crossing through each other.
  d = standing_dirs();
  d[link::left_shank] = Vec3(-0.6f, -1, 0);
  d[link::right_shank] = Vec3(0.6f, -1, 0);
  EXPECT_FALSE(feasible("shank_vs_shank", pose_from(d)));
  // Hand reaching through the middle of the thigh.
  d = standing_dirs();
  Joints3 p = pose_from(d);
  const Vec3 mid_thigh = 0.5f * (p[index(Joint::left_hip)] + p[index(Joint::left_knee)]);
  p[index(Joint::left_wrist)] = mid_thigh + Vec3(0, 0, -10);
  p[index(Joint::left_elbow)] = mid_thigh + Vec3(0, 60, 130);
  EXPECT_FALSE(feasible("left_forearm_vs_left_thigh", p));
  EXPECT_TRUE(feasible("left_forearm_vs_right_thigh", p));
}

TEST(Constraints, ArmStraightBehindACameraFacingBodyIsRejected) {
  Directions d = standing_dirs();
  d[link::left_upper_arm] = kBack;
  d[link::left_forearm] = kBack;
  const Joints3 p = pose_from(d);
  EXPECT_FALSE(feasible("left_shoulder_extension", p));
  EXPECT_EQ(violations(p, BodyKind::upper), "left_shoulder_extension ");
  // Arm down and 45 deg back is an ordinary shoulder extension.
  d[link::left_upper_arm] = d[link::left_forearm] = Vec3(0, -1, -1);
  EXPECT_TRUE(feasible("left_shoulder_extension", pose_from(d)));
  // T-pose arm swung 80 deg back (horizontal extension): rejected.
  d[link::left_upper_arm] = d[link::left_forearm] = Vec3(0.17f, 0, -0.98f);
  EXPECT_FALSE(feasible("left_shoulder_extension", pose_from(d)));
}

TEST(Constraints, FrontAndBackFollowTheBodyNotTheCamera) {
  // Facing away from the camera, an arm pointing at the camera is behind the body.
  Directions d = t_pose_dirs();
  for (Vec3& v : d) v = Vec3(-v.x(), v.y(), -v.z());  // turned 180 deg about the vertical
  d[link::left_upper_arm] = d[link::left_forearm] = kFront;
  EXPECT_FALSE(feasible("left_shoulder_extension", pose_from(d)));
  d[link::left_upper_arm] = d[link::left_forearm] = kBack;
  EXPECT_TRUE(feasible("left_shoulder_extension", pose_from(d)));
}

TEST(Constraints, HeadAndClaviclesOutOfRangeAreRejected) {
  Directions d = standing_dirs();
  d[link::head] = Vec3(0, -0.2f, 1);  // head folded 100 deg forward
  EXPECT_FALSE(feasible("head_vs_torso", pose_from(d)));
  d[link::head] = Vec3(0, 0.6f, -1);  // 59 deg back: within extension
  EXPECT_TRUE(feasible("head_vs_torso", pose_from(d)));
  d[link::head] = Vec3(1, 0.3f, 0);  // 73 deg to the side: past lateral bending
  EXPECT_FALSE(feasible("head_vs_torso", pose_from(d)));
  d = standing_dirs();
  d[link::left_clavicle] = Vec3(0.3f, 1, 0);  // shoulder 73 deg up
  EXPECT_FALSE(feasible("left_clavicle_elevation", pose_from(d)));
  d = standing_dirs();
  d[link::right_clavicle] = Vec3(-0.5f, -1, 0);  // shoulder 63 deg down
  EXPECT_FALSE(feasible("right_clavicle_elevation", pose_from(d)));
  d = standing_dirs();
  d[link::left_clavicle] = Vec3(0.5f, 0, 1);  // both shoulders far forward: 53 deg apart
  d[link::right_clavicle] = Vec3(-0.5f, 0, 1);
  EXPECT_FALSE(feasible("clavicles_opposite", pose_from(d)));
}

TEST(Constraints, ThighBehindAndAboveTheTrunkIsRejected) {
  Directions d = standing_dirs();
  d[link::left_thigh] = Vec3(0, 0.7f, -1);  // behind the body, 35 deg above horizontal
  EXPECT_FALSE(feasible("left_hip_extension", pose_from(d)));
  d[link::left_thigh] = Vec3(0, -0.3f, -1);  // an arabesque, a little low
  EXPECT_TRUE(feasible("left_hip_extension", pose_from(d)));
  d[link::left_thigh] = Vec3(0, 0.7f, 1);  // in front and high: a kick
  EXPECT_TRUE(feasible("left_hip_extension", pose_from(d)));
}

// --- Degenerate geometry and scale ---------------------------------------------------------------

TEST(Constraints, DegenerateGeometryIsFeasible) {
  Joints3 zero{};
  for (auto& j : zero) j.setZero();
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    EXPECT_EQ(violations(zero, body), "");
    EXPECT_EQ(violations(zero, body, 0.0f), "");
  }
  // Unknown scale: collisions cannot be judged, so they pass.
  Directions d = standing_dirs();
  d[link::left_forearm] = kLeft;  // through the torso
  EXPECT_TRUE(feasible("left_forearm_vs_torso", pose_from(d), 0.0f));
  // Links not measured yet (length 0) collapse joints onto their parents: the elbow lands on the
  // neck, inside the torso. Collisions on such chains are not judged.
  Joints3 p = pose_from(standing_dirs());
  for (Joint j : {Joint::left_shoulder, Joint::left_elbow}) p[index(j)].setZero();
  p[index(Joint::left_wrist)] = Vec3(0, -146, 0);
  EXPECT_EQ(violations(p, BodyKind::full), "");
  // Shoulder line along the torso: no facing, so no shoulder or head verdict.
  d = standing_dirs();
  d[link::left_clavicle] = kUp;
  d[link::right_clavicle] = kDown;
  d[link::left_upper_arm] = kBack;
  EXPECT_TRUE(feasible("left_shoulder_extension", pose_from(d)));
}

TEST(Constraints, ScalingThePoseAndHeightTogetherChangesNothing) {
  std::mt19937 rng(11);
  std::normal_distribution<float> n(0.0f, 1.0f);
  const auto all = all_constraints(BodyKind::full);
  int rejected = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    Directions d{};
    for (Vec3& v : d) v = Vec3(n(rng), n(rng), n(rng));
    const Joints3 p = pose_from(d);
    for (float scale : {2.0f, 0.25f}) {
      const Joints3 q = transformed(p, Eigen::Matrix3f::Identity(), scale);
      for (const BodyConstraint& c : all) {
        const bool a = c.feasible(p, {kH});
        rejected += a ? 0 : 1;
        EXPECT_EQ(a, c.feasible(q, {kH * scale})) << c.name << " trial " << trial;
      }
    }
  }
  EXPECT_GT(rejected, 0);  // the random poses do exercise rejections
}

// --- Masks
// ----------------------------------------------------------------------------------------

// Whether joint j lies below link l (its chain from the neck passes through l).
bool below(int l, Joint j) {
  for (int k = link_to(j); k >= 0; k = link_to(kLinks[k].parent))
    if (k == l) return true;
  return false;
}

// The pose with link l's depth offset changed by dz (its whole subtree moves with it).
Joints3 shifted(const Joints3& p, int l, float dz) {
  Joints3 q = p;
  for (int j = 0; j < kJointCount; ++j)
    if (below(l, static_cast<Joint>(j))) q[j].z() += dz;
  return q;
}
Joints3 flipped(const Joints3& p, int l) {
  const float dz = p[index(kLinks[l].child)].z() - p[index(kLinks[l].parent)].z();
  return shifted(p, l, -2.0f * dz);
}

// Random poses with links spread over all directions, many near the image plane or the depth
// axis, as the generator sees them.
Joints3 random_pose(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Directions d = standing_dirs();
  for (Vec3& v : d) {
    const float mix = u(rng);
    v = (mix < 0.3f ? v : Vec3::Zero()) + Vec3(n(rng), n(rng), n(rng)) * (mix < 0.3f ? 0.5f : 1.0f);
  }
  return pose_from(d);
}

TEST(ConstraintMasks, EveryMaskIsAClosedChainFromTheNeck) {
  for (const BodyConstraint& c : all_constraints(BodyKind::full)) {
    EXPECT_NE(c.links, 0) << c.name;
    EXPECT_LE(std::popcount(static_cast<unsigned>(c.links)), 8) << c.name;
    for (int l = 0; l < kMaxLinks; ++l) {
      if (!(c.links >> l & 1U)) continue;
      const int parent_link = link_to(kLinks[l].parent);
      if (parent_link >= 0) {
        EXPECT_TRUE(c.links >> parent_link & 1U) << c.name << " link " << l;
      }
    }
  }
  for (const BodyConstraint& c : all_constraints(BodyKind::upper))
    EXPECT_EQ(c.links >> link_count(BodyKind::upper), 0) << c.name;
}

TEST(ConstraintMasks, LinksOutsideTheMaskNeverChangeTheAnswer) {
  std::mt19937 rng(3);
  std::normal_distribution<float> n(0.0f, 300.0f);
  const auto all = all_constraints(BodyKind::full);
  for (int trial = 0; trial < 600; ++trial) {
    const Joints3 p = random_pose(rng);
    for (const BodyConstraint& c : all) {
      const bool base = c.feasible(p, {kH});
      for (int l = 0; l < kMaxLinks; ++l) {
        if (c.links >> l & 1U) continue;
        EXPECT_EQ(base, c.feasible(flipped(p, l), {kH})) << c.name << " flip link " << l;
        EXPECT_EQ(base, c.feasible(shifted(p, l, n(rng)), {kH})) << c.name << " shift link " << l;
      }
    }
  }
}

TEST(ConstraintMasks, EveryLeafLinkOfAMaskCanChangeTheAnswer) {
  // A mask is a chain closure; its leaves are the links the predicate reads directly. Each must
  // matter for some pose, or the mask is wider than the predicate.
  const auto all = all_constraints(BodyKind::full);
  struct Leaf {
    std::size_t constraint;
    int link;
  };
  std::vector<Leaf> unseen;
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (int l = 0; l < kMaxLinks; ++l) {
      if (!(all[i].links >> l & 1U)) continue;
      bool leaf = true;  // no other mask link hangs below l
      for (int k = 0; k < kMaxLinks; ++k)
        if (k != l && (all[i].links >> k & 1U) && below(l, kLinks[k].child)) leaf = false;
      if (leaf) unseen.push_back({i, l});
    }
  }
  std::mt19937 rng(5);
  std::normal_distribution<float> n(0.0f, 300.0f);
  for (int trial = 0; trial < 50000 && !unseen.empty(); ++trial) {
    const Joints3 p = random_pose(rng);
    std::erase_if(unseen, [&](const Leaf& leaf) {
      const BodyConstraint& c = all[leaf.constraint];
      const bool base = c.feasible(p, {kH});
      return c.feasible(flipped(p, leaf.link), {kH}) != base ||
             c.feasible(shifted(p, leaf.link, n(rng)), {kH}) != base;
    });
  }
  for (const Leaf& leaf : unseen)
    ADD_FAILURE() << all[leaf.constraint].name << " never depends on its leaf link " << leaf.link;
}

TEST(ConstraintMasks, NamesAreUniqueAndListsNest) {
  const auto upper = all_constraints(BodyKind::upper);
  const auto full = all_constraints(BodyKind::full);
  for (std::size_t i = 0; i < full.size(); ++i)
    for (std::size_t j = i + 1; j < full.size(); ++j)
      EXPECT_NE(std::string_view(full[i].name), std::string_view(full[j].name));
  const auto limits_upper = joint_limit_constraints(BodyKind::upper);
  const auto limits_full = joint_limit_constraints(BodyKind::full);
  ASSERT_LE(limits_upper.size(), limits_full.size());
  for (std::size_t i = 0; i < limits_upper.size(); ++i)
    EXPECT_EQ(limits_upper[i].name, limits_full[i].name);
  EXPECT_GT(upper.size(), 0u);
}

}  // namespace
}  // namespace mocap
