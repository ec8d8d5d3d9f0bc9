// Procedural meshes and graphs for the sssp / polyline tests.
#pragma once

#include "algo/sssp.h"
#include "core/mesh.h"

#include <cmath>
#include <random>

namespace bodyskel::test {

// nx * ny points on a unit grid, each jittered by up to +-jitter in x and y (and a little
// in z), cells split along a random diagonal: a random planar-ish triangulation with
// counter-clockwise faces.
inline Mesh jittered_grid(uint32_t nx, uint32_t ny, uint32_t seed, float jitter = 0.3f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> off(-jitter, jitter);
  Mesh m;
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i) m.positions.emplace_back(i + off(rng), j + off(rng), 0.2f * off(rng));
  std::bernoulli_distribution flip(0.5);
  for (uint32_t j = 0; j + 1 < ny; ++j)
    for (uint32_t i = 0; i + 1 < nx; ++i) {
      const uint32_t a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
      if (flip(rng)) {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({a, d, c});
      } else {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({b, d, c});
      }
    }
  return m;
}

// UV sphere of radius r with `rings` latitude bands and `sectors` longitudes, poles
// included, outward-facing counter-clockwise triangles: closed and manifold.
inline Mesh uv_sphere(uint32_t rings, uint32_t sectors, float r = 1.0f) {
  Mesh m;
  const float pi = 3.14159265358979f;
  m.positions.emplace_back(0.0f, 0.0f, -r);  // south pole
  for (uint32_t i = 1; i < rings; ++i) {
    const float theta = pi * static_cast<float>(i) / static_cast<float>(rings);
    for (uint32_t j = 0; j < sectors; ++j) {
      const float phi = 2.0f * pi * static_cast<float>(j) / static_cast<float>(sectors);
      m.positions.emplace_back(r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi),
                               -r * std::cos(theta));
    }
  }
  m.positions.emplace_back(0.0f, 0.0f, r);  // north pole
  const uint32_t north = m.vertex_count() - 1;
  auto ring = [&](uint32_t i, uint32_t j) { return 1 + (i - 1) * sectors + j % sectors; };
  for (uint32_t j = 0; j < sectors; ++j) m.triangles.push_back({0, ring(1, j + 1), ring(1, j)});
  for (uint32_t i = 1; i + 1 < rings; ++i)
    for (uint32_t j = 0; j < sectors; ++j) {
      m.triangles.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)});
    }
  for (uint32_t j = 0; j < sectors; ++j) m.triangles.push_back({north, ring(rings - 1, j), ring(rings - 1, j + 1)});
  return m;
}

// CSR graph from an undirected edge list (duplicates kept as given).
struct WEdge {
  uint32_t a, b;
  float w;
};
inline EdgeGraph graph_from_edges(uint32_t n, const std::vector<WEdge>& edges) {
  EdgeGraph g;
  g.offsets.assign(n + 1, 0);
  for (const WEdge& e : edges) {
    ++g.offsets[e.a + 1];
    ++g.offsets[e.b + 1];
  }
  for (uint32_t v = 0; v < n; ++v) g.offsets[v + 1] += g.offsets[v];
  g.targets.resize(g.offsets[n]);
  g.weights.resize(g.offsets[n]);
  std::vector<uint32_t> fill(g.offsets.begin(), g.offsets.end() - 1);
  for (const WEdge& e : edges) {
    g.targets[fill[e.a]] = e.b;
    g.weights[fill[e.a]++] = e.w;
    g.targets[fill[e.b]] = e.a;
    g.weights[fill[e.b]++] = e.w;
  }
  return g;
}

}  // namespace bodyskel::test

namespace bodyskel::test {

// Torus around +z (ring radius R, tube radius r), outward counter-clockwise faces.
inline Mesh torus(uint32_t nu, uint32_t nv, float R, float r) {
  const float pi = 3.14159265358979f;
  Mesh m;
  for (uint32_t i = 0; i < nu; ++i)
    for (uint32_t j = 0; j < nv; ++j) {
      const float u = 2 * pi * static_cast<float>(i) / static_cast<float>(nu);
      const float v = 2 * pi * static_cast<float>(j) / static_cast<float>(nv);
      m.positions.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                               r * std::sin(v));
    }
  auto id = [&](uint32_t i, uint32_t j) { return (i % nu) * nv + j % nv; };
  for (uint32_t i = 0; i < nu; ++i)
    for (uint32_t j = 0; j < nv; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// Moebius strip (nu cells around, nv vertices across): non-orientable, so triangles
// across the seam have opposite windings.
inline Mesh moebius(uint32_t nu, uint32_t nv, float R = 2.0f, float w = 0.5f) {
  const float pi = 3.14159265358979f;
  Mesh m;
  for (uint32_t i = 0; i < nu; ++i)
    for (uint32_t j = 0; j < nv; ++j) {
      const float u = 2 * pi * static_cast<float>(i) / static_cast<float>(nu);
      const float v = w * (2.0f * static_cast<float>(j) / static_cast<float>(nv - 1) - 1.0f);
      m.positions.emplace_back((R + v * std::cos(u / 2)) * std::cos(u), (R + v * std::cos(u / 2)) * std::sin(u),
                               v * std::sin(u / 2));
    }
  // Column nu is column 0 turned over: v -> -v.
  auto id = [&](uint32_t i, uint32_t j) { return i < nu ? i * nv + j : (nv - 1 - j); };
  for (uint32_t i = 0; i < nu; ++i)
    for (uint32_t j = 0; j + 1 < nv; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

}  // namespace bodyskel::test
