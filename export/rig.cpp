#include "export/rig.h"

#include "core/error.h"
#include "export/skin_weights.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <string>

namespace bodyskel {

namespace {

// Indexed by Joint; see the table in rig.h.
constexpr std::array<std::string_view, kJointCount> kMixamoNames = {
    "mixamorig:Hips", "mixamorig:Spine2", "mixamorig:Neck", "mixamorig:Head", "mixamorig:HeadTop_End",
    "mixamorig:LeftArm", "mixamorig:LeftForeArm", "mixamorig:LeftHand", "mixamorig:LeftHand_End",
    "mixamorig:RightArm", "mixamorig:RightForeArm", "mixamorig:RightHand", "mixamorig:RightHand_End",
    "mixamorig:LeftUpLeg", "mixamorig:LeftLeg", "mixamorig:LeftFoot", "mixamorig:LeftToeBase",
    "mixamorig:RightUpLeg", "mixamorig:RightLeg", "mixamorig:RightFoot", "mixamorig:RightToeBase",
};
constexpr std::array<std::string_view, kJointCount> kSmplNames = {
    "pelvis", "spine3", "neck", "head", "head_top",
    "left_shoulder", "left_elbow", "left_wrist", "left_hand",
    "right_shoulder", "right_elbow", "right_wrist", "right_hand",
    "left_hip", "left_knee", "left_ankle", "left_foot",
    "right_hip", "right_knee", "right_ankle", "right_foot",
};

bool finite(const Vec3& p) { return p.allFinite(); }

}  // namespace

std::optional<JointNaming> parse_joint_naming(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "bodyskel") return JointNaming::Bodyskel;
  if (lower == "mixamo") return JointNaming::Mixamo;
  if (lower == "smpl") return JointNaming::Smpl;
  return std::nullopt;
}

std::string_view exported_joint_name(Joint j, JointNaming naming) {
  switch (naming) {
    case JointNaming::Mixamo: return kMixamoNames[static_cast<int>(j)];
    case JointNaming::Smpl: return kSmplNames[static_cast<int>(j)];
    case JointNaming::Bodyskel: break;
  }
  return joint_name(j);
}

void check_rig_input(const RigInput& rig, std::string_view who) {
  const std::string w(who);
  if (rig.mesh == nullptr) throw Error(w + ": RigInput has no mesh");
  const Mesh& mesh = *rig.mesh;
  if (!rig.vertex_part.empty() && rig.vertex_part.size() != mesh.positions.size())
    throw Error(w + ": vertex_part has " + std::to_string(rig.vertex_part.size()) +
                " entries but the mesh has " + std::to_string(mesh.positions.size()) +
                " vertices (give one Part per vertex, or none)");
  for (size_t v = 0; v < rig.vertex_part.size(); ++v) {
    const uint8_t p = rig.vertex_part[v];
    if (p >= kPartCount && p != kNoPart)
      throw Error(w + ": vertex_part[" + std::to_string(v) + "] = " + std::to_string(p) +
                  " is no Part (0.." + std::to_string(kPartCount - 1) + " or kNoPart)");
  }
  for (int j = 0; j < kJointCount; ++j)
    if (!finite(rig.joints.position[j]))
      throw Error(w + ": joint " + std::string(joint_name(static_cast<Joint>(j))) + " is not finite");
  if (!std::all_of(mesh.positions.begin(), mesh.positions.end(), finite))
    throw Error(w + ": the mesh has non-finite vertex coordinates");
  for (const Tri& t : mesh.triangles)
    for (uint32_t v : t)
      if (v >= mesh.vertex_count())
        throw Error(w + ": a triangle refers to vertex " + std::to_string(v) + " of " +
                    std::to_string(mesh.vertex_count()));
  const Vec3 up = rig.up_vector();
  const Vec3 side = rig.forward - rig.forward.dot(up) * up;
  if (!finite(rig.forward) || side.norm() < 1e-6f * std::max(1.0f, rig.forward.norm()))
    throw Error(w + ": forward direction (" + std::to_string(rig.forward.x()) + ", " +
                std::to_string(rig.forward.y()) + ", " + std::to_string(rig.forward.z()) +
                ") is zero or parallel to up " + rig.up.name());
}

void check_writable(const std::string& path, const RigInput& rig, const SkinWeights* skin) {
  try {
    check_rig_input(rig, "cannot write the rig");
  } catch (const OutputError&) {
    throw;
  } catch (const Error& e) {
    throw OutputError(path, e.what());
  }
  if (rig.mesh->triangles.empty()) throw OutputError(path, "cannot write the rig: the mesh has no triangles");
  if (skin == nullptr) return;
  const size_t n = rig.mesh->positions.size();
  if (skin->joint.size() != n || skin->weight.size() != n)
    throw OutputError(path, "cannot write the rig: skin weights for " + std::to_string(skin->joint.size()) +
                                " vertices, the mesh has " + std::to_string(n));
  for (size_t v = 0; v < n; ++v)
    for (int k = 0; k < 4; ++k)
      if (skin->joint[v][k] >= kJointCount || !std::isfinite(skin->weight[v][k]) || skin->weight[v][k] < 0.0f)
        throw OutputError(path, "cannot write the rig: bad skin influence at vertex " + std::to_string(v));
}

Vec3 joint_offset(const RigInput& rig, Joint j) {
  const auto parent = joint_parent(j);
  return parent ? Vec3(rig.joints[j] - rig.joints[*parent]) : rig.joints[j];
}

std::span<const Joint> child_joints(Joint j) {
  static const auto children = [] {
    std::array<std::vector<Joint>, kJointCount> c;
    for (int i = 0; i < kJointCount; ++i)
      if (auto p = joint_parent(static_cast<Joint>(i))) c[static_cast<int>(*p)].push_back(static_cast<Joint>(i));
    return c;
  }();
  return children[static_cast<int>(j)];
}

RigAxes rig_axes(const RigInput& rig) {
  RigAxes a;
  a.up = rig.up_vector().normalized();
  a.forward = (rig.forward - rig.forward.dot(a.up) * a.up).normalized();
  a.left = a.up.cross(a.forward);
  return a;
}

}  // namespace bodyskel
