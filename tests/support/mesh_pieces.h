// Closed boxes and open grids as separate mesh pieces, for the tests of the stages that
// sort out pieces and planes (specks, ground plane). A header only: tests/support builds
// no test executable of its own.
#pragma once

#include "core/mesh.h"

#include <cstdint>

namespace bodyskel::test {

// A closed box: 8 vertices, 12 triangles wound outward.
inline void add_box(Mesh& m, const Vec3& lo, const Vec3& hi) {
  const uint32_t b = m.vertex_count();
  for (int i = 0; i < 8; ++i)
    m.positions.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.push_back({b + f[0], b + f[1], b + f[2]});
    m.triangles.push_back({b + f[0], b + f[2], b + f[3]});
  }
}

// An open sheet: n x n quads over [0, 1]^2 mapped by at(u, v), vertex (i, j) at
// first + i * (n + 1) + j, wound so that the front faces d at / du x d at / dv (the other
// way with `flip`). Returns its first vertex.
template <typename At>
uint32_t add_grid(Mesh& m, int n, At at, bool flip = false) {
  const uint32_t first = m.vertex_count(), row = static_cast<uint32_t>(n + 1);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) m.positions.push_back(at(static_cast<float>(i) / n, static_cast<float>(j) / n));
  for (uint32_t i = 0; i < static_cast<uint32_t>(n); ++i)
    for (uint32_t j = 0; j < static_cast<uint32_t>(n); ++j) {
      const uint32_t p = first + i * row + j;
      if (flip) {
        m.triangles.push_back({p, p + 1, p + row});
        m.triangles.push_back({p + 1, p + row + 1, p + row});
      } else {
        m.triangles.push_back({p, p + row, p + 1});
        m.triangles.push_back({p + 1, p + row, p + row + 1});
      }
    }
  return first;
}

}  // namespace bodyskel::test
