// Procedural meshes for the level-set tests and benchmarks: closed, outward-oriented
// (counter-clockwise seen from outside), so slicing them has known loop orientations.
#pragma once

#include "core/mesh.h"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <random>

namespace bodyskel::test_meshes {

// UV sphere: `rings` latitude bands (>= 2), `segments` longitudes (>= 3);
// 2 * segments * (rings - 1) triangles.
inline Mesh uv_sphere(uint32_t rings, uint32_t segments, float radius = 1.0f,
                      Vec3 center = Vec3::Zero()) {
  Mesh m;
  const double pi = 3.14159265358979323846;
  m.positions.push_back(center + Vec3(0, 0, radius));
  for (uint32_t i = 1; i < rings; ++i) {
    const double theta = pi * i / rings;
    for (uint32_t j = 0; j < segments; ++j) {
      const double phi = 2 * pi * j / segments;
      m.positions.push_back(center + radius * Vec3(float(std::sin(theta) * std::cos(phi)),
                                                   float(std::sin(theta) * std::sin(phi)),
                                                   float(std::cos(theta))));
    }
  }
  m.positions.push_back(center + Vec3(0, 0, -radius));
  const uint32_t south = m.vertex_count() - 1;
  auto at = [&](uint32_t i, uint32_t j) { return 1 + (i - 1) * segments + j % segments; };
  for (uint32_t j = 0; j < segments; ++j) m.triangles.push_back({0, at(1, j), at(1, j + 1)});
  for (uint32_t i = 1; i + 1 < rings; ++i)
    for (uint32_t j = 0; j < segments; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
      m.triangles.push_back({at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)});
    }
  for (uint32_t j = 0; j < segments; ++j)
    m.triangles.push_back({at(rings - 1, j), south, at(rings - 1, j + 1)});
  return m;
}

// Closed cylinder around +z from z = 0 to z = height, rings at exactly z = height * i /
// bands, capped by fans around a centre vertex.
inline Mesh closed_cylinder(uint32_t bands, uint32_t segments, float radius, float height) {
  Mesh m;
  const double pi = 3.14159265358979323846;
  for (uint32_t i = 0; i <= bands; ++i)
    for (uint32_t j = 0; j < segments; ++j) {
      const double phi = 2 * pi * j / segments;
      m.positions.push_back(Vec3(float(radius * std::cos(phi)), float(radius * std::sin(phi)),
                                 height * float(i) / float(bands)));
    }
  auto at = [&](uint32_t i, uint32_t j) { return i * segments + j % segments; };
  for (uint32_t i = 0; i < bands; ++i)
    for (uint32_t j = 0; j < segments; ++j) {
      m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j)});
      m.triangles.push_back({at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)});
    }
  const uint32_t bottom = m.vertex_count(), top = bottom + 1;
  m.positions.push_back(Vec3(0, 0, 0));
  m.positions.push_back(Vec3(0, 0, height));
  for (uint32_t j = 0; j < segments; ++j) {
    m.triangles.push_back({bottom, at(0, j + 1), at(0, j)});
    m.triangles.push_back({top, at(bands, j), at(bands, j + 1)});
  }
  return m;
}

// Torus around +z: tube radius r around a circle of radius R.
inline Mesh torus(uint32_t around, uint32_t tube, float R, float r) {
  Mesh m;
  const double pi = 3.14159265358979323846;
  for (uint32_t i = 0; i < around; ++i)
    for (uint32_t j = 0; j < tube; ++j) {
      const double u = 2 * pi * i / around, v = 2 * pi * j / tube;
      m.positions.push_back(Vec3(float((R + r * std::cos(v)) * std::cos(u)),
                                 float((R + r * std::cos(v)) * std::sin(u)),
                                 float(r * std::sin(v))));
    }
  auto at = [&](uint32_t i, uint32_t j) { return (i % around) * tube + j % tube; };
  // du x dv points outward, so (i,j) -> (i+1,j) -> (i,j+1) is counter-clockwise outside.
  for (uint32_t i = 0; i < around; ++i)
    for (uint32_t j = 0; j < tube; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
      m.triangles.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

// Triangle soup over shared random vertices. With `grid` > 0, coordinates are multiples
// of 1/grid, so levels with such a step hit vertices exactly (ties).
inline Mesh random_mesh(uint32_t vertices, uint32_t triangles, uint32_t seed, int grid = 0) {
  Mesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coord(-1.0f, 1.0f);
  std::uniform_int_distribution<int> cell(-grid, grid);
  for (uint32_t v = 0; v < vertices; ++v) {
    if (grid > 0)
      m.positions.push_back(Vec3(float(cell(rng)), float(cell(rng)), float(cell(rng))) /
                            float(grid));
    else
      m.positions.push_back(Vec3(coord(rng), coord(rng), coord(rng)));
  }
  std::uniform_int_distribution<uint32_t> pick(0, vertices - 1);
  while (m.triangle_count() < triangles) {
    const Tri t = {pick(rng), pick(rng), pick(rng)};
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) m.triangles.push_back(t);
  }
  return m;
}

// Six times the enclosed volume: positive when the closed mesh faces outward.
inline double signed_volume6(const Mesh& m) {
  double v = 0;
  for (const Tri& t : m.triangles)
    v += m.positions[t[0]].cast<double>().dot(
        m.positions[t[1]].cast<double>().cross(m.positions[t[2]].cast<double>()));
  return v;
}

}  // namespace bodyskel::test_meshes
