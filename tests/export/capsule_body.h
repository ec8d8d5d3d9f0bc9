// Test fixture: a standing body made of capsules around hand-placed joints, polygonised as
// one closed, connected surface (marching tetrahedra over the union's distance field), with
// every vertex labelled by the part of the capsule it lies on. Frame: +y up, facing +z,
// so the anatomical left is +x; units: metres (1.85 m tall).
#pragma once

#include "core/mesh.h"
#include "core/skeleton_types.h"
#include "export/rig.h"

#include <cstdint>
#include <string>
#include <vector>

namespace bodyskel::testing {

struct CapsuleBodyOptions {
  // Grid step of the polygonisation, metres: 0.02 gives ~9k vertices, 0.005 ~150k.
  float cell = 0.02f;
  // Arms hanging at the sides with the hands pressed against the thighs, so that hand and
  // thigh are one connected surface (as on a scan). Default: a gap of ~5 cm.
  bool hands_touch_thighs = false;
};

struct CapsuleBody {
  Mesh mesh;
  JointPositions joints;
  std::vector<uint8_t> part;  // Part per vertex
  SignedAxis up{Axis::Y, 1};
  Vec3 forward = Vec3::UnitZ();
  double unit_meters = 1.0;
  std::string unit_name = "meter";
};

CapsuleBody make_capsule_body(const CapsuleBodyOptions& options = {});

// The same body in another frame: +z up, facing -y, decimetres (p' = 10 (x, -z, y)).
CapsuleBody z_up_decimetres(const CapsuleBody& body);

// A RigInput viewing `body` (which must outlive it), with its frame and unit.
RigInput rig_input(const CapsuleBody& body);

}  // namespace bodyskel::testing
