// Chaining level-set segments into polylines: the cross-section loops of slicing
// (paper 3.1.1) and the geodesic isolines of the curve-skeleton stage (paper 3.2).
//
// Within one level, two segments that share an edge key meet at that edge's point, which
// the level-set code computes bit-identically for both (core/level_sets.h), so chaining
// needs no geometric tolerance. On a closed manifold mesh every key occurs exactly twice
// per level and every chain closes; a mesh boundary (hole, open sheet) gives an open
// chain. A key shared by three or more segment ends (a non-manifold edge) joins none of
// them: each chain simply ends there, the same way whatever the input order.
#pragma once

#include "core/level_sets.h"

#include <cstdint>
#include <vector>

namespace bodyskel {

struct Polyline {
  // Closed: n points and n segments, segment i from points[i] to points[(i + 1) % n]
  // (the first point is not repeated). Open: n points, n - 1 segments.
  std::vector<Vec3> points;
  std::vector<uint32_t> triangles;  // mesh triangle of each segment
  bool closed = false;
  uint32_t level = 0;  // k of LevelSpacing::value(k)
};

// All polylines, result[k] being those of level k (sets.spacing.count entries). Within a
// level, ordered by the smallest triangle index on each polyline. A polyline runs in the
// direction (a -> b) of the segment it was started from, its first segment in the input
// order; a neighbour met reversed (a non-orientable mesh) is flipped to follow. A closed
// polyline starts at that segment's point a. TBB-parallel across levels; hash-joined
// per level (linear time). Throws Error if level_offsets does not match spacing.count
// and segments.
std::vector<std::vector<Polyline>> chain_polylines(const LevelSets& sets);

}  // namespace bodyskel
