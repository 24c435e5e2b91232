// Names of joints, bodies and links: round trips and the fixed strings other files rely on.
#include "mocap/core/body_model.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

namespace mocap {
namespace {

TEST(BodyModel, JointNamesRoundTripAndAreUnique) {
  std::set<std::string> seen;
  for (int i = 0; i < kJointCount; ++i) {
    const auto j = static_cast<Joint>(i);
    const std::string_view name = joint_name(j);
    EXPECT_FALSE(name.empty());
    EXPECT_TRUE(seen.insert(std::string(name)).second) << name;
    const auto back = joint_from_name(name);
    ASSERT_TRUE(back.has_value()) << name;
    EXPECT_EQ(*back, j);
  }
}

TEST(BodyModel, JointNamesAreTheDocumentedInterfaceStrings) {
  EXPECT_EQ(joint_name(Joint::head), "head");
  EXPECT_EQ(joint_name(Joint::neck), "neck");
  EXPECT_EQ(joint_name(Joint::left_shoulder), "left_shoulder");
  EXPECT_EQ(joint_name(Joint::right_wrist), "right_wrist");
  EXPECT_EQ(joint_name(Joint::waist), "waist");
  EXPECT_EQ(joint_name(Joint::left_hip), "left_hip");
  EXPECT_EQ(joint_name(Joint::right_ankle), "right_ankle");
}

TEST(BodyModel, UnknownJointNamesAreRejected) {
  EXPECT_FALSE(joint_from_name("").has_value());
  EXPECT_FALSE(joint_from_name("left shoulder").has_value());
  EXPECT_FALSE(joint_from_name("heads").has_value());
  EXPECT_FALSE(joint_from_name("Head").has_value());  // names are exact, lower case
}

TEST(BodyModel, BodyNamesRoundTrip) {
  for (const BodyKind b : {BodyKind::upper, BodyKind::full}) {
    const auto back = body_from_name(body_name(b));
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, b);
  }
  EXPECT_EQ(body_name(BodyKind::upper), "upper");
  EXPECT_EQ(body_name(BodyKind::full), "full");
  EXPECT_FALSE(body_from_name("lower").has_value());
}

TEST(BodyModel, LinkNamesJoinParentAndChild) {
  EXPECT_EQ(link_name(link::head), "neck-head");
  EXPECT_EQ(link_name(link::left_forearm), "left_elbow-left_wrist");
  EXPECT_EQ(link_name(link::torso), "neck-waist");
  EXPECT_EQ(link_name(link::right_shank), "right_knee-right_ankle");
  std::set<std::string> seen;
  for (int l = 0; l < kMaxLinks; ++l) EXPECT_TRUE(seen.insert(link_name(l)).second) << l;
  EXPECT_EQ(link_name(-1), "?");
  EXPECT_EQ(link_name(kMaxLinks), "?");
}

TEST(BodyModel, LinkNamesRoundTrip) {
  for (int l = 0; l < kMaxLinks; ++l) EXPECT_EQ(link_from_name(link_name(l)), l) << l;
  EXPECT_FALSE(link_from_name("neck-tail"));
  EXPECT_FALSE(link_from_name("?"));
}

}  // namespace
}  // namespace mocap
