#include "mesh_checks.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>
#include <vector>

namespace bodyskel::test {

TopologyReport topology(const Mesh& mesh) {
  TopologyReport r;
  // Directed edges, sorted by undirected key: each key must appear once per direction.
  std::vector<std::pair<uint64_t, int>> directed;
  directed.reserve(mesh.triangles.size() * 3);
  std::vector<uint8_t> used(mesh.vertex_count(), 0);
  for (const Tri& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) ++r.degenerate_triangles;
    for (int k = 0; k < 3; ++k) {
      uint32_t a = t[k], b = t[(k + 1) % 3];
      directed.push_back({edge_key(a, b), a < b ? 1 : 0});
      used[a] = 1;
    }
  }
  std::sort(directed.begin(), directed.end());
  for (size_t i = 0; i < directed.size();) {
    size_t j = i;
    int forward = 0;
    while (j < directed.size() && directed[j].first == directed[i].first) forward += directed[j++].second;
    size_t n = j - i;
    ++r.edges;
    if (n == 1) ++r.boundary_edges;
    else if (n > 2) ++r.nonmanifold_edges;
    else if (forward != 1) ++r.misoriented_edges;
    i = j;
  }
  // Vertex fans: the opposite edges (b -> c) of a vertex's triangles must form one cycle.
  Csr vt = vertex_triangles(mesh);
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v) {
    auto tris = vt.row(v);
    if (tris.empty()) continue;
    std::unordered_map<uint32_t, uint32_t> next;
    bool bad = false;
    for (uint32_t t : tris) {
      const Tri& f = mesh.triangles[t];
      int k = f[0] == v ? 0 : f[1] == v ? 1 : 2;
      if (!next.emplace(f[(k + 1) % 3], f[(k + 2) % 3]).second) bad = true;
    }
    if (!bad) {
      uint32_t start = next.begin()->first, cur = start;
      size_t steps = 0;
      do {
        auto it = next.find(cur);
        if (it == next.end()) { bad = true; break; }
        cur = it->second;
        ++steps;
      } while (cur != start && steps <= tris.size());
      if (steps != tris.size()) bad = true;
    }
    r.nonmanifold_vertices += bad;
  }
  uint64_t nv = 0;
  for (uint8_t u : used) nv += u;
  r.euler = int64_t(nv) - int64_t(r.edges) + int64_t(mesh.triangles.size());
  Components c = connected_components(mesh);
  uint32_t isolated = 0;
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v) isolated += !used[v];
  r.components = c.count - isolated;
  for (const Tri& t : mesh.triangles) {
    Vec3d a = mesh.positions[t[0]].cast<double>(), b = mesh.positions[t[1]].cast<double>(),
          d = mesh.positions[t[2]].cast<double>();
    r.signed_volume += a.dot(b.cross(d)) / 6.0;
  }
  return r;
}

double winding_number(const Mesh& mesh, const Vec3& p) {
  // Sum of signed solid angles (Van Oosterom and Strackee).
  double total = 0.0;
  const Vec3d q = p.cast<double>();
  for (const Tri& t : mesh.triangles) {
    Vec3d a = mesh.positions[t[0]].cast<double>() - q, b = mesh.positions[t[1]].cast<double>() - q,
          c = mesh.positions[t[2]].cast<double>() - q;
    double la = a.norm(), lb = b.norm(), lc = c.norm();
    double num = a.dot(b.cross(c));
    double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(num, den);
  }
  return total / (4.0 * std::numbers::pi);
}

uint32_t slice_loops(const Mesh& mesh, const Vec3& up, float height) {
  std::unordered_map<uint64_t, uint32_t> edge_owner;  // crossing edge -> first triangle seen
  std::vector<uint32_t> parent(mesh.triangles.size());
  for (uint32_t t = 0; t < parent.size(); ++t) parent[t] = t;
  auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<uint8_t> cut(mesh.triangles.size(), 0);
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const Tri& f = mesh.triangles[t];
    float s[3];
    for (int k = 0; k < 3; ++k) s[k] = mesh.positions[f[k]].dot(up);
    if (!(std::min({s[0], s[1], s[2]}) < height && height <= std::max({s[0], s[1], s[2]}))) continue;
    cut[t] = 1;
    for (int k = 0; k < 3; ++k) {
      float a = s[k], b = s[(k + 1) % 3];
      if ((a >= height) == (b >= height)) continue;
      auto [it, fresh] = edge_owner.emplace(edge_key(f[k], f[(k + 1) % 3]), t);
      if (!fresh) parent[find(t)] = find(it->second);
    }
  }
  uint32_t loops = 0;
  for (uint32_t t = 0; t < parent.size(); ++t) loops += cut[t] && find(t) == t;
  return loops;
}

}  // namespace bodyskel::test
