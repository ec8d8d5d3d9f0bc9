// The point of a line segment nearest to a point.
#pragma once

#include "core/mesh.h"

#include <algorithm>

namespace bodyskel {

struct SegmentPoint {
  float t = 0;         // 0 at a, 1 at b (clamped)
  float distance = 0;  // from the query point
};

// Nearest point of segment [a, b] to p; t = 0 for a zero-length segment.
inline SegmentPoint nearest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const float len2 = ab.squaredNorm();
  SegmentPoint s;
  s.t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0f, 1.0f) : 0.0f;
  s.distance = (a + s.t * ab - p).norm();
  return s;
}

}  // namespace bodyskel
