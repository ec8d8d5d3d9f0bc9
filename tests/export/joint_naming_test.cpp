#include "export/rig.h"

#include <gtest/gtest.h>

#include <set>

namespace bodyskel {
namespace {

TEST(JointNaming, ParsesTheSchemeNames) {
  EXPECT_EQ(parse_joint_naming("mixamo"), JointNaming::Mixamo);
  EXPECT_EQ(parse_joint_naming("SMPL"), JointNaming::Smpl);
  EXPECT_EQ(parse_joint_naming("bodyskel"), JointNaming::Bodyskel);
  EXPECT_FALSE(parse_joint_naming("maya").has_value());
  EXPECT_FALSE(parse_joint_naming("").has_value());
}

TEST(JointNaming, NamesAreUniqueAndFollowTheTargetRigs) {
  for (JointNaming n : {JointNaming::Bodyskel, JointNaming::Mixamo, JointNaming::Smpl}) {
    std::set<std::string_view> names;
    for (int j = 0; j < kJointCount; ++j) names.insert(exported_joint_name(static_cast<Joint>(j), n));
    EXPECT_EQ(names.size(), static_cast<size_t>(kJointCount));
  }
  for (int j = 0; j < kJointCount; ++j) {
    const Joint joint = static_cast<Joint>(j);
    EXPECT_EQ(exported_joint_name(joint, JointNaming::Bodyskel), joint_name(joint));
    EXPECT_TRUE(exported_joint_name(joint, JointNaming::Mixamo).starts_with("mixamorig:"));
    // Mixamo's Left* joints are the anatomical left ones, as ours.
    const std::string_view ours = joint_name(joint), mixamo = exported_joint_name(joint, JointNaming::Mixamo);
    EXPECT_EQ(ours.starts_with("left_"), mixamo.starts_with("mixamorig:Left")) << mixamo;
    EXPECT_EQ(ours.starts_with("right_"), mixamo.starts_with("mixamorig:Right")) << mixamo;
  }
  EXPECT_EQ(exported_joint_name(Joint::Pelvis, JointNaming::Mixamo), "mixamorig:Hips");
  EXPECT_EQ(exported_joint_name(Joint::RightElbow, JointNaming::Mixamo), "mixamorig:RightForeArm");
  EXPECT_EQ(exported_joint_name(Joint::LeftHip, JointNaming::Mixamo), "mixamorig:LeftUpLeg");
  EXPECT_EQ(exported_joint_name(Joint::Chest, JointNaming::Smpl), "spine3");
  EXPECT_EQ(exported_joint_name(Joint::LeftShoulder, JointNaming::Smpl), "left_shoulder");
}

}  // namespace
}  // namespace bodyskel
