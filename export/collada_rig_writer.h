// The rigged model as Collada 1.4.1 (.dae), the format the paper writes its result in.
//
// <library_geometries>: the mesh (positions, triangles). <library_controllers>: a skin
// on it with an identity bind_shape_matrix, the 21 joints by sid, their inverse bind
// matrices and the up to 4 weights per vertex. <library_visual_scenes>: the
// <node type="JOINT"> hierarchy rooted at the pelvis (each joint a translation matrix, the
// rest pose has no rotations) and the node instancing the skin with <skeleton>. All
// coordinates in the input's own frame and units; <asset> declares the input's up axis
// (what the input file declared, else the body's up axis — Collada has no negative up
// axes, so a body standing along -y is declared Y_UP) and its unit (when known; Collada
// then defaults to metres). Joint names follow `naming`; ids and sids are those names with
// every character that an XML NCName cannot hold (such as Mixamo's ':') replaced by '_'.
// A mesh with an origin (export/rig.h) is written relative to it, which the visual scene
// records: <extra><technique profile="bodyskel"><file_origin>x y z</file_origin>.
#pragma once

#include "export/rig.h"
#include "export/skin_weights.h"

#include <string>

namespace bodyskel {

// Writes `path` atomically (path + ".tmp", then rename). Throws OutputError.
void write_collada_rig(const std::string& path, const RigInput& rig, const SkinWeights& skin,
                       JointNaming naming = JointNaming::Bodyskel);

// The id/sid a joint gets in the Collada file: its name with characters outside
// [A-Za-z0-9_.-] replaced by '_'.
std::string collada_joint_sid(Joint j, JointNaming naming);

}  // namespace bodyskel
