#include "export/vertex_clustering.h"

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace bodyskel {

namespace {

// Cells per axis must fit 18 bits so that (ix, iy, iz, label) packs into 62 bits.
constexpr uint32_t kAxisCells = (1u << 18) - 1;

double surface_area(const Mesh& mesh) {
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, mesh.triangles.size()), 0.0,
      [&](const tbb::blocked_range<size_t>& r, double acc) {
        for (size_t t = r.begin(); t != r.end(); ++t) acc += mesh.triangle_area(static_cast<uint32_t>(t));
        return acc;
      },
      std::plus<>());
}

// (cell key, vertex), sorted by key: vertices of one cluster are contiguous.
std::vector<std::pair<uint64_t, uint32_t>> sorted_cell_keys(const Mesh& mesh,
                                                            std::span<const uint8_t> labels,
                                                            const Vec3& origin, float cell) {
  std::vector<std::pair<uint64_t, uint32_t>> keys(mesh.vertex_count());
  const float inv = 1.0f / cell;
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, mesh.vertex_count()), [&](const auto& r) {
    for (uint32_t v = r.begin(); v != r.end(); ++v) {
      const Vec3 c = (mesh.positions[v] - origin) * inv;
      uint64_t key = labels.empty() ? 0 : labels[v];
      for (int k = 0; k < 3; ++k)
        key = (key << 18) | std::min<uint32_t>(kAxisCells, static_cast<uint32_t>(std::max(0.0f, c[k])));
      keys[v] = {key, v};
    }
  });
  tbb::parallel_sort(keys.begin(), keys.end());
  return keys;
}

size_t distinct_keys(const std::vector<std::pair<uint64_t, uint32_t>>& keys) {
  size_t count = 0;
  for (size_t i = 0; i < keys.size(); ++i) count += (i == 0 || keys[i].first != keys[i - 1].first);
  return count;
}

}  // namespace

ClusteredMesh cluster_vertices(const Mesh& mesh, std::span<const uint8_t> labels,
                               uint32_t target_vertices) {
  ClusteredMesh out;
  const uint32_t n = mesh.vertex_count();
  out.cluster_of.resize(n);
  if (n == 0) return out;
  const Aabb box = bounds(mesh);
  const float max_extent = std::max(box.extent().maxCoeff(), 1e-30f);
  const double target = std::max<uint32_t>(target_vertices, 1);

  // A surface of area A crosses about 1.5 A / h^2 cubes of edge h (the mean of
  // |nx| + |ny| + |nz| over directions), so start there and correct by the count found.
  const double area = surface_area(mesh);
  float cell = area > 0.0 ? static_cast<float>(std::sqrt(1.5 * area / target))
                          : max_extent / static_cast<float>(std::cbrt(target));
  std::vector<std::pair<uint64_t, uint32_t>> keys;
  for (int attempt = 0;; ++attempt) {
    cell = std::max({cell, max_extent / static_cast<float>(kAxisCells), 1e-30f});
    keys = sorted_cell_keys(mesh, labels, box.lo, cell);
    const double count = static_cast<double>(distinct_keys(keys));
    if (count <= 1.5 * target || attempt == 3) break;
    cell *= static_cast<float>(std::sqrt(count / target));
  }
  out.cell_size = cell;

  // Cluster ids in key order; positions are means, accumulated in double.
  std::vector<Vec3d> sums;
  std::vector<uint32_t> counts;
  for (size_t i = 0; i < keys.size(); ++i) {
    if (i == 0 || keys[i].first != keys[i - 1].first) {
      sums.emplace_back(Vec3d::Zero());
      counts.push_back(0);
      out.label.push_back(labels.empty() ? 0 : labels[keys[i].second]);
    }
    const uint32_t c = static_cast<uint32_t>(sums.size() - 1);
    out.cluster_of[keys[i].second] = c;
    sums[c] += mesh.positions[keys[i].second].cast<double>();
    ++counts[c];
  }
  out.mesh.positions.resize(sums.size());
  for (size_t c = 0; c < sums.size(); ++c)
    out.mesh.positions[c] = (sums[c] / counts[c]).cast<float>();

  // Substitute, drop collapsed triangles, rotate each so its smallest index comes first
  // (same winding) and drop duplicates.
  std::vector<Tri>& tris = out.mesh.triangles;
  tris.reserve(mesh.triangles.size() / 4);
  for (const Tri& f : mesh.triangles) {
    Tri t = {out.cluster_of[f[0]], out.cluster_of[f[1]], out.cluster_of[f[2]]};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    tris.push_back(t);
  }
  tbb::parallel_sort(tris.begin(), tris.end());
  tris.erase(std::unique(tris.begin(), tris.end()), tris.end());
  out.mesh.meta = mesh.meta;
  return out;
}

}  // namespace bodyskel
