// Level sets of a per-vertex scalar over a triangle mesh, at equally spaced values.
//
// One primitive serves two stages of the method: slicing (the scalar is the height
// dot(p, direction); paper 3.1.1) and geodesic isolines (the scalar is the geodesic
// distance; paper 3.2, eq. 4). A level v cuts triangle t when min(s) < v <= max(s)
// (a vertex counts as "above" when s >= v), so every cut triangle gives exactly one
// segment and no vertex ever lies on a level. Both end points lie on mesh edges; the
// point on edge (a, b) is always computed from the lower vertex index to the higher, so
// the two triangles sharing an edge produce the bit-identical point, and segments chain
// into polylines by edge key alone.
#pragma once

#include "core/mesh.h"

#include <cstdint>
#include <span>
#include <vector>

namespace bodyskel {

// Levels value(k) = first + k * step, k = 0 .. count-1; step > 0.
struct LevelSpacing {
  float first = 0.0f;
  float step = 1.0f;
  uint32_t count = 0;
  float value(uint32_t k) const { return first + static_cast<float>(k) * step; }
};

// One segment of one level inside one triangle. Oriented so that, seen from the side
// where the scalar grows, the triangle's front side (counter-clockwise winding) is on the
// segment's right: on a closed, outward-oriented surface sliced by height, outer loops run
// counter-clockwise seen from above.
struct LevelSegment {
  Vec3 a, b;            // end points, on edges edge_a and edge_b
  uint64_t edge_a = 0;  // edge_key() of the mesh edge a lies on
  uint64_t edge_b = 0;
  uint32_t level = 0;     // k of the level
  uint32_t triangle = 0;  // index into Mesh::triangles
};

// All segments, grouped by level (ascending), within a level by triangle index.
struct LevelSets {
  LevelSpacing spacing;
  std::vector<uint32_t> level_offsets;  // spacing.count + 1 entries
  std::vector<LevelSegment> segments;
  std::span<const LevelSegment> level(uint32_t k) const {
    return {segments.data() + level_offsets[k], segments.data() + level_offsets[k + 1]};
  }
};

// What to cut. Exactly one of `direction` (slicing: scalar = dot(p, direction)) or
// `field` (one value per mesh vertex) is used; see the factory functions.
struct LevelSetQuery {
  const Mesh* mesh = nullptr;
  LevelSpacing spacing;
  bool use_field = false;
  Vec3 direction = Vec3::UnitZ();
  std::span<const float> field;          // per vertex; +inf marks vertices outside the domain
  std::span<const uint32_t> triangles;   // subset of triangles to cut; empty = all

  static LevelSetQuery slices(const Mesh& m, const Vec3& dir, LevelSpacing s) {
    LevelSetQuery q;
    q.mesh = &m; q.spacing = s; q.direction = dir;
    return q;
  }
  static LevelSetQuery isolines(const Mesh& m, std::span<const float> field, LevelSpacing s,
                                std::span<const uint32_t> tris = {}) {
    LevelSetQuery q;
    q.mesh = &m; q.spacing = s; q.use_field = true; q.field = field; q.triangles = tris;
    return q;
  }
};

}  // namespace bodyskel
