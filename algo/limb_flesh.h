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
// Vertices of other parts and kNoPart are left alone.
//
// The capsule's axis is the limb's own: the bone's ends projected onto the line through the
// limb's round curve-skeleton isolines along that bone. A shoulder or hip 1 % of stature
// off the flesh's axis (the joints place them by height and by rules, not by the flesh)
// would tilt and shift the capsule by as much and hand a band of the shoulder cap or the
// groin to the wrong side. Measured on synthetic bodies against the generator's flesh
// labels (2026-12-13, 12 bodies, T / A / arms down): planar cuts 87-90 %, capsule on the
// bones 93.6-99.1 % (mean 96.5), capsule on the fitted axes 97.3-98.6 % (mean 98.0). The
// capsule's radius is measured per angular sector around the bone (the flesh of a limb's
// root is not round).
#pragma once

#include "algo/curve_skeleton.h"
#include "core/mesh.h"
#include "core/skeleton_types.h"

#include <cstdint>
#include <vector>

namespace bodyskel {

struct LimbFleshOptions {
  // The capsule's radius: this factor times the median distance from the bone of the
  // limb's vertices that project onto [radius_from, radius_to] of the bone's length,
  // weighted by area (a third of each of the limb's triangles at each corner), so a densely
  // meshed patch does not pull it.
  // Default 1.3 over 0.1-0.4: the upper third of a thigh or upper arm is its thickest, and
  // the flesh there bulges past the median (deltoid, gluteus). Where less than half of the
  // window lies past the start of the limb's labelled surface along the bone (a hanging
  // arm's armpit cut can lie 0.45 down it), the window's end moves down to keep that half.
  float tolerance = 1.3f;
  float radius_from = 0.1f;
  float radius_to = 0.4f;
  // ... measured in this many sectors around the bone (equal steps of the diamond angle:
  // exact quadrants or octants for 4 or 8), each its own median (a sector without limb
  // surface takes the whole limb's): the top of a thigh reaches farther on the hip's side
  // than between the legs, an upper arm's root farther over the deltoid than into the
  // armpit, and one radius all round gave the hip's side to the torso and the inner
  // thigh's top to the leg. Default 8; measured 2026-12-13 against the generator's labels
  // (18 bodies per set, seeds 100-105, three poses, the pipeline's labels): one radius /
  // 8 sectors: clean 97.5 / 97.7 %, every artefact at once 95.1 / 96.9 %, uneven density
  // 95.4 / 97.3 %, holes 96.8 / 97.3 %, shells 97.1 / 97.5 % (4, 12 and 16 sectors of equal
  // angle came within 0.3 % of 8).
  uint32_t sectors = 8;
  // A second pass measures the radii again, from the first pass's labels over
  // [root_from, radius_to] with this tolerance, and labels from the labels as given. The
  // planar cuts leave the root's flesh (the top of a thigh over the hip, of an upper arm
  // over the shoulder) on the torso, so the first radii come from below it, where a
  // tapering limb is thinner; the first capsule takes the root in, and the second measures
  // it. The lower tolerance: the second window holds the root's thick flesh. A
  // root_tolerance of 0 labels from the first pass alone. Defaults 0 and 1.25; measured
  // 2026-12-13 against the generator's labels (the pipeline's, 30k triangles, three poses)
  // as one pass -> two, means over 12 / 18 / 30 bodies (seeds 3-11, 100-105, 200-209):
  // clean 98.0 / 97.7 / 98.4 -> 98.4 / 97.9 / 98.5 %, every artefact at once 97.0 / 96.9 /
  // 97.6 -> 97.5 / 97.1 / 97.7 %, uneven density 97.6 / 97.3 / 98.2 -> 98.2 / 97.3 /
  // 98.4 %, shells, holes and noise +0.1 to +0.3 (every one of the 24 means up; a few
  // bodies down, the most an A-pose whose generator gives its lateral hip to the torso,
  // 95.1 -> 93.6 %). 1.2 and 1.3 were lower than 1.25 on most sets. The second pass
  // doubles the cost: 10-11 -> 20-24 ms at 1M triangles (of ~400 ms end to end).
  float root_from = 0.0f;
  float root_tolerance = 1.25f;
  // The axis: a line through the limb's axis nodes (CurveSkeleton) that project onto
  // [axis_from, axis_to] of the bone and whose isolines are round (radius_spread below
  // max_spread of radius_mean: a hole or a clothing seam makes an isoline ragged and its
  // centroid drift), when at least min_axis_nodes qualify; otherwise the bone itself (an
  // A-pose arm cut at the armpit keeps only a few upper-arm nodes, too few for a
  // direction). Default 0.15-0.7 keeps clear of the root cap and of the elbow or knee
  // bend; at the default 60 isolines a whole upper arm or thigh holds 9-12.
  float axis_from = 0.15f;
  float axis_to = 0.7f;
  float max_spread = 0.1f;
  size_t min_axis_nodes = 6;
};

// `labels` (one Part or kNoPart per vertex of `canonical`) is updated in place. `joints`
// and `skeleton` are in the same (canonical) frame. Each of the two passes is two TBB-
// parallel loops, one over the triangles (the radii), one over the vertices (the labels,
// limbs in order per vertex).
void follow_limb_flesh(const Mesh& canonical, const JointPositions& joints, const CurveSkeleton& skeleton,
                       std::vector<uint8_t>& labels, const LimbFleshOptions& options = {});

}  // namespace bodyskel
