#include "algo/specks.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace bodyskel {

namespace {

// Per piece: whether its vertices lie in a plane, within flat_ratio (SpeckOptions).
std::vector<uint8_t> flat_pieces(const Mesh& mesh, const Components& comps, float flat_ratio) {
  std::vector<Eigen::Vector3d> sum(comps.count, Eigen::Vector3d::Zero());
  std::vector<Eigen::Matrix3d> outer(comps.count, Eigen::Matrix3d::Zero());
  std::vector<double> count(comps.count, 0.0);
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v) {
    const uint32_t c = comps.vertex_component[v];
    const Eigen::Vector3d p = mesh.positions[v].cast<double>();
    sum[c] += p;
    outer[c] += p * p.transpose();
    count[c] += 1.0;
  }
  std::vector<uint8_t> flat(comps.count, 0);
  for (uint32_t c = 0; c < comps.count; ++c) {
    if (count[c] < 3) continue;  // a point or an edge: a speck by size if anything
    const Eigen::Vector3d mean = sum[c] / count[c];
    const Eigen::Matrix3d cov = outer[c] / count[c] - mean * mean.transpose();
    const Eigen::Vector3d spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov, Eigen::EigenvaluesOnly)
                                       .eigenvalues()
                                       .cwiseMax(0.0)
                                       .cwiseSqrt();  // ascending
    flat[c] = spread[2] > 0 && spread[0] < static_cast<double>(flat_ratio) * spread[2];
  }
  return flat;
}

// The mesh without the ground plane's triangles and the vertices only they used; for each
// vertex left, its index in the input.
struct Remains {
  Mesh mesh;
  std::vector<uint32_t> input_vertex;
};

Remains without_ground(const Mesh& mesh, const GroundPlane& ground) {
  Remains out;
  out.mesh.meta = mesh.meta;
  std::vector<uint32_t> index(mesh.vertex_count(), UINT32_MAX);
  for (uint32_t t = 0; t < mesh.triangle_count(); ++t) {
    if (ground.on_plane[t]) continue;
    Tri tri = mesh.triangles[t];
    for (uint32_t& v : tri) {
      if (index[v] == UINT32_MAX) {
        index[v] = static_cast<uint32_t>(out.input_vertex.size());
        out.input_vertex.push_back(v);
        out.mesh.positions.push_back(mesh.positions[v]);
      }
      v = index[v];
    }
    out.mesh.triangles.push_back(tri);
  }
  return out;
}

}  // namespace

BodyPieces drop_specks(const Mesh& input, const SpeckOptions& opt) {
  BodyPieces out;
  // Pieces are judged on what the ground leaves; `to_input` maps its vertices back.
  const std::optional<GroundPlane> ground = find_ground_plane(input, opt.ground);
  Remains remains;
  if (ground) {
    remains = without_ground(input, *ground);
    out.ground_triangles = ground->triangles;
    out.ground_vertices = input.vertex_count() - static_cast<uint32_t>(remains.input_vertex.size());
    out.ground_normal = ground->normal;
  }
  const Mesh& mesh = ground ? remains.mesh : input;
  auto to_input = [&](uint32_t v) { return ground ? remains.input_vertex[v] : v; };

  const Components comps = connected_components(mesh);
  if (comps.count == 0) return out;
  std::vector<Aabb> box(comps.count);
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v) box[comps.vertex_component[v]].extend(mesh.positions[v]);
  std::vector<uint8_t> sheet = flat_pieces(mesh, comps, opt.flat_ratio);
  if (std::all_of(sheet.begin(), sheet.end(), [](uint8_t s) { return s != 0; })) std::fill(sheet.begin(), sheet.end(), 0);
  // Pieces wholly on or beneath the ground plane (a platform's box) go with it.
  std::vector<uint8_t> beneath(comps.count, ground ? 1 : 0);
  if (ground)
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v)
      if (!ground->beneath_or_on(mesh.positions[v])) beneath[comps.vertex_component[v]] = 0;
  auto excluded = [&](uint32_t c) { return sheet[c] || beneath[c]; };
  uint32_t largest = UINT32_MAX;
  for (uint32_t c = 0; c < comps.count; ++c)
    if (!excluded(c) && (largest == UINT32_MAX || box[c].diagonal() > box[largest].diagonal())) largest = c;
  if (largest == UINT32_MAX) return out;  // nothing but sheets beneath a plane: no body to keep
  const float piece_size = opt.relative_size * box[largest].diagonal();
  Aabb body = box[largest];
  std::vector<uint8_t> in_body(comps.count, 0);
  in_body[largest] = 1;
  for (bool grew = true; grew;) {
    grew = false;
    for (uint32_t c = 0; c < comps.count; ++c)
      if (!in_body[c] && !excluded(c) && box[c].diagonal() >= piece_size && body.overlaps(box[c])) {
        body.extend(box[c].lo), body.extend(box[c].hi);
        in_body[c] = grew = true;
      }
  }
  // Dropped for being flat (counted as sheets) or beneath the ground only where their
  // size would keep them.
  std::vector<uint8_t> keep(comps.count);
  for (uint32_t c = 0; c < comps.count; ++c) {
    const bool large = box[c].diagonal() >= opt.relative_size * body.diagonal();
    keep[c] = large && !excluded(c);
    beneath[c] = large && beneath[c];
    sheet[c] = large && sheet[c] && !beneath[c];
  }
  out.dropped_pieces = static_cast<uint32_t>(std::count(keep.begin(), keep.end(), 0));
  if (!out.dropped_any()) return out;
  out.dropped_sheets = static_cast<uint32_t>(std::count(sheet.begin(), sheet.end(), 1));
  out.dropped_beneath = static_cast<uint32_t>(std::count(beneath.begin(), beneath.end(), 1));
  out.mesh.meta = mesh.meta;
  std::vector<uint32_t> index(mesh.vertex_count(), UINT32_MAX);
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v) {
    const uint32_t c = comps.vertex_component[v];
    if (!keep[c]) {
      ++out.dropped_vertices;
      out.dropped_sheet_vertices += sheet[c];
      out.dropped_beneath_vertices += beneath[c];
      continue;
    }
    index[v] = static_cast<uint32_t>(out.input_vertex.size());
    out.input_vertex.push_back(to_input(v));
    out.mesh.positions.push_back(mesh.positions[v]);
  }
  for (const Tri& t : mesh.triangles)
    if (index[t[0]] != UINT32_MAX) out.mesh.triangles.push_back({index[t[0]], index[t[1]], index[t[2]]});
  return out;
}

}  // namespace bodyskel
