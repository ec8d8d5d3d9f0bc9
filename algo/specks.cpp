#include "algo/specks.h"

#include <algorithm>

namespace bodyskel {

BodyPieces drop_specks(const Mesh& mesh, float relative_size) {
  const Components comps = connected_components(mesh);
  std::vector<Aabb> box(comps.count);
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v) box[comps.vertex_component[v]].extend(mesh.positions[v]);
  BodyPieces out;
  if (comps.count == 0) return out;
  uint32_t largest = 0;
  for (uint32_t c = 1; c < comps.count; ++c)
    if (box[c].diagonal() > box[largest].diagonal()) largest = c;
  const float piece_size = relative_size * box[largest].diagonal();
  Aabb body = box[largest];
  std::vector<uint8_t> in_body(comps.count, 0);
  in_body[largest] = 1;
  for (bool grew = true; grew;) {
    grew = false;
    for (uint32_t c = 0; c < comps.count; ++c)
      if (!in_body[c] && box[c].diagonal() >= piece_size && body.overlaps(box[c])) {
        body.extend(box[c].lo), body.extend(box[c].hi);
        in_body[c] = grew = true;
      }
  }
  std::vector<uint8_t> keep(comps.count);
  for (uint32_t c = 0; c < comps.count; ++c) keep[c] = box[c].diagonal() >= relative_size * body.diagonal();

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
