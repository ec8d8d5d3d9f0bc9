// A scan that lost its feet at the floor, made from any mesh. A header only:
// tests/support builds no test executable of its own.
#pragma once

#include "core/mesh.h"
#include "io/mesh_cleanup.h"

#include <algorithm>
#include <limits>

namespace bodyskel::test {

// `mesh` without every triangle that has a vertex below `fraction` of its extent along
// `up`, welded and cleaned (the vertices left on no triangle gone) as the loader leaves
// a scan that lost its soles.
inline Mesh cut_soles(const Mesh& mesh, const Vec3& up, float fraction) {
  float floor = std::numeric_limits<float>::infinity(), top = -floor;
  for (const Vec3& p : mesh.positions) floor = std::min(floor, p.dot(up)), top = std::max(top, p.dot(up));
  const float cut = floor + fraction * (top - floor);
  Mesh footless = mesh;
  std::erase_if(footless.triangles, [&](const Tri& t) {
    return std::any_of(t.begin(), t.end(), [&](uint32_t v) { return footless.positions[v].dot(up) < cut; });
  });
  weld_and_clean(footless, LoadOptions{});
  return footless;
}

}  // namespace bodyskel::test
