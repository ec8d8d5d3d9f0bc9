// The rest skeleton as BVH (Biovision hierarchy), for motion-retargeting tools.
//
// HIERARCHY: the pelvis is the ROOT (OFFSET 0 0 0, channels Xposition Yposition Zposition
// Zrotation Xrotation Yrotation), every other joint with children a JOINT whose OFFSET is
// its position relative to its parent (channels Zrotation Xrotation Yrotation), and the
// leaves (head_top, hands, feet) are the End Sites of their parents, as BVH has it.
// MOTION: one frame, the rest pose: the root's position channels hold the pelvis position
// (so readers that add OFFSET and channels and readers that take the channels as the
// absolute position agree), all rotations 0. Coordinates in the input's own frame and
// units (BVH cannot declare either; most tools assume +Y up). Joint names follow `naming`.
#pragma once

#include "export/rig.h"

#include <string>

namespace bodyskel {

// Writes `path` atomically (path + ".tmp", then rename). Throws OutputError.
void write_bvh(const std::string& path, const RigInput& rig, JointNaming naming = JointNaming::Bodyskel);

}  // namespace bodyskel
