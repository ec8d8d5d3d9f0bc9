#include "algo/scan_noise.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

namespace bodyskel {

namespace {

// One vertex's weighted mean over itself and `neighbours` (a biweight: a Gaussian's shape
// without the exp, which was most of the pass's cost).
template <typename Neighbours>
Vec3 weighted_mean(const std::vector<Vec3>& pos, uint32_t v, const Neighbours& neighbours, float inv_radius2) {
  Vec3 sum = pos[v];
  float weight = 1;
  for (uint32_t u : neighbours) {
    if (u == v) continue;  // a degenerate triangle's edge
    const float x = 1.0f - (pos[u] - pos[v]).squaredNorm() * inv_radius2;
    if (!(x > 0)) continue;
    sum += (x * x) * pos[u];
    weight += x * x;
  }
  return sum / weight;
}

// The median length of one edge per triangle, over at most kEdgeSamples evenly spread.
constexpr size_t kEdgeSamples = 100000;

float median_edge(const Mesh& mesh) {
  const size_t n = mesh.triangle_count(), step = std::max<size_t>(1, n / kEdgeSamples);
  std::vector<float> lengths;
  for (size_t t = 0; t < n; t += step)
    lengths.push_back((mesh.positions[mesh.triangles[t][1]] - mesh.positions[mesh.triangles[t][0]]).norm());
  if (lengths.empty()) return 0;
  std::nth_element(lengths.begin(), lengths.begin() + static_cast<long>(lengths.size() / 2), lengths.end());
  return lengths[lengths.size() / 2];
}

// The edge a body's surface (~0.59 stature^2: Du Bois' 1.8 m^2 at 1.75 m) would have as
// that many equilateral triangles: the mesh's spacing from its count alone, which noise
// does not lengthen.
float count_edge(const Mesh& mesh, float stature) {
  return stature * std::sqrt(4.0f * 0.59f / (std::sqrt(3.0f) * static_cast<float>(mesh.triangle_count())));
}

// 1 / (radius in the mesh's units)^2 when the mesh is to be smoothed, else 0.
float smoothing_scale(const Mesh& mesh, float stature, const ScanNoiseOptions& opt) {
  if (opt.passes == 0 || !(opt.radius > 0) || !(stature > 0) || mesh.triangle_count() == 0) return 0;
  const float measured = median_edge(mesh), expected = count_edge(mesh, stature);
  if (!(std::min(measured, expected) < opt.max_median_edge * stature)) return 0;
  // Noise along the normals lengthens an edge to sqrt(e^2 + 2 sigma^2).
  const float noise = std::sqrt(std::max(0.0f, (measured * measured - expected * expected) / 2));
  const float radius = std::max(opt.radius * stature, opt.noise_radius * noise);
  return 1.0f / (radius * radius);
}

}  // namespace

bool smooth_scan_noise(Mesh& mesh, const Csr& adjacency, float stature, const ScanNoiseOptions& opt) {
  const float inv = smoothing_scale(mesh, stature, opt);
  if (!(inv > 0)) return false;
  std::vector<Vec3> next(mesh.positions.size());
  for (uint32_t pass = 0; pass < opt.passes; ++pass) {
    tbb::parallel_for(uint32_t(0), mesh.vertex_count(),
                      [&](uint32_t v) { next[v] = weighted_mean(mesh.positions, v, adjacency.row(v), inv); });
    mesh.positions.swap(next);
  }
  return true;
}

bool smooth_scan_noise_reference(Mesh& mesh, float stature, const ScanNoiseOptions& opt) {
  const float inv = smoothing_scale(mesh, stature, opt);
  if (!(inv > 0)) return false;
  std::vector<std::set<uint32_t>> neighbours(mesh.vertex_count());
  for (const Tri& t : mesh.triangles)
    for (uint32_t a : t)
      for (uint32_t b : t)
        if (a != b) neighbours[a].insert(b);
  for (uint32_t pass = 0; pass < opt.passes; ++pass) {
    std::vector<Vec3> next(mesh.positions.size());
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v) next[v] = weighted_mean(mesh.positions, v, neighbours[v], inv);
    mesh.positions = std::move(next);
  }
  return true;
}

}  // namespace bodyskel
