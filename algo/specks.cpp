#include "algo/specks.h"

#include <algorithm>

namespace bodyskel {

BodyPieces drop_specks(const Mesh& mesh, float relative_size) {
  const Components comps = connected_components(mesh);
  std::vector<Aabb> box(comps.count);
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v) box[comps.vertex_component[v]].extend(mesh.positions[v]);
  float largest = 0;
  for (const Aabb& b : box) largest = std::max(largest, b.diagonal());
  std::vector<uint8_t> keep(comps.count);
  for (uint32_t c = 0; c < comps.count; ++c) keep[c] = box[c].diagonal() >= relative_size * largest;

  BodyPieces out;
  out.dropped_pieces = static_cast<uint32_t>(std::count(keep.begin(), keep.end(), 0));
  if (out.dropped_pieces == 0) return out;
  out.mesh.meta = mesh.meta;
  std::vector<uint32_t> index(mesh.vertex_count(), UINT32_MAX);
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v) {
    if (!keep[comps.vertex_component[v]]) {
      ++out.dropped_vertices;
      continue;
    }
    index[v] = static_cast<uint32_t>(out.input_vertex.size());
    out.input_vertex.push_back(v);
    out.mesh.positions.push_back(mesh.positions[v]);
  }
  for (const Tri& t : mesh.triangles)
    if (index[t[0]] != UINT32_MAX) out.mesh.triangles.push_back({index[t[0]], index[t[1]], index[t[2]]});
  return out;
}

}  // namespace bodyskel
