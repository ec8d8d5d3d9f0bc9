// Skin weights: how strongly each joint moves each vertex (linear blend skinning).
//
// Bone heat (Baran and Popovic 2007, "Automatic rigging and animation of 3D characters",
// section 4): for every influence joint j solve
//     (-Laplacian + H) w_j = H p_j
// over the surface, where H is diagonal with H_v = c / d(v)^2, d(v) the distance from v to
// its nearest bone, and p_j(v) = 1 when that bone's weight goes to j. Discretised as
// (L + M H) w_j = M H p_j with L the cotangent stiffness matrix and M the lumped vertex
// areas, which is symmetric positive definite: one sparse Cholesky factorisation (Eigen
// SimplicialLDLT) serves all joints.
//
// Convention. Influences are on joint nodes, as glTF and Collada skins want them: the
// weight of bone parent -> child goes to the joint at the bone's head, the parent end
// (the joint the bone rotates about). So the leaves (head_top, hands, feet) never carry
// weight; the 16 joints with children do (is_influence_joint).
//
// Visibility. The paper takes the nearest bone *visible* from the vertex. Here the body
// parts stand in for visibility: a vertex may only bind to bones of its own part
// (part_bones), and the Laplacian has no edges between unrelated parts (a hand touching a
// thigh on a scan does not conduct heat), and the final weights are masked to the joints
// its part allows (part_allows_joint) — so no hand-to-thigh bleeding when the arms hang
// at the sides:
//   torso     -> pelvis, chest, neck, head; shoulders and hips by diffusion near the
//                boundaries with the limbs
//   left arm  -> chest, left shoulder, left elbow, left wrist   (right arm likewise)
//   left leg  -> pelvis, left hip, left knee, left ankle        (right leg likewise)
//   kNoPart   -> any joint
//
// Dense meshes. Above SkinWeightOptions::max_solve_vertices the system is solved on a
// vertex-clustered copy (export/vertex_clustering.h, clusters never mix parts) and the
// weights are carried back to every vertex by barycentric interpolation on the nearest
// coarse triangle around its cluster.
#pragma once

#include "export/rig.h"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace bodyskel {

struct SkinWeightOptions {
  // c of H_v = c / d(v)^2: how strongly a vertex is pinned to its nearest bone against
  // the smoothing of the Laplacian. Smaller gives smoother, wider blends. Baran and
  // Popovic use 1. Dimensionless (the system is scale-invariant). Default 1.
  double heat_constant = 1.0;
  // Meshes with more vertices than this are solved on a clustered copy. Sparse Cholesky
  // cost grows faster than linearly; 50k vertices factor in well under a second.
  // Default 50000.
  uint32_t max_solve_vertices = 50000;
  // Vertices of the clustered copy (approximate: the cell size is chosen for it). 30k
  // vertices resolve a standing body at ~1 % of its height, finer than any bend region.
  // Default 30000.
  uint32_t coarse_vertices = 30000;
  // Influences below this (after normalising the up to 4 largest) are dropped and the rest
  // renormalised: tiny weights cost exporters and GPUs and move nothing visibly.
  // Default 0.01.
  float min_weight = 0.01f;
};

// Up to 4 influences per vertex, largest first. joint[v][k] is a Joint (as uint8_t) and
// weight[v][k] its weight; unused slots have joint 0 and weight 0. The weights of a vertex
// sum to 1 (to float rounding) and are >= 0.
struct SkinWeights {
  std::vector<std::array<uint8_t, 4>> joint;
  std::vector<std::array<float, 4>> weight;
};

// A bone: the segment from joint `head` (parent) to joint `tail` (child). Its weight goes
// to `head`.
struct Bone {
  Joint head, tail;
};

// The 20 bones of the skeleton, one per joint with a parent.
std::span<const Bone> skeleton_bones();

// Whether joint j can carry skin weight (it is the head of a bone).
bool is_influence_joint(Joint j);

// The bones a vertex labelled `part` (a Part or kNoPart) may take as its nearest bone.
std::span<const Bone> part_bones(uint8_t part);

// Whether a vertex labelled `part` may be weighted to joint j (list above).
bool part_allows_joint(uint8_t part, Joint j);

// Bone-heat weights. Throws bodyskel::Error for an invalid RigInput (check_rig_input).
SkinWeights compute_skin_weights(const RigInput& rig, const SkinWeightOptions& options = {});

// Reference: every vertex rigidly bound (weight 1) to the head joint of its nearest bone
// among part_bones, by straight distance. What bone heat reduces to far from the joints.
SkinWeights compute_rigid_skin_weights(const RigInput& rig);

}  // namespace bodyskel
