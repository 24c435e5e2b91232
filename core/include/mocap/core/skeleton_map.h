// Which joint of a BVH clip stands for each joint of the body model, and the model's joints per
// frame from that choice.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "mocap/core/body_model.h"
#include "mocap/core/bvh.h"
#include "mocap/core/result.h"

namespace mocap {

struct SkeletonMap {
  // Index into BvhClip::joints for each model joint (by Joint), -1 if unmapped.
  std::array<int, kJointCount> source = [] {
    std::array<int, kJointCount> unmapped{};
    unmapped.fill(-1);
    return unmapped;
  }();
  // The built-in naming convention that matched best ("cgspeed MotionBuilder", "Mixamo",
  // "cgspeed 3dsMax", "Daz/Poser", "Bandai-Namco"), or "none" when only overrides mapped joints.
  // Points to a static string.
  std::string_view convention = "none";
  // Where the clip does not give the top of the head (see map_skeleton), the top is this far from
  // the head point `source[head]`, in that joint's frame (clip units); zero where it does.
  Eigen::Vector3d head_top_offset = Eigen::Vector3d::Zero();
};

// Maps a clip's skeleton onto the model's joints with a built-in table of common naming
// conventions, matched case-insensitively; a namespace prefix such as "mixamorig:" is ignored.
// The convention that maps the most joints wins (ties: the one using more first choices).
// Model joints stand for:
//  - head: top of the head, i.e. the head joint's End Site when there is one ("Head:end"). Where
//    the head joint has no End Site (Daz/Poser clips: only eye joints below it) or one of zero
//    length (five of the eight Bandai-Namco clips), the top is placed along the head bone's rest
//    direction, turned with the head, at 0.070 of the bone chain from the head joint to the left
//    ankle: the share of the skeletons that give a head End Site (see skeleton_map.cc). Not for
//    a head named by an override;
//  - neck: the base of the neck, chosen so that the neck-to-shoulder links stay rigid where the
//    skeleton allows it (MotionBuilder/Mixamo "Neck", 3dsMax "lowerneck", Daz "neck", Bandai
//    "Neck"); it may sit somewhat below or above the shoulders' height (see skeleton_map.cc);
//  - shoulders: the glenohumeral (upper-arm) joints, never the clavicle joints;
//  - waist: the pelvis / root hips joint; hips: the thigh joints; then knees, ankles.
// `overrides` maps model joint names (joint_name()) to clip joint names, case-insensitively;
// "X:end" names the End Site of joint X. Overrides win over the table.
// Errors: an override naming an unknown model joint or clip joint (all such names are listed),
// or a joint that `body` needs and nothing maps (the missing joints and the clip's joint names are
// listed). Allocates; never throws.
Result<SkeletonMap> map_skeleton(
    const BvhClip& clip, BodyKind body,
    const std::vector<std::pair<std::string, std::string>>& overrides = {});

// The model's joints from one frame's forward kinematics (`world` and `world_rotation` from
// forward_kinematics); unmapped joints, and source indices outside `world`, are NaN. Allocates
// nothing.
Joints3 pick_model_joints(const SkeletonMap& map, const std::vector<Eigen::Vector3d>& world,
                          const std::vector<Eigen::Matrix3d>& world_rotation);

// The model's joints for every frame of the clip, in clip units and clip axes (BVH files are
// normally Y up), converted to float. Unmapped joints are NaN. Allocates the result.
std::vector<Joints3> model_positions(const BvhClip& clip, const SkeletonMap& map);

}  // namespace mocap
