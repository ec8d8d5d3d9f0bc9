#include "io/mesh_stats.h"

#include "io/load_options.h"
#include "io/mesh_cleanup.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <charconv>

namespace bodyskel {

MeshStats mesh_stats(const Mesh& mesh) {
  MeshStats s;
  s.vertices = mesh.vertex_count();
  s.triangles = mesh.triangle_count();
  s.box = bounds(mesh);
  const size_t nt = mesh.triangles.size();

  // Components among the vertices triangles use.
  const Components comps = connected_components(mesh);
  std::vector<uint8_t> seen(comps.count, 0);
  for (const Tri& t : mesh.triangles)
    if (!seen[comps.vertex_component[t[0]]]) {
      seen[comps.vertex_component[t[0]]] = 1;
      ++s.components;
    }

  // Edge multiplicities: sorted keys, run lengths. A face with a repeated vertex is no
  // surface: none of its edges count.
  std::vector<uint64_t> edges(3 * nt);
  tbb::parallel_for(size_t(0), nt, [&](size_t t) {
    const Tri& f = mesh.triangles[t];
    const bool repeated = f[0] == f[1] || f[1] == f[2] || f[0] == f[2];
    for (int k = 0; k < 3; ++k) edges[3 * t + k] = repeated ? UINT64_MAX : edge_key(f[k], f[(k + 1) % 3]);
  });
  tbb::parallel_sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size() && edges[i] != UINT64_MAX;) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) ++s.boundary_edges;
    else if (j - i > 2) ++s.non_manifold_edges;
    i = j;
  }

  // Duplicates: sorted vertex triples.
  std::vector<Tri> sorted(mesh.triangles);
  tbb::parallel_for(size_t(0), nt, [&](size_t t) { std::sort(sorted[t].begin(), sorted[t].end()); });
  tbb::parallel_sort(sorted.begin(), sorted.end());
  for (size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i] == sorted[i - 1]) ++s.duplicate_faces;

  const double eps = zero_area_threshold(s.box, LoadOptions{}.weld_tolerance);
  s.degenerate_faces = tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, nt), uint32_t(0),
      [&](const tbb::blocked_range<size_t>& r, uint32_t n) {
        for (size_t t = r.begin(); t < r.end(); ++t) n += is_degenerate(mesh, mesh.triangles[t], eps) ? 1 : 0;
        return n;
      },
      [](uint32_t a, uint32_t b) { return a + b; });
  return s;
}

namespace {
// A float as the double with the float's shortest decimal spelling, so JSON shows
// 0.824623, not 0.8246229887008667.
double short_float(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  double d = 0.0;
  std::from_chars(buf, r.ptr, d);
  return d;
}

// A coordinate of the mesh's box in the file's frame (MeshMetadata::file_point).
double file_coordinate(double origin, float v) { return origin == 0.0 ? short_float(v) : origin + v; }

nlohmann::json file_corner(const MeshMetadata& meta, const Vec3& p) {
  return {file_coordinate(meta.origin.x(), p.x()), file_coordinate(meta.origin.y(), p.y()),
          file_coordinate(meta.origin.z(), p.z())};
}
}  // namespace

nlohmann::json to_json(const MeshStats& s, const MeshMetadata& meta) {
  nlohmann::json j;
  j["file"] = meta.source_path;
  j["format"] = meta.format;
  j["vertices"] = s.vertices;
  j["triangles"] = s.triangles;
  if (s.vertices > 0) {
    j["bounding_box"] = {{"min", file_corner(meta, s.box.lo)},
                         {"max", file_corner(meta, s.box.hi)},
                         {"diagonal", short_float(s.box.diagonal())}};
  } else {
    j["bounding_box"] = nullptr;
  }
  j["origin"] = meta.origin.isZero() ? nlohmann::json(nullptr)
                                     : nlohmann::json{meta.origin.x(), meta.origin.y(), meta.origin.z()};
  j["components"] = s.components;
  j["boundary_edges"] = s.boundary_edges;
  j["non_manifold_edges"] = s.non_manifold_edges;
  j["degenerate_faces"] = uint64_t(s.degenerate_faces) + meta.dropped_triangles;
  j["duplicate_faces"] = s.duplicate_faces;
  j["up_axis"] = meta.declared_up ? nlohmann::json(meta.declared_up->name()) : nlohmann::json(nullptr);
  if (meta.unit_meters || !meta.unit_name.empty()) {
    j["units"] = {{"name", meta.unit_name},
                  {"meters", meta.unit_meters ? nlohmann::json(*meta.unit_meters) : nlohmann::json(nullptr)}};
  } else {
    j["units"] = nullptr;
  }
  j["input"] = {{"vertices", meta.input_vertices},
                {"triangles", meta.input_triangles},
                {"welded_vertices", meta.welded_vertices},
                {"dropped_triangles", meta.dropped_triangles}};
  j["load_seconds"] = meta.load_seconds;
  return j;
}

}  // namespace bodyskel
