// Hand-built meshes with known cross-sections and axes, for the cross-section,
// curve-skeleton and orientation tests. Closed ones are outward oriented (counter-clockwise
// seen from outside); signed_volume() checks that.
//
// Most shapes are ring tubes: a sequence of circles (a centre, an in-plane frame u, v with
// u x v = the direction of travel, a radius), consecutive rings joined by quads (two
// triangles each), optionally closed by a pole vertex at either end. A closed cylinder,
// a capsule, a bent tube and a UV sphere are all ring tubes.
#pragma once

#include "core/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace bodyskel::test_shapes {

inline constexpr double kPi = 3.14159265358979323846;

struct Ring {
  Vec3 centre = Vec3::Zero();
  Vec3 u = Vec3::UnitX(), v = Vec3::UnitY();  // u x v = direction of travel
  float radius = 1.0f;
};

struct TubeMesh {
  Mesh mesh;
  uint32_t segments = 0;
  uint32_t first_pole = UINT32_MAX;  // vertex index of the start pole, if any
  uint32_t last_pole = UINT32_MAX;   // vertex index of the end pole, if any
  // Vertex (ring i, segment j); segment 0 lies along the ring's u (before jitter).
  uint32_t at(uint32_t i, uint32_t j) const { return i * segments + j % segments; }
};

// How a ring tube is tessellated.
struct TubeStyle {
  // Ring vertex (i, j) sits at angle 2 pi j / segments + jitter(i, j) from u (radians;
  // none when empty).
  std::function<double(uint32_t, uint32_t)> jitter;
  // Split quads along alternating diagonals (a checkerboard) instead of all along the
  // same one. One-way diagonals make the edge graph anisotropic: edge paths favour one
  // helical sense, which tilts geodesic isolines on anything but a straight tube.
  bool alternate_diagonals = false;
};

// Rings joined by quads of two triangles each (pushed one after the other: quad (i, j)
// is triangles 2 (i segments + j) and the next); poles (if given) are joined to the
// first and last ring by fans.
inline TubeMesh ring_tube(const std::vector<Ring>& rings, uint32_t segments, std::optional<Vec3> start_pole,
                          std::optional<Vec3> end_pole, const TubeStyle& style = {}) {
  TubeMesh t;
  t.segments = segments;
  Mesh& m = t.mesh;
  for (uint32_t i = 0; i < rings.size(); ++i)
    for (uint32_t j = 0; j < segments; ++j) {
      const double phi = 2 * kPi * j / segments + (style.jitter ? style.jitter(i, j) : 0.0);
      const Ring& r = rings[i];
      m.positions.push_back(r.centre +
                            r.radius * (float(std::cos(phi)) * r.u + float(std::sin(phi)) * r.v));
    }
  // Outward: with u x v = t, the quad (i, j), (i, j+1), (i+1, j+1), (i+1, j) has its
  // normal along +u at j = 0; either diagonal keeps that winding.
  for (uint32_t i = 0; i + 1 < rings.size(); ++i)
    for (uint32_t j = 0; j < segments; ++j) {
      const uint32_t a = t.at(i, j), b = t.at(i, j + 1), c = t.at(i + 1, j + 1), d = t.at(i + 1, j);
      if (style.alternate_diagonals && (i + j) % 2 == 0) {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({a, c, d});
      } else {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({b, c, d});
      }
    }
  if (start_pole) {
    t.first_pole = m.vertex_count();
    m.positions.push_back(*start_pole);
    for (uint32_t j = 0; j < segments; ++j) m.triangles.push_back({t.first_pole, t.at(0, j + 1), t.at(0, j)});
  }
  if (end_pole) {
    t.last_pole = m.vertex_count();
    m.positions.push_back(*end_pole);
    const uint32_t n = static_cast<uint32_t>(rings.size()) - 1;
    for (uint32_t j = 0; j < segments; ++j) m.triangles.push_back({t.last_pole, t.at(n, j), t.at(n, j + 1)});
  }
  return t;
}

// Cylinder around the vertical line through (cx, cy), z from z0 to z0 + height, `bands`
// ring intervals; closed by flat fans when `capped`, else open at both ends.
inline TubeMesh cylinder(float radius, float height, uint32_t segments, uint32_t bands, bool capped = true,
                         float cx = 0, float cy = 0, float z0 = 0) {
  std::vector<Ring> rings;
  for (uint32_t i = 0; i <= bands; ++i)
    rings.push_back({Vec3(cx, cy, z0 + height * float(i) / float(bands)), Vec3::UnitX(), Vec3::UnitY(), radius});
  if (!capped) return ring_tube(rings, segments, std::nullopt, std::nullopt);
  return ring_tube(rings, segments, Vec3(cx, cy, z0), Vec3(cx, cy, z0 + height));
}

// A frame along a centre line: position and unit tangent; u is any unit normal.
struct AxisFrame {
  Vec3 centre;
  Vec3 tangent;
  Vec3 u;
};

// Tube of constant radius along `body` frames, closed by hemispherical caps of
// `cap_rings` latitude rings (the poles are the tips, one radius beyond the end frames
// along their tangents).
inline TubeMesh capped_tube(const std::vector<AxisFrame>& body, float radius, uint32_t segments, uint32_t cap_rings,
                            const TubeStyle& style = {}) {
  std::vector<Ring> rings;
  auto ring_at = [&](const AxisFrame& f, float along, float r) {
    return Ring{f.centre + along * f.tangent, f.u, f.tangent.cross(f.u), r};
  };
  const AxisFrame& a = body.front();
  const AxisFrame& b = body.back();
  for (uint32_t i = 1; i < cap_rings; ++i) {  // start cap, from the tip towards the body
    const double alpha = kPi / 2 * i / cap_rings;
    rings.push_back(ring_at(a, -radius * float(std::cos(alpha)), radius * float(std::sin(alpha))));
  }
  for (const AxisFrame& f : body) rings.push_back(ring_at(f, 0, radius));
  for (uint32_t i = cap_rings - 1; i >= 1; --i) {  // end cap, towards the tip
    const double alpha = kPi / 2 * i / cap_rings;
    rings.push_back(ring_at(b, radius * float(std::cos(alpha)), radius * float(std::sin(alpha))));
  }
  return ring_tube(rings, segments, Vec3(a.centre - radius * a.tangent), Vec3(b.centre + radius * b.tangent), style);
}

// Capsule along +z: tip at z = 0, other tip at z = 2 r + cylinder_length; `bands` ring
// intervals on the cylinder.
inline TubeMesh capsule(float radius, float cylinder_length, uint32_t segments, uint32_t cap_rings, uint32_t bands,
                        const TubeStyle& style = {}) {
  std::vector<AxisFrame> body;
  for (uint32_t i = 0; i <= bands; ++i)
    body.push_back({Vec3(0, 0, radius + (bands ? cylinder_length * float(i) / float(bands) : 0.0f)), Vec3::UnitZ(),
                    Vec3::UnitX()});
  return capped_tube(body, radius, segments, cap_rings, style);
}

// UV sphere: a capsule without cylinder (one body ring, the equator), centred at `centre`.
inline Mesh uv_sphere(float radius, uint32_t segments, uint32_t cap_rings, const Vec3& centre = Vec3::Zero()) {
  Mesh m = capsule(radius, 0, segments, cap_rings, 0).mesh;
  for (Vec3& p : m.positions) p += centre - Vec3(0, 0, radius);
  return m;
}

// Tube bent along a quarter circle of radius `bend` in the xy plane (centre at the
// origin, from angle 0 to pi/2), capped at both ends.
inline TubeMesh bent_tube(float bend, float radius, uint32_t segments, uint32_t cap_rings, uint32_t bands,
                          const TubeStyle& style = {}) {
  std::vector<AxisFrame> body;
  for (uint32_t i = 0; i <= bands; ++i) {
    const double th = kPi / 2 * i / bands;
    const Vec3 c = bend * Vec3(float(std::cos(th)), float(std::sin(th)), 0);
    body.push_back({c, Vec3(float(-std::sin(th)), float(std::cos(th)), 0), Vec3::UnitZ()});
  }
  return capped_tube(body, radius, segments, cap_rings, style);
}

// Pseudo-random angular jitter of every ring vertex, up to `fraction` of a segment,
// a fixed function of (seed, ring, segment): breaks the tessellation's rotational symmetry.
inline std::function<double(uint32_t, uint32_t)> angular_jitter(uint32_t segments, double fraction, uint64_t seed) {
  return [=](uint32_t i, uint32_t j) {
    uint64_t x = seed * 0x9E3779B97F4A7C15ull + (uint64_t(i) << 32 | (j % segments));  // splitmix64
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    x ^= x >> 31;
    const double unit = static_cast<double>(x >> 11) / static_cast<double>(1ull << 53);  // [0, 1)
    return (2 * unit - 1) * fraction * 2 * kPi / segments;
  };
}

// Closed surface of a union of unit voxels (cells (i, j, k) with filled(i, j, k)), scaled
// by `cell`; the faces between a filled and an empty cell, each split into two triangles.
// Manifold as long as no two filled cells touch only along an edge or at a corner.
inline Mesh voxel_surface(int nx, int ny, int nz, const std::function<bool(int, int, int)>& filled, float cell) {
  Mesh m;
  const int sx = nx + 1, sy = ny + 1;
  std::vector<uint32_t> index(static_cast<size_t>(sx) * sy * (nz + 1), UINT32_MAX);
  auto vertex = [&](int x, int y, int z) {
    uint32_t& id = index[(static_cast<size_t>(z) * sy + y) * sx + x];
    if (id == UINT32_MAX) {
      id = m.vertex_count();
      m.positions.push_back(cell * Vec3(float(x), float(y), float(z)));
    }
    return id;
  };
  auto in = [&](int x, int y, int z) {
    return x >= 0 && y >= 0 && z >= 0 && x < nx && y < ny && z < nz && filled(x, y, z);
  };
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        if (!in(x, y, z)) continue;
        for (int a = 0; a < 3; ++a)
          for (int s : {-1, 1}) {
            int c[3] = {x, y, z};
            c[a] += s;
            if (in(c[0], c[1], c[2])) continue;
            // The face at cell coordinate (s > 0 ? +1 : 0) along axis a; corners (0,0) (1,0)
            // (1,1) (0,1) in axes (a+1, a+2), whose cross product is +e_a.
            const int b = (a + 1) % 3, d = (a + 2) % 3;
            uint32_t q[4];
            const int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            for (int k = 0; k < 4; ++k) {
              int p[3] = {x, y, z};
              p[a] += s > 0 ? 1 : 0;
              p[b] += corner[k][0];
              p[d] += corner[k][1];
              q[k] = vertex(p[0], p[1], p[2]);
            }
            if (s > 0) {
              m.triangles.push_back({q[0], q[1], q[2]});
              m.triangles.push_back({q[0], q[2], q[3]});
            } else {
              m.triangles.push_back({q[0], q[2], q[1]});
              m.triangles.push_back({q[0], q[3], q[2]});
            }
          }
      }
  return m;
}

// Signed enclosed volume (divergence theorem): positive for a closed outward surface.
inline double signed_volume(const Mesh& m) {
  double v = 0;
  for (const Tri& t : m.triangles)
    v += m.positions[t[0]].cast<double>().dot(m.positions[t[1]].cast<double>().cross(m.positions[t[2]].cast<double>()));
  return v / 6;
}

// Every undirected edge used by exactly two triangles: closed and manifold.
inline bool is_closed_manifold(const Mesh& m) {
  std::vector<uint64_t> keys;
  for (const Tri& t : m.triangles)
    for (int k = 0; k < 3; ++k) keys.push_back(edge_key(t[k], t[(k + 1) % 3]));
  std::sort(keys.begin(), keys.end());
  for (size_t i = 0; i < keys.size();) {
    size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    if (j - i != 2) return false;
    i = j;
  }
  return !keys.empty();
}

// `b` appended to `a` (b's indices shifted).
inline Mesh merged(Mesh a, const Mesh& b) {
  const uint32_t off = a.vertex_count();
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (const Tri& t : b.triangles) a.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  return a;
}

}  // namespace bodyskel::test_shapes
