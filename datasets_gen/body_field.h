// The body surface as an implicit function: capsules and ellipsoids blended by smooth
// minima in a fixed tree, evaluated cheaply in a region by pruning what cannot matter there.
//
// Primitive distances (negative inside, in metres):
//  - tapered capsule from a (radius ra) to b (radius rb): |p - q(t)| - r(t), t = the
//    projection of p on the segment, clamped; Lipschitz sqrt(1 + ((rb - ra) / |b - a|)^2);
//  - ellipsoid (centre, orthonormal axes, radii): (|p'/radii| - 1) * min(radii), which is
//    1-Lipschitz and never overestimates the true distance (it underestimates along the
//    long axes, so blends reach farther there: keep ellipsoids round-ish);
//  - rounded box (centre, orthonormal axes, half extents e, rounding ra): the exact
//    distance to the box minus ra, 1-Lipschitz (torso slabs: e.z = 0 gives a stadium
//    seen from above and a rounded rectangle seen from the front).
// Blending: primitives belong to groups; a group is an n-ary smooth minimum with its own
// radius k, G = m - k/4 * min(S, 1), m = the smallest member distance, S = sum over the
// other members of max(0, 1 - (d - m)/k)^2 (for two members this is the usual quadratic
// smooth minimum). Groups are joined by binary smooth minima (k = 0: a hard minimum, so the
// two legs, or the two arms, never bridge into each other).
//
// Pruning (sample()): from each primitive's distance at the region's centre and its
// Lipschitz constant, every group and node gets bounds over the region. A member that is
// k beyond the group's best everywhere adds exactly 0 and is never the minimum; an operand
// that is k above its sibling everywhere leaves smooth_min returning the sibling exactly.
// Both are dropped, so sample() returns value()'s bits at every point of the region (not
// only below exact_below) while evaluating only the few primitives that matter there.
#pragma once

#include "core/skeleton_types.h"
#include "datasets_gen/marching_cubes.h"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

namespace bodyskel {

struct Primitive {
  enum class Kind : uint8_t { Capsule, Ellipsoid, Box };
  Kind kind = Kind::Capsule;
  Part part = Part::Torso;  // the body part this flesh belongs to (vertex labels)
  // False for a pad that joins two parts where they touch (BodyParams::touch,
  // knees_together): it shapes the surface but names no part, so its surface takes the
  // part of the nearest other flesh.
  bool names_part = true;
  uint8_t group = 0;        // blend group (BodyShape::group_k)
  // Capsule: a, b, ra, rb. Ellipsoid: a = centre, axes (columns, orthonormal), radii.
  // Box: a = centre, axes, radii = half extents (>= 0), ra = rounding.
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();
  float ra = 0.0f, rb = 0.0f;
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();
  Vec3 radii = Vec3::Ones();

  static Primitive capsule(Part part, uint8_t group, const Vec3& a, const Vec3& b, float ra, float rb);
  static Primitive ellipsoid(Part part, uint8_t group, const Vec3& centre, const Eigen::Matrix3f& axes,
                             const Vec3& radii);
  static Primitive box(Part part, uint8_t group, const Vec3& centre, const Eigen::Matrix3f& axes,
                       const Vec3& half_extents, float rounding);
  float lipschitz() const;
  Aabb sublevel_box(float level) const;  // contains every p with distance <= level
  void translate(const Vec3& t) { a += t; b += t; }
};

// Binary node of the blend tree: operands are group g (< group count) or node n (group
// count + n). Nodes are evaluated in order; the last one is the root; every group and
// node but the root feeds exactly one node.
struct BlendNode {
  uint16_t lhs = 0, rhs = 0;
  float k = 0.0f;  // 0: hard minimum
};

struct BodyShape {
  std::vector<Primitive> primitives;
  std::vector<float> group_k;    // blend radius of each group (> 0)
  std::vector<BlendNode> nodes;  // at least one
};

class BodyField : public ScalarField {
 public:
  // Sorts primitives by group. Throws InputError for an empty shape, a blend tree that is
  // not a tree, or more than 16 groups / 16 nodes / 48 primitives in a group.
  explicit BodyField(BodyShape shape);

  Aabb bounds() const override { return bounds_; }
  float value(const Vec3& p) const override;
  float lipschitz() const override { return lipschitz_; }
  float sample(const Aabb& region, float exact_below, std::span<const Vec3> points,
               std::span<float> out) const override;

  // Distance of primitive i (in shape().primitives order) at p.
  float primitive_distance(size_t i, const Vec3& p) const;

  // Part of each point = part of the primitive naming a part (Primitive::names_part) with
  // the smallest distance there (the
  // flesh the point lies on; see SyntheticBody::vertex_part). Parallel, culled.
  std::vector<uint8_t> dominant_parts(std::span<const Vec3> points) const;
  // Same for one point, every primitive: the reference for tests.
  uint8_t dominant_part_reference(const Vec3& p) const;

  const BodyShape& shape() const { return shape_; }

 private:
  // Precomputed form of a primitive: capsule a, ab, 1/|ab|^2, ra, rb - ra; ellipsoid
  // centre a and M = diag(1/radii) * axes^T, scale = min radius; box centre a, M = axes^T,
  // ab = half extents, ra = rounding.
  struct Compiled {
    Primitive::Kind kind;
    Vec3 a, ab;
    float inv_len2, ra, dr;
    Eigen::Matrix3f m;
    float scale;
    float distance(const Vec3& p) const;
  };
  struct Plan;  // what to evaluate in a region (body_field.cpp)
  Plan plan_for(const Aabb& region) const;
  float evaluate(const Vec3& p, const Plan& plan) const;

  BodyShape shape_;
  std::vector<Compiled> compiled_;
  std::vector<uint16_t> group_begin_;  // primitives of group g: [group_begin_[g], group_begin_[g + 1])
  Aabb bounds_;
  float lipschitz_ = 1.0f;
  float max_path_k_ = 0.0f;  // largest sum of blend radii from a group up to the root
};

}  // namespace bodyskel
