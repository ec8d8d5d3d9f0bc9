// What the rigged outputs (glTF, Collada, BVH, SVG preview) are made from, and the joint
// names they can be written with.
//
// Every writer takes one RigInput: the mesh, the 21 joints in the mesh's own coordinates
// and units, the body part of every vertex, and the body frame (up, forward). Bones: each
// joint with a parent defines the bone parent -> child (core/skeleton_types.h); the joint
// hierarchy is rooted at the pelvis.
#pragma once

#include "core/mesh.h"
#include "core/skeleton_types.h"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace bodyskel {

struct SkinWeights;  // export/skin_weights.h

// The naming scheme of the joints in the written files, for the tool that will use them.
//
// | bodyskel        | Mixamo                      | SMPL                        |
// |-----------------|-----------------------------|-----------------------------|
// | pelvis          | mixamorig:Hips              | pelvis                      |
// | chest           | mixamorig:Spine2            | spine3                      |
// | neck            | mixamorig:Neck              | neck                        |
// | head            | mixamorig:Head              | head                        |
// | head_top        | mixamorig:HeadTop_End       | head_top (no SMPL joint)    |
// | left_shoulder   | mixamorig:LeftArm           | left_shoulder               |
// | left_elbow      | mixamorig:LeftForeArm       | left_elbow                  |
// | left_wrist      | mixamorig:LeftHand          | left_wrist                  |
// | left_hand       | mixamorig:LeftHand_End (1)  | left_hand                   |
// | left_hip        | mixamorig:LeftUpLeg         | left_hip                    |
// | left_knee       | mixamorig:LeftLeg           | left_knee                   |
// | left_ankle      | mixamorig:LeftFoot          | left_ankle                  |
// | left_foot       | mixamorig:LeftToeBase       | left_foot                   |
// and likewise for right_*. Our chest is where the arms hang from, which is Mixamo's
// Spine2 and SMPL's spine3 (both rigs have clavicle joints we do not have, so the upper arm
// hangs directly from the chest). (1) Mixamo has no joint for the end of the hand (it has
// fingers); the "_End" suffix is Mixamo's own convention for end joints (HeadTop_End).
enum class JointNaming { Bodyskel, Mixamo, Smpl };

// "bodyskel", "mixamo", "smpl" (case-insensitive); nullopt for anything else.
std::optional<JointNaming> parse_joint_naming(std::string_view text);

// The name of `j` in the scheme `naming` (table above). The views are static.
std::string_view exported_joint_name(Joint j, JointNaming naming);

// A mesh far from its file's origin (Mesh::meta.origin, io/local_origin.h): the skinned
// files (glTF, Collada) stay relative to that origin and record it as "file_origin".
// Skinning blends joint matrices; with the offset in their translations a float viewer
// would scatter the vertices by its rounding (0.5 m at a UTM northing). The BVH, with no
// skin, places its root in the file's coordinates.
struct RigInput {
  const Mesh* mesh = nullptr;              // input coordinates (less mesh->meta.origin) and units
  JointPositions joints;                   // same coordinates
  std::span<const uint8_t> vertex_part;    // Part per vertex; kNoPart allowed; empty = all kNoPart
  std::vector<std::vector<Vec3>> curve_skeleton;  // polylines, for the preview only
  SignedAxis up;                           // the body's up axis in the input frame
  std::optional<Vec3> up_direction;        // up itself where the input is tilted off its axes
  Vec3 forward = Vec3::UnitZ();            // the facing direction in the input frame
  std::optional<SignedAxis> declared_up;   // what the input file declared (Collada/glTF), if any
  std::optional<double> unit_meters;       // metres per input unit, if known
  std::string unit_name;                   // the input's unit name ("meter", "decimeter"), if known
  Vec3 up_vector() const { return up_direction.value_or(up.vector()); }
};

// Orthonormal body axes in input coordinates: up (up_direction, else the body's up axis),
// forward (the given facing direction made orthogonal to up) and left = up x forward (the
// anatomical left).
struct RigAxes {
  Vec3 up, forward, left;
};

// Throws bodyskel::Error naming `who` when `rig` cannot be written or skinned: no mesh, a
// vertex_part of the wrong length or with values that are no Part, non-finite joints or
// vertices, or a forward direction parallel to up.
void check_rig_input(const RigInput& rig, std::string_view who);

// The axes of check_rig_input's valid `rig`.
RigAxes rig_axes(const RigInput& rig);

// What every writer checks first: check_rig_input, at least one triangle, and, when `skin`
// is given, one entry per vertex with joints < kJointCount and finite weights. Throws
// OutputError(path, ...) naming the problem, before anything is written.
void check_writable(const std::string& path, const RigInput& rig, const SkinWeights* skin = nullptr);

// Position of joint j relative to its parent (the pelvis: relative to the origin): the
// translation of the joint's node in a rest pose without rotations.
Vec3 joint_offset(const RigInput& rig, Joint j);

// The children of joint j in the hierarchy, in Joint order.
std::span<const Joint> child_joints(Joint j);

// Part of vertex v, kNoPart when rig.vertex_part is empty.
inline uint8_t vertex_part_of(const RigInput& rig, uint32_t v) {
  return rig.vertex_part.empty() ? kNoPart : rig.vertex_part[v];
}

}  // namespace bodyskel
