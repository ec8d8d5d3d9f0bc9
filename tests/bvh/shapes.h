// Procedural test meshes for the BVH and inside-test suites (also used by
// bench/bench_bvh.cpp): closed shapes with shared vertices, so edges are really shared.
#pragma once

#include "core/mesh.h"

#include <cmath>
#include <map>
#include <numbers>

namespace bodyskel::shapes {

// Latitude-longitude sphere: pole fans, and rings on exact axis-aligned planes at the
// equator, both stress shared-edge and shared-vertex hits.
inline Mesh uv_sphere(const Vec3& centre, float radius, int stacks, int slices) {
  Mesh m;
  const double pi = std::numbers::pi;
  m.positions.push_back(centre + Vec3(0, 0, radius));
  for (int i = 1; i < stacks; ++i) {
    const double th = pi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double ph = 2 * pi * j / slices;
      m.positions.push_back(centre + radius * Vec3(float(std::sin(th) * std::cos(ph)),
                                                   float(std::sin(th) * std::sin(ph)),
                                                   float(std::cos(th))));
    }
  }
  m.positions.push_back(centre - Vec3(0, 0, radius));
  const uint32_t south = m.vertex_count() - 1;
  auto ring = [&](int i, int j) { return uint32_t(1 + (i - 1) * slices + (j % slices)); };
  for (int j = 0; j < slices; ++j) {
    m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
    m.triangles.push_back({south, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
  }
  for (int i = 1; i + 1 < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  return m;
}

// Torus around the z axis: tube radius r at distance R from the axis.
inline Mesh torus(float R, float r, int major, int minor) {
  Mesh m;
  const double pi = std::numbers::pi;
  for (int i = 0; i < major; ++i)
    for (int j = 0; j < minor; ++j) {
      const double u = 2 * pi * i / major, v = 2 * pi * j / minor;
      const double w = R + r * std::cos(v);
      m.positions.push_back(
          Vec3(float(w * std::cos(u)), float(w * std::sin(u)), float(r * std::sin(v))));
    }
  auto id = [&](int i, int j) { return uint32_t((i % major) * minor + (j % minor)); };
  for (int i = 0; i < major; ++i)
    for (int j = 0; j < minor; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// The surface of the cube [-h, h]^3 as an n x n grid of quads a face: every vertex on
// exact binary fractions, every edge axis-aligned or a face diagonal.
inline Mesh grid_cube(float h, int n) {
  Mesh m;
  std::map<std::array<int, 3>, uint32_t> index;
  auto vertex = [&](std::array<int, 3> g) {
    auto [it, fresh] = index.try_emplace(g, m.vertex_count());
    if (fresh)
      m.positions.push_back(
          Vec3(-h + 2 * h * g[0] / n, -h + 2 * h * g[1] / n, -h + 2 * h * g[2] / n));
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side <= n; side += n)
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          auto at = [&](int da, int db) {
            std::array<int, 3> g{};
            g[axis] = side;
            g[(axis + 1) % 3] = a + da;
            g[(axis + 2) % 3] = b + db;
            return vertex(g);
          };
          m.triangles.push_back({at(0, 0), at(1, 0), at(1, 1)});
          m.triangles.push_back({at(0, 0), at(1, 1), at(0, 1)});
        }
  return m;
}

// An open square sheet in the plane z = z0, [-h, h]^2, n x n quads.
inline Mesh sheet(float h, int n, float z0 = 0) {
  Mesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      m.positions.push_back(Vec3(-h + 2 * h * i / n, -h + 2 * h * j / n, z0));
  auto id = [&](int i, int j) { return uint32_t(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// Both meshes in one (b's indices shifted): separate components.
inline Mesh merged(const Mesh& a, const Mesh& b) {
  Mesh m = a;
  const uint32_t base = a.vertex_count();
  m.positions.insert(m.positions.end(), b.positions.begin(), b.positions.end());
  for (Tri t : b.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return m;
}

// The mesh without the triangles whose centroids satisfy drop (vertices kept).
template <typename Pred>
Mesh without(const Mesh& a, Pred drop) {
  Mesh m;
  m.positions = a.positions;
  for (Tri t : a.triangles) {
    const Vec3 c = (a.positions[t[0]] + a.positions[t[1]] + a.positions[t[2]]) / 3.0f;
    if (!drop(c)) m.triangles.push_back(t);
  }
  return m;
}

}  // namespace bodyskel::shapes
