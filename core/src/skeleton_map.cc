// Mapping BVH skeletons of the common naming conventions onto the body model's joints.
#include "mocap/core/skeleton_map.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <optional>

namespace mocap {
namespace {

constexpr int kMaxCandidates = 3;
constexpr std::size_t kMaxListedNames = 200;  // clip joint names quoted in an error message

// Head joint to top of the head, as a share of the bone chain (sum of OFFSET lengths) from the
// head joint to the left ankle, in the skeletons that give the top as the head's End Site: the
// 32 MotionBuilder clips of cmu_more measure 0.069-0.072 (median 0.070); Bandai-Namco's
// dataset-1 bye, byebye and guide (10 cm End Site) 0.074. Skeletons without it put the head
// point at the skull's base (Bandai-Namco's other clips, 6.5 cm above their neck joint; the Daz
// head, 7 cm above its neck), so the top moves up by about 7 % of the body's height, and the
// neck-head link then points as it does in the prior's other training clips.
constexpr double kHeadTopShareOfChain = 0.070;

struct Convention {
  std::string_view name;
  // Clip joint names for each model joint (Joint order), best first; "" = no more candidates.
  std::array<std::array<std::string_view, kMaxCandidates>, kJointCount> joints;
};

// The joint choices are explained in skeleton_map.h. The neck is chosen so that the clavicle
// links (neck to shoulders) stay rigid: the model treats link lengths as constant (paper §4), and
// an evaluation truth whose clavicles stretch is one no reconstruction can fit. Notes per
// convention (lengths measured over the clips in shared/data/mocap):
//  - cgspeed MotionBuilder (CMU conversions, HumanIK-style names): "LeftShoulder" is the
//    clavicle, "LeftArm" the glenohumeral joint. "Neck" has a zero OFFSET from Spine1, the root
//    of both clavicles, so neck-to-shoulder lengths are constant; it sits 0.5-1.3 units (CMU
//    units, ~6.9 cm each at 1.62 m head to ankle) below the midpoint of the shoulders. "Neck1"
//    is nearer the shoulders' height but those links would stretch by 20-27 %.
//  - Mixamo: the MotionBuilder names, with the top of the head as its own joint HeadTop_End.
//  - cgspeed 3dsMax: "LeftShoulder" is the glenohumeral joint, "LeftCollar" the clavicle.
//    "lowerneck" has a zero OFFSET from Chest2, the clavicles' root: the same point as
//    MotionBuilder's "Neck" in the same CMU data, rigid with the shoulders, ~1.4 units below
//    their midpoint (as "Neck" is in MB clip 01_01). The 3dsMax "Neck" is within ~0.3 units of
//    the shoulders' height but hangs off lowerneck's rotation, so the clavicle links would
//    stretch by 10-12 %. Override neck=Neck to get that point instead.
//  - Daz/Poser (cgspeed Daz conversions and the three.js example clips): "lShldr" is the
//    glenohumeral joint, "lCollar" the clavicle; "neck" is a child of chest like the collars, so
//    rigid with them, ~5 units (cm) above the shoulders' midpoint. The cgspeed Daz head has no
//    End Site (only eye joints below it): the "head" joint is ~7 cm above the neck, and the top
//    of the head is placed above it (kHeadTopShareOfChain). A cut-down three.js clip with no
//    head joint at all maps its neck End Site.
//  - Bandai-Namco: "Shoulder_L" is the clavicle, "UpperArm_L" the glenohumeral joint. "Neck" and
//    the clavicles both hang off Chest but from different points, so neck-to-shoulder lengths
//    vary with the clavicle rotation (up to ~20 % in the dance clip); no joint does better. The
//    root "joint_Root" stays at the origin and "Hips" carries the translation. The head's End
//    Site is 10 cm long in three clips and of zero length in the other five (kHeadTopShareOfChain).
constexpr std::array<Convention, 5> kConventions{{
    {"cgspeed MotionBuilder",
     {{{"Head:end", "Head"},
       {"Neck"},
       {"LeftArm"},
       {"RightArm"},
       {"LeftForeArm"},
       {"RightForeArm"},
       {"LeftHand"},
       {"RightHand"},
       {"Hips"},
       {"LeftUpLeg"},
       {"RightUpLeg"},
       {"LeftLeg"},
       {"RightLeg"},
       {"LeftFoot"},
       {"RightFoot"}}}},
    {"Mixamo",
     {{{"HeadTop_End", "Head:end", "Head"},
       {"Neck"},
       {"LeftArm"},
       {"RightArm"},
       {"LeftForeArm"},
       {"RightForeArm"},
       {"LeftHand"},
       {"RightHand"},
       {"Hips"},
       {"LeftUpLeg"},
       {"RightUpLeg"},
       {"LeftLeg"},
       {"RightLeg"},
       {"LeftFoot"},
       {"RightFoot"}}}},
    {"cgspeed 3dsMax",
     {{{"Head:end", "Head"},
       {"lowerneck", "Neck"},
       {"LeftShoulder"},
       {"RightShoulder"},
       {"LeftElbow"},
       {"RightElbow"},
       {"LeftWrist"},
       {"RightWrist"},
       {"Hips"},
       {"LeftHip"},
       {"RightHip"},
       {"LeftKnee"},
       {"RightKnee"},
       {"LeftAnkle"},
       {"RightAnkle"}}}},
    {"Daz/Poser",
     {{{"head:end", "head", "neck:end"},
       {"neck"},
       {"lShldr"},
       {"rShldr"},
       {"lForeArm"},
       {"rForeArm"},
       {"lHand"},
       {"rHand"},
       {"hip"},
       {"lThigh"},
       {"rThigh"},
       {"lShin"},
       {"rShin"},
       {"lFoot"},
       {"rFoot"}}}},
    {"Bandai-Namco",
     {{{"Head:end", "Head"},
       {"Neck"},
       {"UpperArm_L"},
       {"UpperArm_R"},
       {"LowerArm_L"},
       {"LowerArm_R"},
       {"Hand_L"},
       {"Hand_R"},
       {"Hips"},
       {"UpperLeg_L"},
       {"UpperLeg_R"},
       {"LowerLeg_L"},
       {"LowerLeg_R"},
       {"Foot_L"},
       {"Foot_R"}}}},
}};

std::string lowercase(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

// The name without a namespace prefix ("mixamorig:LeftArm" -> "LeftArm").
std::string_view without_namespace(std::string_view name) {
  const std::size_t colon = name.rfind(':');
  return colon == std::string_view::npos ? name : name.substr(colon + 1);
}

// Case-insensitive lookup of clip joints by full name, then by name without namespace.
class NameIndex {
 public:
  explicit NameIndex(const BvhClip& clip) {
    full_.reserve(clip.joints.size());
    base_.reserve(clip.joints.size());
    for (const BvhJoint& j : clip.joints) {
      full_.push_back(lowercase(j.name));
      const bool has_parent = j.parent >= 0 && static_cast<std::size_t>(j.parent) < base_.size();
      base_.push_back(j.end_site && has_parent ? base_[static_cast<std::size_t>(j.parent)] + ":end"
                                               : lowercase(without_namespace(j.name)));
    }
  }

  [[nodiscard]] int find(std::string_view name) const {
    const std::string key = lowercase(name);
    for (std::size_t i = 0; i < full_.size(); ++i) {
      if (full_[i] == key) return static_cast<int>(i);
    }
    const std::string base_key = lowercase(without_namespace_keep_end(name));
    for (std::size_t i = 0; i < base_.size(); ++i) {
      if (base_[i] == base_key) return static_cast<int>(i);
    }
    return -1;
  }

 private:
  // "ns:Head:end" -> "Head:end"; "ns:Head" -> "Head".
  static std::string_view without_namespace_keep_end(std::string_view name) {
    constexpr std::string_view kEnd = ":end";
    const bool end =
        name.size() > kEnd.size() && lowercase(name.substr(name.size() - kEnd.size())) == kEnd;
    if (!end) return without_namespace(name);
    const std::string_view joint = name.substr(0, name.size() - kEnd.size());
    const std::size_t colon = joint.rfind(':');
    return colon == std::string_view::npos ? name : name.substr(colon + 1);
  }

  std::vector<std::string> full_;
  std::vector<std::string> base_;
};

struct Match {
  std::array<int, kJointCount> source{};
  int mapped = 0;
  int first_choices = 0;
};

Match match(const Convention& convention, const NameIndex& names) {
  Match m;
  m.source.fill(-1);
  for (int j = 0; j < kJointCount; ++j) {
    const auto& candidates = convention.joints[static_cast<std::size_t>(j)];
    for (int c = 0; c < kMaxCandidates; ++c) {
      const std::string_view name = candidates[static_cast<std::size_t>(c)];
      if (name.empty()) break;
      const int found = names.find(name);
      if (found < 0) continue;
      m.source[static_cast<std::size_t>(j)] = found;
      ++m.mapped;
      if (c == 0) ++m.first_choices;
      break;
    }
  }
  return m;
}

std::string quoted(std::string_view s) {
  std::string out = "'";
  out += s;
  out += "'";
  return out;
}

std::string clip_joint_list(const BvhClip& clip) {
  std::string out;
  const std::size_t n = std::min(clip.joints.size(), kMaxListedNames);
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) out += ", ";
    out += clip.joints[i].name;
  }
  if (clip.joints.size() > n) out += ", ... (" + std::to_string(clip.joints.size() - n) + " more)";
  return out;
}

std::string model_joint_list() {
  std::string out;
  for (int j = 0; j < kJointCount; ++j) {
    if (j > 0) out += ", ";
    out += joint_name(static_cast<Joint>(j));
  }
  return out;
}

// Why `name` names no clip joint, for the override error.
std::string unknown_clip_joint(const BvhClip& clip, const NameIndex& names, std::string_view name) {
  constexpr std::string_view kEnd = ":end";
  if (name.size() > kEnd.size() && lowercase(name.substr(name.size() - kEnd.size())) == kEnd) {
    const std::string_view joint = name.substr(0, name.size() - kEnd.size());
    const int j = names.find(joint);
    if (j >= 0) {
      return "joint " + quoted(clip.joints[static_cast<std::size_t>(j)].name) +
             " has no End Site (" + quoted(name) + ")";
    }
  }
  return "no joint " + quoted(name) + " in the clip";
}

// A joint's parent, or -1 for a root. A parent must precede its child (parse_bvh checks it; a
// hand-built clip that breaks it is read as a root, as forward_kinematics does, so no walk loops).
int parent_of(const BvhClip& clip, int j) {
  const int p = clip.joints[static_cast<std::size_t>(j)].parent;
  return p < j ? p : -1;
}

// Sum of the OFFSET lengths on the path between joints a and b (through their common ancestor).
double chain_length(const BvhClip& clip, int a, int b) {
  std::vector<int> up_from_a;
  for (int j = a; j >= 0; j = parent_of(clip, j)) up_from_a.push_back(j);
  double length = 0;
  int j = b;
  while (j >= 0 && std::find(up_from_a.begin(), up_from_a.end(), j) == up_from_a.end()) {
    length += clip.joints[static_cast<std::size_t>(j)].offset.norm();
    j = parent_of(clip, j);
  }
  for (const int k : up_from_a) {
    if (k == j) break;
    length += clip.joints[static_cast<std::size_t>(k)].offset.norm();
  }
  return length;
}

// SkeletonMap::head_top_offset for a head mapped by the table (see skeleton_map.h).
Eigen::Vector3d missing_head_top(const BvhClip& clip, const SkeletonMap& map) {
  const int head = map.source[index(Joint::head)];
  const int ankle = map.source[index(Joint::left_ankle)];
  if (head < 0 || ankle < 0) return Eigen::Vector3d::Zero();
  const BvhJoint& point = clip.joints[static_cast<std::size_t>(head)];
  if (point.end_site && point.offset.norm() > 0) return Eigen::Vector3d::Zero();
  const int joint = point.end_site ? parent_of(clip, head) : head;  // the point turns with it
  if (joint < 0) return Eigen::Vector3d::Zero();
  // In BVH every joint's frame is its parent's at rest, so the bone into the head joint has its
  // OFFSET's direction in the head's own frame too.
  const Eigen::Vector3d bone = clip.joints[static_cast<std::size_t>(joint)].offset;
  if (bone.norm() == 0) return Eigen::Vector3d::Zero();
  return bone.normalized() * (kHeadTopShareOfChain * chain_length(clip, joint, ankle));
}

}  // namespace

Result<SkeletonMap> map_skeleton(
    const BvhClip& clip, BodyKind body,
    const std::vector<std::pair<std::string, std::string>>& overrides) {
  const NameIndex names(clip);

  SkeletonMap map;
  map.source.fill(-1);
  Match best;
  best.source.fill(-1);
  for (const Convention& convention : kConventions) {
    const Match m = match(convention, names);
    if (m.mapped > best.mapped ||
        (m.mapped == best.mapped && m.first_choices > best.first_choices)) {
      best = m;
      map.convention = convention.name;
    }
  }
  map.source = best.source;
  map.head_top_offset = missing_head_top(clip, map);

  std::string problems;
  bool unknown_model_joint = false;
  for (const auto& [model_name, clip_name] : overrides) {
    const std::optional<Joint> joint = joint_from_name(lowercase(model_name));
    const int source = names.find(clip_name);
    if (!joint) {
      problems +=
          (problems.empty() ? "" : "; ") + std::string("unknown model joint ") + quoted(model_name);
      unknown_model_joint = true;
    }
    if (source < 0) {
      problems += (problems.empty() ? "" : "; ") + unknown_clip_joint(clip, names, clip_name);
    }
    if (joint && source >= 0) {
      map.source[index(*joint)] = source;
      if (*joint == Joint::head) map.head_top_offset.setZero();
    }
  }
  if (!problems.empty()) {
    std::string message = "bad skeleton overrides: " + problems + ".";
    if (unknown_model_joint) message += " Model joints: " + model_joint_list() + ".";
    message += " Clip joints: " + clip_joint_list(clip) + ".";
    return Error{message};
  }

  std::string missing;
  for (int j = 0; j < joint_count(body); ++j) {
    if (map.source[static_cast<std::size_t>(j)] >= 0) continue;
    if (!missing.empty()) missing += ", ";
    missing += joint_name(static_cast<Joint>(j));
  }
  if (!missing.empty()) {
    return Error{"cannot map the " + std::string(body_name(body)) + " body's " + missing +
                 " onto this clip's skeleton (closest built-in naming convention: " +
                 std::string(best.mapped > 0 ? map.convention : "none") +
                 "). Clip joints: " + clip_joint_list(clip) +
                 ". Give overrides (model joint -> clip joint, 'X:end' for the End Site of X)."};
  }
  return map;
}

Joints3 pick_model_joints(const SkeletonMap& map, const std::vector<Eigen::Vector3d>& world,
                          const std::vector<Eigen::Matrix3d>& world_rotation) {
  Joints3 out;
  for (std::size_t j = 0; j < out.size(); ++j) {
    const int source = map.source[j];
    if (source >= 0 && static_cast<std::size_t>(source) < world.size()) {
      Eigen::Vector3d p = world[static_cast<std::size_t>(source)];
      if (j == index(Joint::head) && !map.head_top_offset.isZero() &&
          static_cast<std::size_t>(source) < world_rotation.size()) {
        p += world_rotation[static_cast<std::size_t>(source)] * map.head_top_offset;
      }
      out[j] = p.cast<float>();
    } else {
      out[j].setConstant(std::numeric_limits<float>::quiet_NaN());
    }
  }
  return out;
}

std::vector<Joints3> model_positions(const BvhClip& clip, const SkeletonMap& map) {
  std::vector<Joints3> out;
  out.reserve(static_cast<std::size_t>(std::max(clip.frames, 0)));
  std::vector<Eigen::Vector3d> world;
  std::vector<Eigen::Matrix3d> world_rotation;
  for (int f = 0; f < clip.frames; ++f) {
    forward_kinematics(clip, f, world, world_rotation);
    out.push_back(pick_model_joints(map, world, world_rotation));
  }
  return out;
}

}  // namespace mocap
