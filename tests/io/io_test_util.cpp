#include "io_test_util.h"

#include <cmath>
#include <limits>

namespace bodyskel::test {

Mesh uv_sphere(uint32_t rings, uint32_t segments, float radius) {
  Mesh m;
  m.positions.push_back(Vec3(0, 0, radius));
  for (uint32_t r = 1; r < rings; ++r) {
    const double th = M_PI * r / rings;
    for (uint32_t s = 0; s < segments; ++s) {
      const double ph = 2 * M_PI * s / segments;
      m.positions.push_back(Vec3(float(radius * std::sin(th) * std::cos(ph)), float(radius * std::sin(th) * std::sin(ph)),
                                 float(radius * std::cos(th))));
    }
  }
  m.positions.push_back(Vec3(0, 0, -radius));
  const uint32_t south = m.vertex_count() - 1;
  auto ring = [&](uint32_t r, uint32_t s) { return 1 + (r - 1) * segments + s % segments; };
  for (uint32_t s = 0; s < segments; ++s) m.triangles.push_back({0, ring(1, s), ring(1, s + 1)});
  for (uint32_t r = 1; r + 1 < rings; ++r)
    for (uint32_t s = 0; s < segments; ++s) {
      m.triangles.push_back({ring(r, s), ring(r + 1, s), ring(r + 1, s + 1)});
      m.triangles.push_back({ring(r, s), ring(r + 1, s + 1), ring(r, s + 1)});
    }
  for (uint32_t s = 0; s < segments; ++s) m.triangles.push_back({south, ring(rings - 1, s + 1), ring(rings - 1, s)});
  return m;
}

double max_nearest_distance(const Mesh& a, const Mesh& b) {
  double worst = 0.0;
  for (const Vec3& p : a.positions) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& q : b.positions) best = std::min(best, double((p - q).squaredNorm()));
    worst = std::max(worst, std::sqrt(best));
  }
  return worst;
}

}  // namespace bodyskel::test
