// From body parameters to a skeleton with rigger-placed joints and the flesh around it.
//
// Model frame: metres, +y up, +z the facing direction, +x the character's anatomical left
// (right-handed); soles on y = 0 (the lower one when legs differ), body centred on x = 0.
//
// Where the joints sit (all inside the flesh):
//  pelvis     between the hip joints, 3.5 % of the stature above them, mid-depth;
//  chest      on the spine at sternum height (36 % of the way from neck base to pelvis);
//  neck       neck base, on the axis of the neck where it meets the shoulders;
//  head       top of the neck / skull base (30 % of the head height above the chin);
//  head_top   top of the skull, 1.2 % of the head height below its surface;
//  shoulder   centre of the humeral head, under the shoulder top;
//  elbow, knee  on the limb axis at the bend;
//  wrist, ankle the thinnest point of the forearm / shin, where hand / foot begin;
//  hand       middle of the hand: 45 % of the wrist-to-fingertip length from the wrist;
//  hip        centre of the thigh top;
//  foot       ball of the foot: 72 % of the heel-to-toe length from the heel, low in the foot.
//
// Shape: torso = rounded boxes (chest, waist, pelvis; belly and breast ellipsoids optional)
// + a shoulder capsule + a neck capsule; head = skull, jaw and nose ellipsoids; each limb =
// tapered capsules and a calf; feet and hands are rounded slabs (flat soles, no pointed tips
// that would mesh into loose specks): a foot pointing forward (turned out by toe_out), a
// mitten hand or a palm with four touching fingers and a thumb.
// Blend tree (k = smooth-minimum radius, H = stature): torso = smin(core (k 0.04 H),
// head, 0.025 H); leg_l/leg_r and arm_l/arm_r are joined by a hard minimum (they never
// fuse into each other); body = smin(smin(torso, legs, 0.03 H), arms, 0.025 H); each
// arm = smin(arm capsules, hand, 0.008 H).
// Clearances: the leg spread is raised in 0.5 degree steps (up to 20) until the legs are a
// gap apart everywhere below the crotch's blend zone; in A and Down the arm angle is raised
// likewise (below 90) until the arm, from 40 % down the upper arm to the fingertips, clears
// torso and legs by the gap plus half the shoulder blend radius (so the blend cannot bridge
// the armpit). The gap is the wanted one (below) if reachable, else min_gap * stature.
//
// Meshing resolution (mesh_cell > 0, the marching-cubes cell the surface will be meshed
// with): features thinner than the grid would break apart or alias into handles, so
//  - every limb, hand and foot radius is at least 0.9 cells (a tube thinner than the
//    lattice's covering radius, 0.87 cells, can fall between lattice points and break);
//  - the wanted gap is max(min_gap * stature, 1.5 cells): coarse meshes get wider-spread
//    limbs where the body allows, but for it an A-pose opens by at most 15 degrees and a
//    Down pose keeps its hands kDownHandDrop below the crotch;
//  - fingers are built only when a cell is at most 0.45 of a finger radius (~0.2 % of the
//    stature, i.e. a few hundred thousand triangles); coarser bodies get mitten hands.
// Joint positions do not depend on it except through the arm angle and leg spread.
#pragma once

#include "core/skeleton_types.h"
#include "datasets_gen/body_field.h"
#include "datasets_gen/body_params.h"

#include <array>

namespace bodyskel {

// Pose::Down keeps the fingertips at least this fraction of the stature below the crotch
// (enough for a horizontal slice between them and the crotch's blend zone to cut both
// hands and both legs).
inline constexpr float kDownHandDrop = 0.035f;

struct BodyModel {
  BodyShape shape;
  JointPositions joints;             // model frame
  float arm_angle = 0.0f;            // degrees actually used (>= BodyParams::arm_angle)
  float leg_spread = 0.0f;           // degrees actually used (>= BodyParams::leg_spread)
  float height = 0.0f;               // top of the head above the floor, metres
  float crotch_height = 0.0f;        // lowest point of the pelvis flesh (legs part below)
  Vec3 crotch = Vec3::Zero();        // that point, on the body's mid-plane
  std::array<Vec3, 2> armpits{};     // [left, right] a point in each armpit hollow
  std::array<Vec3, 2> soles{};       // [left, right] under the middle of each foot, on its sole
  std::array<Vec3, 2> fingertips{};  // [left, right] end of the hand
  float waist_height = 0.0f;         // centre height of the waist (the narrow torso slab)
  float leg_gap = 0.0f;              // clearances kept (metres), see above
  float arm_gap = 0.0f;              // (0 in T-pose: not checked)
  bool fingers = false;              // fingers built (BodyParams::fingers and fine enough)
};

// Throws InputError (via validate) for parameters out of range, a negative mesh_cell, and
// when the legs or arms cannot be given their clearance (too thick for any allowed spread or
// arm angle).
BodyModel build_body_model(const BodyParams& params, float mesh_cell = 0.0f);

}  // namespace bodyskel
