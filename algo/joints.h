// Joint placement (paper 3.3): 21 named joints from the curve skeleton and the
// segmentation, then the embedding refinement that keeps every bone inside the body.
//
//  - end joints: head_top = the torso's end point; hand halfway from the finger tips to
//    the wrist; foot at foot_fraction of the toe -> ankle chain;
//  - from the segmentation (3.3.1 (2)): the cuts cannot see the joints themselves, so the
//    shoulder sits shoulder_below_top under the top of the shoulder (or
//    shoulder_above_armpit above the armpit cut), on the hanging arm's fitted axis when
//    that runs near vertical, else above the arm chain's root (a T-pose or raised arm: on
//    the fitted arm axis at the shoulder boundary), the hip hip_above_crotch above the
//    fitted thigh axis at the crotch, the pelvis a little above the hips' middle, the
//    chest on the torso chain at the armpits' height (3.3.1 (1));
//  - from the cross-section profile (3.3.1 (3)): the wrist wrist_past_narrowest beyond the
//    geodesic isoline past the fingers that is narrowest relative to the palm before it,
//    the neck neck_below_thinnest under the thinnest horizontal torso section above the
//    armpits; the ankle on the fitted shank axis at ankle_height (the thinnest shank
//    section lies well above the ankle joint);
//  - elbow and knee from proportions (eq. 6, published segment ratios), taken on the
//    chain, which follows a bent limb (3.3.1 (4));
//  - refinement (3.3.2): a joint outside the body moves to its chain's nearest point
//    inside (max_outside_move); then a joint whose bone leaves the body moves to nearby
//    points of its chain until none does, within max_refine_move.
// All in the canonical frame (algo/orientation.h).
#pragma once

#include "algo/curve_skeleton.h"
#include "algo/segmentation.h"
#include "core/mesh.h"
#include "core/skeleton_types.h"

#include <optional>
#include <string>
#include <vector>

namespace bodyskel {

class InsideTest;
class TriangleBvh;

struct JointOptions {
  // Elbow along shoulder -> wrist and knee along hip -> ankle (eq. 6). Winter's segment
  // lengths (upper arm 0.186 H, forearm 0.146 H; thigh 0.245 H, shank 0.246 H) give
  // 0.56 and 0.50. The elbow's is taken to the wrist's narrowest isoline, not to the wrist
  // joint past it (below): there the rigs' elbows lie at 0.48-0.57 of the way (the seven
  // real models) and the generator's at 0.57-0.58.
  float elbow_fraction = 0.56f;
  float knee_fraction = 0.50f;
  // The wrist joint this far (fraction of stature) past the forearm's narrowest isoline
  // towards the hand: the forearm narrows to just above the wrist joint. Measured
  // 2026-12-25: the narrowest isoline lay 0.8-2.4 % of stature short of the rigs' wrists
  // along the forearm on six of the seven real models (q_adventurer 0.1 %) and 1.7 % short
  // on 40 generated arms-down bodies. 0.01 took the real wrists from 0.37-2.27 % to
  // 0.25-1.35 % of the bounding box off (q_adventurer 0.37 -> 0.81), mean core error 1.32
  // -> 1.24 % (0.005: 1.28, 0.015: 1.24; with the elbow taken to the wrist joint instead
  // of the isoline: 1.31), and the means of ten generated sets of 40 (arms down, A- and
  // T-poses, mixed, cartoons, artefacts) by 0.05-0.12 %; an eleventh, hands on thighs,
  // +0.01 %.
  float wrist_past_narrowest = 0.01f;
  // Head joint between neck and head top (MakeHuman and Mixamo rigs put the skull base
  // at about 0.35-0.4 of the way).
  float head_fraction = 0.38f;
  // The neck joint this far (fraction of stature) below the thinnest section: rigs put it
  // at the neck's base, and the thinnest section lies above it on all seven real models
  // (0.4-1.4 %, mean 0.9 %) and on generated bodies (3.1 %). Measured 2026-12-25, mean
  // core error: real 1.39 % at 0 -> 1.37 % at 0.005 and 0.01 -> 1.38 % at 0.015 (the neck
  // nearer on six of the seven); 60 A-poses 1.08 -> 1.03 %, 60 arms down 1.09 -> 1.02 %,
  // 40 T-poses 1.00 -> 0.96 % at 0.01.
  float neck_below_thinnest = 0.01f;
  // Heights the cuts cannot see, as fractions of stature (anatomical proportions; see
  // Winter's table: shoulder 0.818 H, hip joint 0.530 H, ankle 0.039 H):
  float shoulder_above_armpit = 0.04f;  // shoulder joint above the armpit cut
  // Arms hanging along the flank (slant, Segmentation::arm_degrees, at most
  // shoulder_top_max_degrees from vertical): where a surface is given, the shoulder sits
  // shoulder_below_top under the top of the shoulder instead, the first surface straight
  // above the joint the cut rule places. The cut is a poor reference there: the arm parts
  // from the trunk below the axilla, lower the closer it hangs. The top is the skin over
  // the acromion; the humeral head's centre lies about 5 cm (0.03 of 1.75 m) under it.
  // Measured 2026-12-25 on 40 generated arms-down bodies: the generator's shoulder
  // 4.98 +- 0.64 % of stature above the cut, 3.05 +- 0.22 % under the top; the real models
  // 2.1-4.0 % under the top (ninja, arms down: 6.9 % above its cut, 3.1 % under its top).
  // The top is used when the joint it gives lies shoulder_above_armpit_min .. _max above
  // the cut (a hole or a gap there lets the ray out to the next surface up, or to none).
  float shoulder_below_top = 0.03f;
  float shoulder_above_armpit_min = 0.01f;
  float shoulder_above_armpit_max = 0.09f;
  // Arms held out further part from the trunk at the axilla, where the cut rule is as
  // good, and their joint's position across is rougher (a medial one finds the slope to
  // the neck). Default 35: generated arms-down bodies hang 18-28 degrees, ninja 5, the
  // MakeHuman A-poses 43-46.
  float shoulder_top_max_degrees = 35.0f;
  // Hanging arms: the shoulder's horizontal position from the line through the arm's
  // isolines from shoulder_axis_window below the armpit cut up to 0.01 below it (fractions
  // of stature), as far as they are round closed rings, followed up to the shoulder, when
  // that line is within acos(shoulder_axis_min_vertical) (~32 degrees) of vertical; else
  // the chain's root node. The root node is the last isoline's centre, which ends wherever
  // the cut leaves the arm's farthest points: clothing shells moved it up to 7 % of
  // stature sideways. Arms held further out keep it: there the line is followed sideways
  // about as far as up, and the isolines near the armpit tilt (on the MakeHuman A-poses,
  // at 42 degrees, it put the shoulders 2 % of stature medial of their rigs').
  // 40 synthetic arms-down bodies (2026-12-13): mean core error 1.10 -> 1.04 % (window
  // 0.06 / 0.10: 1.05 / 1.03 %); the real set unchanged.
  float shoulder_axis_window = 0.08f;
  float shoulder_axis_min_vertical = 0.85f;
  // T-pose: the shoulder joint this far (fraction of stature) out along the arm from the
  // lateral cut, which runs through the armpit: the humeral head's centre lies about its
  // radius lateral of the axilla. 0.015 moved q_adventurer's shoulders from 1.5 % of
  // stature medial of its rig's to 0.04 %, synthetic T-poses' from 3.6 to 2.1 % (2026-12-12).
  float shoulder_outside_cut = 0.015f;
  float hip_above_crotch = 0.05f;       // hip joint above the crotch
  float pelvis_above_hips = 0.01f;      // root joint above the hips' midpoint
  float ankle_height = 0.045f;          // ankle joint above its leg's sole (Segmentation::sole_z)
  // Foot joint at this fraction of the toe -> ankle chain, from the toe (ball of foot).
  float foot_fraction = 0.35f;
  // Manual assists (fractions of stature above the floor), paper 3.3.1 (5).
  std::optional<float> hip_height;
  // Bone samples tested against the surface in the refinement.
  int bone_samples = 12;
  // Refinement tries at most this many nodes of a joint's chain, nearest first.
  int max_refine_steps = 12;
  // ... and moves it at most this fraction of stature: a bone that needs more is left
  // where the method put it, with a warning (the surface there is likely open).
  float max_refine_move = 0.03f;
  // A joint that lies outside the body itself (head top aside, which is on the surface by
  // definition) first moves to the nearest point of its chain inside, up to this fraction
  // of stature: no joint belongs outside, and its bones cannot be mended around it.
  float max_outside_move = 0.08f;
};

struct JointResult {
  JointPositions joints;  // canonical frame
  std::vector<std::string> warnings;
  int refined_joints = 0;  // joints moved by the embedding refinement
  int bones_outside = 0;   // bones still leaving the body after refinement
};

// What place_joints may ask of the surface (built on the same canonical mesh); either may
// be null.
struct JointSurface {
  const TriangleBvh* bvh = nullptr;    // the shoulder's top; null: the armpit cut rule alone
  const InsideTest* inside = nullptr;  // the embedding refinement; null: skipped
};

JointResult place_joints(const Mesh& canonical, float stature, const Segmentation& seg, const CurveSkeleton& sk,
                         const JointSurface& surface, const JointOptions& options = {});

}  // namespace bodyskel
