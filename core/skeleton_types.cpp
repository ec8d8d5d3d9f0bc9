#include "core/skeleton_types.h"

namespace bodyskel {

namespace {
constexpr std::array<std::string_view, kJointCount> kJointNames = {
    "pelvis", "chest", "neck", "head", "head_top",
    "left_shoulder", "left_elbow", "left_wrist", "left_hand",
    "right_shoulder", "right_elbow", "right_wrist", "right_hand",
    "left_hip", "left_knee", "left_ankle", "left_foot",
    "right_hip", "right_knee", "right_ankle", "right_foot",
};
// Parent of each joint; -1 for the root. Arms hang from the chest, legs from the pelvis.
constexpr std::array<int, kJointCount> kParents = {
    -1, 0, 1, 2, 3,
    1, 5, 6, 7,
    1, 9, 10, 11,
    0, 13, 14, 15,
    0, 17, 18, 19,
};
constexpr std::array<std::string_view, kPartCount> kPartNames = {
    "torso", "left_arm", "right_arm", "left_leg", "right_leg"};
// Limb chains, in Part order after the torso.
constexpr Joint kLimbChains[kPartCount - 1][4] = {
    {Joint::LeftShoulder, Joint::LeftElbow, Joint::LeftWrist, Joint::LeftHand},
    {Joint::RightShoulder, Joint::RightElbow, Joint::RightWrist, Joint::RightHand},
    {Joint::LeftHip, Joint::LeftKnee, Joint::LeftAnkle, Joint::LeftFoot},
    {Joint::RightHip, Joint::RightKnee, Joint::RightAnkle, Joint::RightFoot},
};
}  // namespace

std::span<const Joint> limb_chain(Part p) {
  if (p == Part::Torso) return {};
  return kLimbChains[static_cast<int>(p) - 1];
}

Part part_of_joint(Joint j) {
  for (int q = 1; q < kPartCount; ++q)
    for (Joint c : kLimbChains[q - 1])
      if (c == j) return static_cast<Part>(q);
  return Part::Torso;
}

std::string_view part_name(Part p) { return kPartNames[static_cast<int>(p)]; }

std::string_view joint_name(Joint j) { return kJointNames[static_cast<int>(j)]; }

std::optional<Joint> joint_from_name(std::string_view name) {
  for (int i = 0; i < kJointCount; ++i)
    if (kJointNames[i] == name) return static_cast<Joint>(i);
  return std::nullopt;
}

std::optional<Joint> joint_parent(Joint j) {
  int p = kParents[static_cast<int>(j)];
  if (p < 0) return std::nullopt;
  return static_cast<Joint>(p);
}

Joint mirror_joint(Joint j) {
  int i = static_cast<int>(j);
  if (i >= static_cast<int>(Joint::LeftShoulder) && i <= static_cast<int>(Joint::LeftHand)) return static_cast<Joint>(i + 4);
  if (i >= static_cast<int>(Joint::RightShoulder) && i <= static_cast<int>(Joint::RightHand)) return static_cast<Joint>(i - 4);
  if (i >= static_cast<int>(Joint::LeftHip) && i <= static_cast<int>(Joint::LeftFoot)) return static_cast<Joint>(i + 4);
  if (i >= static_cast<int>(Joint::RightHip) && i <= static_cast<int>(Joint::RightFoot)) return static_cast<Joint>(i - 4);
  return j;
}

}  // namespace bodyskel
