// The project's 21 named joints, their hierarchy, and the five body parts.
#pragma once

#include "core/mesh.h"

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace bodyskel {

// Body parts a vertex is labelled with. `left` is always the character's anatomical left.
enum class Part : uint8_t { Torso = 0, LeftArm, RightArm, LeftLeg, RightLeg };
inline constexpr int kPartCount = 5;
inline constexpr uint8_t kNoPart = 255;
std::string_view part_name(Part p);  // "torso", "left_arm", ...

enum class Joint : uint8_t {
  Pelvis = 0, Chest, Neck, Head, HeadTop,
  LeftShoulder, LeftElbow, LeftWrist, LeftHand,
  RightShoulder, RightElbow, RightWrist, RightHand,
  LeftHip, LeftKnee, LeftAnkle, LeftFoot,
  RightHip, RightKnee, RightAnkle, RightFoot,
};
inline constexpr int kJointCount = 21;

std::string_view joint_name(Joint j);                      // "left_shoulder", ...
std::optional<Joint> joint_from_name(std::string_view name);
std::optional<Joint> joint_parent(Joint j);                // none for the pelvis (root)
Joint mirror_joint(Joint j);                               // left_x <-> right_x, others unchanged

// The joints of a limb from its root to its end (shoulder elbow wrist hand, hip knee ankle
// foot); empty for the torso.
std::span<const Joint> limb_chain(Part p);
// The limb whose chain holds j; the torso for the others (pelvis, chest, neck, head).
Part part_of_joint(Joint j);

// Joint positions in the input file's coordinates, indexed by Joint.
struct JointPositions {
  std::array<Vec3, kJointCount> position{};
  Vec3& operator[](Joint j) { return position[static_cast<int>(j)]; }
  const Vec3& operator[](Joint j) const { return position[static_cast<int>(j)]; }
};

}  // namespace bodyskel
