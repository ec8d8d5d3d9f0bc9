#include "core/mesh.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <numeric>

namespace bodyskel {

Vec3 SignedAxis::vector() const {
  Vec3 v = Vec3::Zero();
  v[static_cast<int>(axis)] = static_cast<float>(sign);
  return v;
}

std::string SignedAxis::name() const {
  return std::string(sign > 0 ? "+" : "-") + "xyz"[static_cast<int>(axis)];
}

std::optional<SignedAxis> SignedAxis::parse(std::string_view text) {
  int sign = 1;
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) {
    sign = text[0] == '-' ? -1 : 1;
    text.remove_prefix(1);
  }
  if (text.size() != 1) return std::nullopt;
  switch (text[0]) {
    case 'x': case 'X': return SignedAxis{Axis::X, sign};
    case 'y': case 'Y': return SignedAxis{Axis::Y, sign};
    case 'z': case 'Z': return SignedAxis{Axis::Z, sign};
    default: return std::nullopt;
  }
}

Aabb bounds(std::span<const Vec3> points) {
  Aabb box;
  for (const Vec3& p : points) box.extend(p);
  return box;
}

Aabb bounds(const Mesh& mesh) { return bounds(std::span<const Vec3>(mesh.positions)); }

namespace {

// Builds a CSR from (row, target) pairs produced per triangle; rows sorted, duplicates
// optionally removed. Counting sort keeps it linear.
template <int PerTri, typename Emit>
Csr build_csr(const Mesh& mesh, bool unique, Emit emit) {
  const uint32_t n = mesh.vertex_count();
  const size_t m = mesh.triangles.size();
  std::vector<uint32_t> counts(n + 1, 0);
  for (size_t t = 0; t < m; ++t) {
    std::array<std::pair<uint32_t, uint32_t>, PerTri> pairs;
    emit(t, pairs);
    for (auto& [r, _] : pairs) ++counts[r + 1];
  }
  std::partial_sum(counts.begin(), counts.end(), counts.begin());
  Csr csr;
  csr.targets.resize(counts[n]);
  std::vector<uint32_t> cursor(counts.begin(), counts.end() - 1);
  for (size_t t = 0; t < m; ++t) {
    std::array<std::pair<uint32_t, uint32_t>, PerTri> pairs;
    emit(t, pairs);
    for (auto& [r, c] : pairs) csr.targets[cursor[r]++] = c;
  }
  // Sort (and dedupe) each row in parallel, then compact.
  std::vector<uint32_t> kept(n, 0);
  tbb::parallel_for(uint32_t(0), n, [&](uint32_t v) {
    auto b = csr.targets.begin() + counts[v], e = csr.targets.begin() + counts[v + 1];
    std::sort(b, e);
    kept[v] = static_cast<uint32_t>((unique ? std::unique(b, e) : e) - b);
  });
  csr.offsets.assign(n + 1, 0);
  for (uint32_t v = 0; v < n; ++v) csr.offsets[v + 1] = csr.offsets[v] + kept[v];
  if (csr.offsets[n] != counts[n]) {
    std::vector<uint32_t> packed(csr.offsets[n]);
    tbb::parallel_for(uint32_t(0), n, [&](uint32_t v) {
      std::copy_n(csr.targets.begin() + counts[v], kept[v], packed.begin() + csr.offsets[v]);
    });
    csr.targets.swap(packed);
  }
  return csr;
}

}  // namespace

Csr vertex_adjacency(const Mesh& mesh) {
  return build_csr<6>(mesh, true, [&](size_t t, auto& pairs) {
    const Tri& f = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      pairs[2 * k] = {f[k], f[(k + 1) % 3]};
      pairs[2 * k + 1] = {f[(k + 1) % 3], f[k]};
    }
  });
}

Csr vertex_triangles(const Mesh& mesh) {
  return build_csr<3>(mesh, true, [&](size_t t, auto& pairs) {
    const Tri& f = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) pairs[k] = {f[k], static_cast<uint32_t>(t)};
  });
}

namespace {
uint32_t find_root(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}
}  // namespace

Components connected_components(const Mesh& mesh) {
  const uint32_t n = mesh.vertex_count();
  std::vector<uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  for (const Tri& f : mesh.triangles) {
    for (int k = 1; k < 3; ++k) {
      uint32_t a = find_root(parent, f[0]), b = find_root(parent, f[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  Components out;
  out.vertex_component.assign(n, 0);
  std::vector<uint32_t> id(n, UINT32_MAX);
  for (uint32_t v = 0; v < n; ++v) {
    uint32_t r = find_root(parent, v);
    if (id[r] == UINT32_MAX) id[r] = out.count++;
    out.vertex_component[v] = id[r];
  }
  return out;
}

}  // namespace bodyskel
