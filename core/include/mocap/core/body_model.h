// The stick-figure body model: joints, links and branches, rooted at the neck (paper §3.1, §4.2).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace mocap {

// Joint names and their order are part of the interface (CSV columns, JSON keys, --map files).
enum class Joint : std::uint8_t {
  head,
  neck,
  left_shoulder,
  right_shoulder,
  left_elbow,
  right_elbow,
  left_wrist,
  right_wrist,
  waist,
  left_hip,
  right_hip,
  left_knee,
  right_knee,
  left_ankle,
  right_ankle,
};
inline constexpr int kJointCount = 15;
inline constexpr int kUpperJointCount = 9;  // head .. waist

// The upper body is the paper's model (8 links); the full body adds hips, knees and ankles (14).
enum class BodyKind : std::uint8_t { upper, full };

// Branches hang off the neck. A cost that is a sum over joints splits exactly into one term per
// branch, because the neck is the origin of every joint's depth.
enum class Branch : std::uint8_t { head, left_arm, right_arm, torso };
inline constexpr int kBranchCount = 4;

struct Link {
  Joint parent;
  Joint child;
  Branch branch;
};

// Links are numbered so that each branch's links are contiguous and every link comes after its
// parent link; bit i of a flip mask is link i. The upper body uses links 0..7.
inline constexpr int kMaxLinks = 14;
inline constexpr std::array<Link, kMaxLinks> kLinks{{
    {Joint::neck, Joint::head, Branch::head},                        // 0
    {Joint::neck, Joint::left_shoulder, Branch::left_arm},           // 1
    {Joint::left_shoulder, Joint::left_elbow, Branch::left_arm},     // 2
    {Joint::left_elbow, Joint::left_wrist, Branch::left_arm},        // 3
    {Joint::neck, Joint::right_shoulder, Branch::right_arm},         // 4
    {Joint::right_shoulder, Joint::right_elbow, Branch::right_arm},  // 5
    {Joint::right_elbow, Joint::right_wrist, Branch::right_arm},     // 6
    {Joint::neck, Joint::waist, Branch::torso},                      // 7
    {Joint::waist, Joint::left_hip, Branch::torso},                  // 8
    {Joint::waist, Joint::right_hip, Branch::torso},                 // 9
    {Joint::left_hip, Joint::left_knee, Branch::torso},              // 10
    {Joint::right_hip, Joint::right_knee, Branch::torso},            // 11
    {Joint::left_knee, Joint::left_ankle, Branch::torso},            // 12
    {Joint::right_knee, Joint::right_ankle, Branch::torso},          // 13
}};

// Named link indices, for code that needs one link in particular.
namespace link {
inline constexpr int head = 0, left_clavicle = 1, left_upper_arm = 2, left_forearm = 3,
                     right_clavicle = 4, right_upper_arm = 5, right_forearm = 6, torso = 7,
                     left_pelvis = 8, right_pelvis = 9, left_thigh = 10, right_thigh = 11,
                     left_shank = 12, right_shank = 13;
}  // namespace link

constexpr int link_count(BodyKind body) { return body == BodyKind::upper ? 8 : kMaxLinks; }
constexpr int joint_count(BodyKind body) {
  return body == BodyKind::upper ? kUpperJointCount : kJointCount;
}
constexpr std::size_t index(Joint j) { return static_cast<std::size_t>(j); }

// First link and number of links of a branch in the given body.
struct BranchSpan {
  int first;
  int count;
};
constexpr BranchSpan branch_span(Branch b, BodyKind body) {
  switch (b) {
    case Branch::head: return {0, 1};
    case Branch::left_arm: return {1, 3};
    case Branch::right_arm: return {4, 3};
    case Branch::torso: return {7, body == BodyKind::upper ? 1 : 7};
  }
  return {0, 0};
}

// The link whose child is `j` (the neck has none: returns -1).
constexpr int link_to(Joint j) {
  for (int i = 0; i < kMaxLinks; ++i)
    if (kLinks[i].child == j) return i;
  return -1;
}

std::string_view joint_name(Joint j);
std::optional<Joint> joint_from_name(std::string_view name);
std::optional<BodyKind> body_from_name(std::string_view name);
std::string_view body_name(BodyKind body);
// "neck-head", "left_elbow-left_wrist", ...: how links are named in reports.
std::string link_name(int link);
std::optional<int> link_from_name(std::string_view name);

// Coordinates. 2D joints are image pixels: u right, v down. 3D joints are in the camera frame, in
// pixels of the same image: x right, y up, z toward the camera, so a point (x, y, z) is seen at
// (u, v) = (x, -y). The camera is orthographic (paper §4, assumption 2).
using Joints2 = std::array<Eigen::Vector2f, kJointCount>;
using Joints3 = std::array<Eigen::Vector3f, kJointCount>;

}  // namespace mocap
