// The rigged model as glTF 2.0 binary (.glb).
//
// Scene: the skinned mesh node "body" (a scene root, as glTF wants skinned meshes) and a
// node "rig" holding the joint hierarchy, rooted at the pelvis. Vertex positions and joint
// translations are in the input's own coordinates and units; "rig" carries the rotation
// and scale from those to glTF's frame (+Y up, +Z the character's front, metres; the scale
// is 1 when the input's unit is unknown), and the inverse bind matrices are taken relative
// to "rig", so the skinned body stands upright in any viewer while a reader that walks the
// joints below "rig" gets joints.json back exactly. Joint nodes have translations only (the
// rest pose has no rotations). The skin lists all 21 joints in Joint order (JOINTS_0 values
// are Joint values); leaves carry no weight. JOINTS_0 unsigned byte, WEIGHTS_0 float, up to
// 4 influences, normalised. A mesh with an origin (export/rig.h) is written relative to
// it, and "rig" records it in its extras: {"file_origin": [x, y, z]}, in input units.
#pragma once

#include "export/rig.h"
#include "export/skin_weights.h"

#include <string>

namespace bodyskel {

// Writes `path` atomically (path + ".tmp", then rename). Throws OutputError.
void write_glb(const std::string& path, const RigInput& rig, const SkinWeights& skin,
               JointNaming naming = JointNaming::Bodyskel);

}  // namespace bodyskel
