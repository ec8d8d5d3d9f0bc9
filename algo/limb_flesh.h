// Part labels that follow the flesh of the limbs, once the joints are known.
//
// The paper's cuts are planes: horizontal at the armpit and the crotch, vertical at a
// T-pose shoulder. They give the deltoid and the buttocks to the torso, and the top of a
// T-pose shoulder to the arm, where a rigger (and the skinning) wants the flesh of the
// upper arm and the thigh on the limb. This pass moves each limb's boundary with the torso
// to the surface of a capsule around the limb's upper bone (shoulder -> elbow, hip ->
// knee), whose radius is measured from the limb's own vertices:
//  - a torso vertex inside the capsule joins the limb;
//  - a limb vertex outside it, on the root half of that bone and nearer to it than to the
//    next bone (elbow -> wrist, knee -> ankle), returns to the torso.
// Vertices of other parts and kNoPart are left alone. Measured on synthetic bodies against
// the generator's flesh labels (2026-12-12): 87-90 % -> 94-99 % agreement.
#pragma once

#include "core/mesh.h"
#include "core/skeleton_types.h"

#include <cstdint>
#include <vector>

namespace bodyskel {

struct LimbFleshOptions {
  // The capsule's radius: this factor times the median distance from the bone of the
  // limb's vertices that project onto [radius_from, radius_to] of the bone's length.
  // Default 1.3 over 0.1-0.4: the upper third of a thigh or upper arm is its thickest, and
  // the flesh there bulges past the median (deltoid, gluteus).
  float tolerance = 1.3f;
  float radius_from = 0.1f;
  float radius_to = 0.4f;
};

// `labels` (one Part or kNoPart per vertex of `canonical`) is updated in place. `joints`
// are in the same (canonical) frame. TBB-parallel over vertices, limbs one after another.
void follow_limb_flesh(const Mesh& canonical, const JointPositions& joints, std::vector<uint8_t>& labels,
                       const LimbFleshOptions& options = {});

}  // namespace bodyskel
