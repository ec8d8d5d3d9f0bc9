#include "algo/specks.h"

#include "algo/mesh_bvh.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <optional>

namespace bodyskel {

namespace {

// A piece's shape by the spread of its vertices (SpeckOptions::rod_ratio, flat_ratio).
enum class Shape : uint8_t { Solid, Sheet, Rod };

std::vector<Shape> piece_shapes(const Mesh& mesh, const Components& comps, const SpeckOptions& opt) {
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
  std::vector<Shape> shape(comps.count, Shape::Solid);
  for (uint32_t c = 0; c < comps.count; ++c) {
    if (count[c] < 3) continue;  // a point or an edge: a speck by size if anything
    const Eigen::Vector3d mean = sum[c] / count[c];
    const Eigen::Matrix3d cov = outer[c] / count[c] - mean * mean.transpose();
    const Eigen::Vector3d spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov, Eigen::EigenvaluesOnly)
                                       .eigenvalues()
                                       .cwiseMax(0.0)
                                       .cwiseSqrt();  // ascending
    if (!(spread[2] > 0)) continue;
    // A rod first: a pole thin enough is flat across as well.
    if (spread[1] < static_cast<double>(opt.rod_ratio) * spread[2])
      shape[c] = Shape::Rod;
    else if (spread[0] < static_cast<double>(opt.flat_ratio) * spread[2])
      shape[c] = Shape::Sheet;
  }
  return shape;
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

// Kept pieces apart from the largest's group that are of a body's size, by the touch test
// of SpeckOptions::separate_gap; 0 at once where no piece but the largest is that large.
uint32_t separate_bodies(const Mesh& mesh, const Components& comps, const std::vector<Aabb>& box,
                         const std::vector<uint8_t>& keep, uint32_t largest, const SpeckOptions& opt) {
  const float body_size = opt.separate_body_size * box[largest].diagonal();
  std::vector<uint32_t> pieces;  // kept, in component order
  bool candidate = false;
  for (uint32_t c = 0; c < comps.count; ++c)
    if (keep[c]) {
      pieces.push_back(c);
      candidate = candidate || (c != largest && box[c].diagonal() >= body_size);
    }
  if (!candidate) return 0;
  // Each piece as a mesh of its own, with its BVH.
  std::vector<uint32_t> slot(comps.count, UINT32_MAX), local(mesh.vertex_count());
  std::vector<Mesh> part(pieces.size());
  for (size_t i = 0; i < pieces.size(); ++i) slot[pieces[i]] = static_cast<uint32_t>(i);
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v)
    if (const uint32_t i = slot[comps.vertex_component[v]]; i != UINT32_MAX) {
      local[v] = part[i].vertex_count();
      part[i].positions.push_back(mesh.positions[v]);
    }
  for (const Tri& t : mesh.triangles)
    if (const uint32_t i = slot[comps.vertex_component[t[0]]]; i != UINT32_MAX)
      part[i].triangles.push_back({local[t[0]], local[t[1]], local[t[2]]});
  // Each piece's BVH when first asked for.
  std::vector<std::optional<TriangleBvh>> bvh(pieces.size());
  const auto tree = [&](size_t i) -> const TriangleBvh& {
    if (!bvh[i]) bvh[i].emplace(part[i]);
    return *bvh[i];
  };
  const float gap = opt.separate_gap * box[largest].diagonal();
  const auto grown = [&](size_t i) {
    return Aabb{box[pieces[i]].lo - Vec3::Constant(gap), box[pieces[i]].hi + Vec3::Constant(gap)};
  };
  // Only the vertices within `gap` of the other piece's box can touch it.
  const auto reaches = [&](size_t from, size_t to) {
    const Aabb near = grown(to);
    return std::any_of(part[from].positions.begin(), part[from].positions.end(), [&](const Vec3& p) {
      return near.contains(p) && tree(to).nearest(p).distance <= gap;
    });
  };
  // Union-find over the pieces that touch.
  std::vector<uint32_t> group(pieces.size());
  for (size_t i = 0; i < group.size(); ++i) group[i] = static_cast<uint32_t>(i);
  const auto root = [&](uint32_t i) {
    while (group[i] != i) i = group[i] = group[group[i]];
    return i;
  };
  for (size_t i = 0; i < pieces.size(); ++i) {
    const Aabb reach = grown(i);
    for (size_t j = i + 1; j < pieces.size(); ++j)
      if (root(static_cast<uint32_t>(i)) != root(static_cast<uint32_t>(j)) && reach.overlaps(box[pieces[j]])) {
        // The smaller piece's tree first: the larger's may then never be built.
        const bool i_smaller = part[i].triangle_count() < part[j].triangle_count();
        const size_t small = i_smaller ? i : j, large = i_smaller ? j : i;
        if (reaches(large, small) || reaches(small, large))
          group[root(static_cast<uint32_t>(j))] = root(static_cast<uint32_t>(i));
      }
  }
  std::vector<uint8_t> counted(pieces.size(), 0);
  const uint32_t body = root(slot[largest]);
  uint32_t separate = 0;
  for (size_t i = 0; i < pieces.size(); ++i) {
    const uint32_t g = root(static_cast<uint32_t>(i));
    if (g != body && !counted[g] && box[pieces[i]].diagonal() >= body_size) counted[g] = 1, ++separate;
  }
  return separate;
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
  std::vector<Shape> shape = piece_shapes(mesh, comps, opt);
  if (std::none_of(shape.begin(), shape.end(), [](Shape s) { return s == Shape::Solid; }))
    std::fill(shape.begin(), shape.end(), Shape::Solid);
  std::vector<uint8_t> sheet(comps.count), rod(comps.count);
  for (uint32_t c = 0; c < comps.count; ++c) sheet[c] = shape[c] == Shape::Sheet, rod[c] = shape[c] == Shape::Rod;
  // Pieces wholly on or beneath the ground plane (a platform's box) go with it.
  std::vector<uint8_t> beneath(comps.count, ground ? 1 : 0);
  if (ground)
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v)
      if (!ground->beneath_or_on(mesh.positions[v])) beneath[comps.vertex_component[v]] = 0;
  auto excluded = [&](uint32_t c) { return sheet[c] || rod[c] || beneath[c]; };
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
  // Dropped for being flat (counted as sheets), slender (rods) or beneath the ground only
  // where their size would keep them.
  std::vector<uint8_t> keep(comps.count);
  for (uint32_t c = 0; c < comps.count; ++c) {
    const bool large = box[c].diagonal() >= opt.relative_size * body.diagonal();
    keep[c] = large && !excluded(c);
    beneath[c] = large && beneath[c];
    sheet[c] = large && sheet[c] && !beneath[c];
    rod[c] = large && rod[c] && !beneath[c];
  }
  out.separate_bodies = separate_bodies(mesh, comps, box, keep, largest, opt);
  out.dropped_pieces = static_cast<uint32_t>(std::count(keep.begin(), keep.end(), 0));
  if (!out.dropped_any()) return out;
  out.dropped_sheets = static_cast<uint32_t>(std::count(sheet.begin(), sheet.end(), 1));
  out.dropped_rods = static_cast<uint32_t>(std::count(rod.begin(), rod.end(), 1));
  out.dropped_beneath = static_cast<uint32_t>(std::count(beneath.begin(), beneath.end(), 1));
  out.mesh.meta = mesh.meta;
  std::vector<uint32_t> index(mesh.vertex_count(), UINT32_MAX);
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v) {
    const uint32_t c = comps.vertex_component[v];
    if (!keep[c]) {
      ++out.dropped_vertices;
      out.dropped_sheet_vertices += sheet[c];
      out.dropped_rod_vertices += rod[c];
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
