#include "algo/triangle_queries.h"

#include <algorithm>
#include <utility>

namespace bodyskel {

namespace {
Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const float len2 = ab.squaredNorm();
  if (!(len2 > 0)) return a;
  return a + std::clamp(ab.dot(p - a) / len2, 0.0f, 1.0f) * ab;
}
}  // namespace

WatertightRay::WatertightRay(const Vec3& origin, const Vec3& dir) : origin_(origin), dir_(dir) {
  dir.cwiseAbs().maxCoeff(&kz_);
  kx_ = (kz_ + 1) % 3;
  ky_ = (kx_ + 1) % 3;
  // Keep the projected triangles' winding (not needed for the tests, which accept both
  // windings, but it keeps the barycentrics' meaning independent of dir's sign).
  if (dir[kz_] < 0) std::swap(kx_, ky_);
  sx_ = dir[kx_] / dir[kz_];
  sy_ = dir[ky_] / dir[kz_];
  sz_ = 1.0f / dir[kz_];
}

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const Vec3 cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  // Edge regions; each denominator is the squared edge length, so a degenerate
  // (zero-length) edge is skipped rather than divided by.
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) return a + (d1 / (d1 - d3)) * ab;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) return a + (d2 / (d2 - d6)) * ac;
  const float va = d3 * d6 - d5 * d4;
  const float e = d4 - d3, f = d5 - d6;
  if (va <= 0 && e >= 0 && f >= 0 && e + f > 0) return b + (e / (e + f)) * (c - b);
  const float sum = va + vb + vc;
  if (!(sum > 0)) {
    // Degenerate (collinear) triangle that the region tests missed by rounding: the
    // closest point is on one of its edges.
    const Vec3 cands[3] = {closest_point_on_segment(p, a, b), closest_point_on_segment(p, b, c),
                           closest_point_on_segment(p, c, a)};
    int best = 0;
    for (int k = 1; k < 3; ++k)
      if ((cands[k] - p).squaredNorm() < (cands[best] - p).squaredNorm()) best = k;
    return cands[best];
  }
  return a + (vb / sum) * ab + (vc / sum) * ac;
}

}  // namespace bodyskel
