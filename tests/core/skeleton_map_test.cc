// Mapping BVH skeletons of each naming convention onto the model's joints, overrides, errors,
// and the model joints of every real clip in shared/data.
#include "mocap/core/skeleton_map.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace mocap {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

BvhClip fixture(const std::string& name) {
  auto clip = parse_bvh(read_file(std::string(MOCAP_FIXTURES_DIR) + "/" + name));
  EXPECT_TRUE(clip.ok()) << name << ": " << clip.error();
  return clip.ok() ? std::move(clip).value() : BvhClip{};
}

struct SpecJoint {
  std::string name;  // "X:end" makes an End Site
  int parent;
  Eigen::Vector3d offset;
};

// A one-frame clip at rest (all channels zero) with the given joints in file order.
BvhClip make_clip(const std::vector<SpecJoint>& spec) {
  BvhClip clip;
  for (const SpecJoint& s : spec) {
    BvhJoint j;
    j.name = s.name;
    j.parent = s.parent;
    j.offset = s.offset;
    j.end_site = s.name.size() > 4 && s.name.substr(s.name.size() - 4) == ":end";
    j.first_channel = clip.channel_count;
    if (!j.end_site) {
      j.channels = {BvhChannel::Zrotation, BvhChannel::Xrotation, BvhChannel::Yrotation};
    }
    clip.channel_count += static_cast<int>(j.channels.size());
    clip.joints.push_back(j);
  }
  clip.frames = 1;
  clip.frame_time = 1.0 / 30;
  clip.values.assign(static_cast<std::size_t>(clip.channel_count), 0.0);
  return clip;
}

// A humanoid in the shape every convention shares, with the names given in Joint order plus the
// extras each convention has. `names`: head-or-top, neck, l/r shoulder, l/r elbow, l/r wrist,
// waist, l/r hip, l/r knee, l/r ankle, and the skull joint the head top hangs off ("" if the head
// name is itself the skull).
std::vector<SpecJoint> humanoid(const std::array<std::string, kJointCount>& n,
                                const std::string& skull, const std::string& prefix = "") {
  auto p = [&](const std::string& s) {
    return s.find(":end") != std::string::npos ? s : prefix + s;
  };
  std::vector<SpecJoint> s;
  s.push_back({p(n[8]), -1, {0, 100, 0}});   // 0 waist
  s.push_back({p("Spine"), 0, {0, 20, 0}});  // 1
  s.push_back({p(n[1]), 1, {0, 25, 0}});     // 2 neck
  if (skull.empty()) {
    s.push_back({p(n[0]), 2, {0, 10, 0}});  // 3 head
  } else {
    s.push_back({p(skull), 2, {0, 10, 0}});  // 3 skull
    s.push_back({p(n[0]), 3, {0, 15, 0}});   // 4 top of head
  }
  const int spine = 1;
  for (std::size_t side = 0; side < 2; ++side) {
    const double x = side == 0 ? 1 : -1;
    const int clavicle = static_cast<int>(s.size());
    s.push_back({p(side == 0 ? "LeftCollarBone" : "RightCollarBone"), spine, {x * 3, 22, 0}});
    s.push_back({p(n[2 + side]), clavicle, {x * 15, 0, 0}});
    s.push_back({p(n[4 + side]), clavicle + 1, {x * 30, 0, 0}});
    s.push_back({p(n[6 + side]), clavicle + 2, {x * 25, 0, 0}});
  }
  for (std::size_t side = 0; side < 2; ++side) {
    const double x = side == 0 ? 1 : -1;
    const int hip = static_cast<int>(s.size());
    s.push_back({p(n[9 + side]), 0, {x * 10, -5, 0}});
    s.push_back({p(n[11 + side]), hip, {0, -45, 0}});
    s.push_back({p(n[13 + side]), hip + 1, {0, -45, 0}});
  }
  return s;
}

std::string mapped_name(const BvhClip& clip, const SkeletonMap& map, Joint j) {
  const int s = map.source[index(j)];
  return s < 0 ? "(unmapped)" : clip.joints[static_cast<std::size_t>(s)].name;
}

void expect_mapping(const BvhClip& clip, const SkeletonMap& map,
                    const std::array<std::string, kJointCount>& expected) {
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(mapped_name(clip, map, static_cast<Joint>(j)), expected[static_cast<std::size_t>(j)])
        << joint_name(static_cast<Joint>(j));
  }
}

TEST(MapSkeleton, MapsTheCgspeedMotionBuilderSkeleton) {
  const BvhClip clip = fixture("cmu_05_02_excerpt.bvh");
  const auto map = map_skeleton(clip, BodyKind::full);
  ASSERT_TRUE(map.ok()) << map.error();
  EXPECT_EQ(map->convention, "cgspeed MotionBuilder");
  expect_mapping(clip, *map,
                 {"Head:end", "Neck", "LeftArm", "RightArm", "LeftForeArm", "RightForeArm",
                  "LeftHand", "RightHand", "Hips", "LeftUpLeg", "RightUpLeg", "LeftLeg", "RightLeg",
                  "LeftFoot", "RightFoot"});
}

TEST(MapSkeleton, MapsTheCgspeedDazSkeleton) {
  const BvhClip clip = fixture("cmu_02_03_excerpt.bvh");
  const auto map = map_skeleton(clip, BodyKind::full);
  ASSERT_TRUE(map.ok()) << map.error();
  EXPECT_EQ(map->convention, "Daz/Poser");
  expect_mapping(clip, *map,
                 {"head", "neck", "lShldr", "rShldr", "lForeArm", "rForeArm", "lHand", "rHand",
                  "hip", "lThigh", "rThigh", "lShin", "rShin", "lFoot", "rFoot"});
}

TEST(MapSkeleton, MapsTheCgspeed3dsMaxSkeletonWithItsShoulderNames) {
  const BvhClip clip = fixture("cmu_131_01_excerpt.bvh");
  const auto map = map_skeleton(clip, BodyKind::full);
  ASSERT_TRUE(map.ok()) << map.error();
  EXPECT_EQ(map->convention, "cgspeed 3dsMax");
  expect_mapping(clip, *map,
                 {"Head:end", "lowerneck", "LeftShoulder", "RightShoulder", "LeftElbow",
                  "RightElbow", "LeftWrist", "RightWrist", "Hips", "LeftHip", "RightHip",
                  "LeftKnee", "RightKnee", "LeftAnkle", "RightAnkle"});
}

// The neck is chosen so that the neck-to-shoulder links are rigid (skeleton_map.cc).
TEST(MapSkeleton, KeepsTheClavicleLinksRigidOnTheCmuSkeletons) {
  for (const char* file :
       {"cmu_05_02_excerpt.bvh", "cmu_02_03_excerpt.bvh", "cmu_131_01_excerpt.bvh"}) {
    SCOPED_TRACE(file);
    const BvhClip clip = fixture(file);
    const auto map = map_skeleton(clip, BodyKind::full);
    ASSERT_TRUE(map.ok()) << map.error();
    const std::vector<Joints3> pos = model_positions(clip, *map);
    ASSERT_FALSE(pos.empty());
    for (const int l : {link::left_clavicle, link::right_clavicle}) {
      const Link& link = kLinks[static_cast<std::size_t>(l)];
      const float first = (pos[0][index(link.child)] - pos[0][index(link.parent)]).norm();
      for (const Joints3& p : pos) {
        EXPECT_NEAR((p[index(link.child)] - p[index(link.parent)]).norm(), first, 1e-4f * first);
      }
    }
  }
}

TEST(MapSkeleton, MapsMixamoNamesWithOrWithoutTheirPrefix) {
  const std::array<std::string, kJointCount> names{
      "HeadTop_End",  "Neck",     "LeftArm",   "RightArm", "LeftForeArm",
      "RightForeArm", "LeftHand", "RightHand", "Hips",     "LeftUpLeg",
      "RightUpLeg",   "LeftLeg",  "RightLeg",  "LeftFoot", "RightFoot"};
  for (const std::string prefix : {"mixamorig:", "", "mixamorig1:"}) {
    SCOPED_TRACE(prefix);
    const BvhClip clip = make_clip(humanoid(names, "Head", prefix));
    const auto map = map_skeleton(clip, BodyKind::full);
    ASSERT_TRUE(map.ok()) << map.error();
    EXPECT_EQ(map->convention, "Mixamo");
    EXPECT_EQ(mapped_name(clip, *map, Joint::head), prefix + "HeadTop_End");
    EXPECT_EQ(mapped_name(clip, *map, Joint::left_shoulder), prefix + "LeftArm");
    EXPECT_EQ(mapped_name(clip, *map, Joint::right_ankle), prefix + "RightFoot");
  }
}

TEST(MapSkeleton, MapsBandaiNamcoNames) {
  std::vector<SpecJoint> spec =
      humanoid({"Head:end", "Neck", "UpperArm_L", "UpperArm_R", "LowerArm_L", "LowerArm_R",
                "Hand_L", "Hand_R", "Hips", "UpperLeg_L", "UpperLeg_R", "LowerLeg_L", "LowerLeg_R",
                "Foot_L", "Foot_R"},
               "Head");
  // joint_Root above Hips, as in the dataset.
  for (SpecJoint& s : spec) ++s.parent;
  spec.front().parent = 0;
  spec.insert(spec.begin(), SpecJoint{"joint_Root", -1, {0, 0, 0}});
  const BvhClip clip = make_clip(spec);
  const auto map = map_skeleton(clip, BodyKind::full);
  ASSERT_TRUE(map.ok()) << map.error();
  EXPECT_EQ(map->convention, "Bandai-Namco");
  EXPECT_EQ(mapped_name(clip, *map, Joint::waist), "Hips");
  EXPECT_EQ(mapped_name(clip, *map, Joint::head), "Head:end");
  EXPECT_EQ(mapped_name(clip, *map, Joint::left_elbow), "LowerArm_L");
}

TEST(MapSkeleton, MapsThreeJsClipsCaseInsensitivelyWithTheNeckEndSiteAsHead) {
  // three.js's cut-down pirouette.bvh: lower-case Daz names and no head joint.
  const BvhClip clip =
      make_clip(humanoid({"neck:end", "neck", "lshldr", "rshldr", "lforearm", "rforearm", "lhand",
                          "rhand", "hip", "lthigh", "rthigh", "lshin", "rshin", "lfoot", "rfoot"},
                         ""));
  const auto map = map_skeleton(clip, BodyKind::full);
  ASSERT_TRUE(map.ok()) << map.error();
  EXPECT_EQ(map->convention, "Daz/Poser");
  EXPECT_EQ(mapped_name(clip, *map, Joint::head), "neck:end");
  EXPECT_EQ(mapped_name(clip, *map, Joint::right_shoulder), "rshldr");
}

TEST(MapSkeleton, MatchesNamesCaseInsensitively) {
  BvhClip clip = fixture("cmu_05_02_excerpt.bvh");
  for (BvhJoint& j : clip.joints) {
    std::transform(j.name.begin(), j.name.end(), j.name.begin(),
                   [](char c) { return (c >= 'a' && c <= 'z') ? static_cast<char>(c - 32) : c; });
  }
  const auto map = map_skeleton(clip, BodyKind::full);
  ASSERT_TRUE(map.ok()) << map.error();
  EXPECT_EQ(map->convention, "cgspeed MotionBuilder");
  EXPECT_EQ(mapped_name(clip, *map, Joint::left_elbow), "LEFTFOREARM");
  EXPECT_EQ(mapped_name(clip, *map, Joint::head), "HEAD:END");
}

TEST(MapSkeleton, OverridesWinOverTheTable) {
  const BvhClip clip = fixture("cmu_05_02_excerpt.bvh");
  const auto map = map_skeleton(clip, BodyKind::full,
                                {{"neck", "neck1"},
                                 {"head", "HEAD"},
                                 {"left_wrist", "LThumb:end"},
                                 {"Right_Ankle", "RightToeBase"}});
  ASSERT_TRUE(map.ok()) << map.error();
  EXPECT_EQ(mapped_name(clip, *map, Joint::neck), "Neck1");
  EXPECT_EQ(mapped_name(clip, *map, Joint::head), "Head");
  EXPECT_EQ(mapped_name(clip, *map, Joint::left_wrist), "LThumb:end");
  EXPECT_EQ(mapped_name(clip, *map, Joint::right_ankle), "RightToeBase");
  EXPECT_EQ(mapped_name(clip, *map, Joint::left_ankle), "LeftFoot");
}

TEST(MapSkeleton, OverrideErrorsNameEveryBadName) {
  const BvhClip clip = fixture("cmu_05_02_excerpt.bvh");
  const auto map = map_skeleton(
      clip, BodyKind::full,
      {{"left_sholder", "LeftArm"}, {"neck", "Throat"}, {"left_wrist", "LeftHand:end"}});
  ASSERT_FALSE(map.ok());
  const std::string& e = map.error();
  for (const char* part :
       {"unknown model joint 'left_sholder'", "left_shoulder", "no joint 'Throat'",
        "'LeftHand' has no End Site", "Clip joints: Hips, LHipJoint"}) {
    EXPECT_NE(e.find(part), std::string::npos) << e << "\nmissing: " << part;
  }
}

TEST(MapSkeleton, ListsTheJointsThatCannotBeMapped) {
  // A MotionBuilder upper body: no legs.
  std::vector<SpecJoint> spec =
      humanoid({"Head:end", "Neck", "LeftArm", "RightArm", "LeftForeArm", "RightForeArm",
                "LeftHand", "RightHand", "Hips", "LeftUpLeg", "RightUpLeg", "LeftLeg", "RightLeg",
                "LeftFoot", "RightFoot"},
               "Head");
  spec.resize(spec.size() - 6);
  const BvhClip clip = make_clip(spec);

  const auto full = map_skeleton(clip, BodyKind::full);
  ASSERT_FALSE(full.ok());
  for (const char* part :
       {"full body", "left_hip, right_hip, left_knee, right_knee, left_ankle, right_ankle",
        "cgspeed MotionBuilder", "Clip joints: Hips, Spine, Neck, Head", "overrides"}) {
    EXPECT_NE(full.error().find(part), std::string::npos) << full.error() << "\nmissing: " << part;
  }

  const auto upper = map_skeleton(clip, BodyKind::upper);
  ASSERT_TRUE(upper.ok()) << upper.error();
  const std::vector<Joints3> pos = model_positions(clip, *upper);
  ASSERT_EQ(pos.size(), 1u);
  EXPECT_TRUE(std::isnan(pos[0][index(Joint::left_knee)].x()));
  EXPECT_FALSE(std::isnan(pos[0][index(Joint::waist)].x()));

  const auto nothing = map_skeleton(make_clip({{"Root", -1, {0, 0, 0}}}), BodyKind::upper);
  ASSERT_FALSE(nothing.ok());
  EXPECT_NE(nothing.error().find("naming convention: none"), std::string::npos) << nothing.error();
  EXPECT_NE(nothing.error().find("head, neck"), std::string::npos) << nothing.error();
}

TEST(ModelPositions, AreTheForwardKinematicsOfTheMappedJoints) {
  const BvhClip clip = fixture("cmu_131_01_excerpt.bvh");
  const auto map = map_skeleton(clip, BodyKind::full);
  ASSERT_TRUE(map.ok()) << map.error();
  const std::vector<Joints3> pos = model_positions(clip, *map);
  ASSERT_EQ(pos.size(), static_cast<std::size_t>(clip.frames));
  std::vector<Eigen::Vector3d> world;
  for (int f : {0, 57, clip.frames - 1}) {
    forward_kinematics(clip, f, world);
    for (int j = 0; j < kJointCount; ++j) {
      const Eigen::Vector3d& expected =
          world[static_cast<std::size_t>(map->source[static_cast<std::size_t>(j)])];
      EXPECT_LT(
          (pos[static_cast<std::size_t>(f)][static_cast<std::size_t>(j)].cast<double>() - expected)
              .norm(),
          1e-5);
    }
  }
  // Standing at the start: the head is the highest joint, the ankles the lowest.
  const Joints3& p = pos[0];
  for (int j = 1; j < kJointCount; ++j) EXPECT_GT(p[index(Joint::head)].y(), p[j].y());
  EXPECT_LT(p[index(Joint::left_ankle)].y(), p[index(Joint::left_knee)].y());
}

// Daz heads have no End Site and five Bandai-Namco clips one of zero length: the top of the head
// is then placed along the head bone, 0.070 of the head-to-left-ankle bone chain from the head
// joint, and turns with the head.
TEST(MapSkeleton, PlacesTheTopOfTheHeadWhereTheClipGivesNone) {
  // humanoid(): head bone 10, neck 25, spine 20 up to the waist; hip sqrt(10^2 + 5^2), knee 45,
  // ankle 45 down from it.
  const double chain = 10 + 25 + 20 + std::sqrt(125.0) + 45 + 45;
  const auto top = static_cast<float>(0.070 * chain);
  const std::array<std::string, kJointCount> daz{
      "head", "neck",   "lShldr", "rShldr", "lForeArm", "rForeArm", "lHand", "rHand",
      "hip",  "lThigh", "rThigh", "lShin",  "rShin",    "lFoot",    "rFoot"};
  const std::array<std::string, kJointCount> bandai{
      "Head:end",   "Neck",       "UpperArm_L", "UpperArm_R", "LowerArm_L",
      "LowerArm_R", "Hand_L",     "Hand_R",     "Hips",       "UpperLeg_L",
      "UpperLeg_R", "LowerLeg_L", "LowerLeg_R", "Foot_L",     "Foot_R"};
  std::vector<SpecJoint> zero_end = humanoid(bandai, "Head");
  zero_end[4].offset.setZero();
  for (BvhClip clip : {make_clip(humanoid(daz, "")), make_clip(zero_end)}) {
    const auto map = map_skeleton(clip, BodyKind::full);
    ASSERT_TRUE(map.ok()) << map.error();
    SCOPED_TRACE(std::string(map->convention));
    EXPECT_NEAR((map->head_top_offset - Eigen::Vector3d(0, 0.070 * chain, 0)).norm(), 0, 1e-9);
    // The head joint (file index 3) turned 90 degrees about z: its up turns to -x.
    clip.values[9] = 90;
    const std::vector<Joints3> pos = model_positions(clip, *map);
    const Eigen::Vector3f skull(0, 155, 0);  // waist 100 + spine 20 + neck 25 + head bone 10
    EXPECT_LT((pos[0][index(Joint::head)] - skull - Eigen::Vector3f(-top, 0, 0)).norm(), 1e-3f);
    // A head the user names is taken as it is.
    const auto named =
        map_skeleton(clip, BodyKind::full, {{"head", mapped_name(clip, *map, Joint::head)}});
    ASSERT_TRUE(named.ok()) << named.error();
    EXPECT_TRUE(named->head_top_offset.isZero());
  }
  const auto given = map_skeleton(make_clip(humanoid(bandai, "Head")), BodyKind::full);
  ASSERT_TRUE(given.ok()) << given.error();
  EXPECT_TRUE(given->head_top_offset.isZero());
  // A hand-built clip whose head is its own parent is read as if the head were a root, so the
  // walk up the chain ends.
  BvhClip loop = make_clip(humanoid(daz, ""));
  loop.joints[3].parent = 3;
  const auto looped = map_skeleton(loop, BodyKind::full);
  ASSERT_TRUE(looped.ok()) << looped.error();
  EXPECT_TRUE(looped->head_top_offset.allFinite());
}

TEST(PickModelJoints, GivesNaNForUnmappedOrOutOfRangeSources) {
  SkeletonMap map;
  map.source.fill(-1);
  map.source[0] = 1;
  map.source[1] = 5;
  const std::vector<Eigen::Vector3d> world{{0, 0, 0}, {1, 2, 3}};
  const Joints3 p = pick_model_joints(map, world, {});
  EXPECT_EQ(p[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_TRUE(std::isnan(p[1].x()));
  EXPECT_TRUE(std::isnan(p[14].z()));
}

// Every clip in shared/data/mocap: it parses, maps for the full body, stands upright (head above
// both ankles in most frames) and keeps its limb lengths. Only limb links are checked: the
// neck-head and neck-waist links span several BVH joints (the neck and spine bend), so they
// legitimately change length.
TEST(SharedData, EveryClipParsesMapsAndKeepsItsLimbLengths) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(MOCAP_SHARED_DATA_DIR) / "mocap";
  std::error_code ec;
  if (!fs::is_directory(root, ec)) GTEST_SKIP() << root << " not found";
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(root, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".bvh") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) GTEST_SKIP() << "no .bvh files under " << root;

  constexpr std::array<int, 8> kLimbs{
      link::left_upper_arm, link::left_forearm, link::right_upper_arm, link::right_forearm,
      link::left_thigh,     link::right_thigh,  link::left_shank,      link::right_shank};
  std::map<std::string, int> conventions;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const auto clip = parse_bvh(read_file(file.string()));
    ASSERT_TRUE(clip.ok()) << clip.error();
    const auto map = map_skeleton(*clip, BodyKind::full);
    ASSERT_TRUE(map.ok()) << map.error();
    ++conventions[std::string(map->convention)];
    const std::vector<Joints3> pos = model_positions(*clip, *map);
    ASSERT_EQ(pos.size(), static_cast<std::size_t>(clip->frames));

    int upright = 0;
    for (const Joints3& p : pos) {
      const float head = p[index(Joint::head)].y();
      if (head > p[index(Joint::left_ankle)].y() && head > p[index(Joint::right_ankle)].y()) {
        ++upright;
      }
    }
    EXPECT_GE(upright, static_cast<int>(0.9 * static_cast<double>(pos.size())));

    for (const int l : kLimbs) {
      const Link& link = kLinks[static_cast<std::size_t>(l)];
      float lo = std::numeric_limits<float>::max(), hi = 0;
      for (const Joints3& p : pos) {
        const float length = (p[index(link.child)] - p[index(link.parent)]).norm();
        lo = std::min(lo, length);
        hi = std::max(hi, length);
      }
      EXPECT_GT(lo, 0.0f) << link_name(l);
      EXPECT_LE(hi - lo, 1e-4f * hi) << link_name(l);
    }
  }
  // All five skeletons in the snapshot are recognised by name.
  for (const auto& [name, count] : conventions) EXPECT_NE(name, "none") << count << " clips";
}

}  // namespace
}  // namespace mocap
