// Per-triangle geometric queries shared by the triangle BVH (algo/mesh_bvh.h) and its
// brute-force references: a watertight ray/triangle test and the closest point on a
// triangle.
//
// Ray/triangle: the paper's bone test (3.3.2: side of the plane, intersection point,
// barycentric inside test) in the form of the watertight test of Woop, Benthin and
// Wald ("Watertight Ray/Triangle Intersection", JCGT 2013) rather than plain
// Moller-Trumbore, because the inside test counts crossings by parity: a ray through
// a shared edge or vertex must count exactly once. The ray is turned into a frame
// where it runs along +z from the origin; every vertex is projected there by the same
// float operations whatever triangle it belongs to, and the three 2D edge functions
// are evaluated in double from those floats, which makes their signs exact (a product
// of two floats is exact in double, and one rounded subtraction keeps the sign). So a
// shared edge gets exactly opposite edge-function values in its two triangles. Where
// an edge function is exactly zero (the ray runs through the edge or a vertex), the
// tie is broken as if the ray were moved by the infinitesimal (eps, eps^2) in that 2D
// frame (simulation of simplicity): the moved ray lies strictly inside exactly one of
// the triangles around the edge or vertex, so the crossing is counted once. Triangles
// seen edge-on (zero projected area) are never hit; a ray lying in the plane of a
// surface patch is the one configuration this cannot count right, which is why the
// inside test uses fixed directions that are not aligned with axes or coordinate
// planes.
#pragma once

#include "core/mesh.h"

#include <cmath>
#include <optional>

namespace bodyskel {

// A hit on one triangle: origin + t*dir = (1-u-v)*p0 + u*p1 + v*p2.
struct RayTriangleHit {
  double t;
  float u, v;
};

// A ray prepared once for many triangle tests.
class WatertightRay {
 public:
  // dir must be non-zero and finite (not required to be unit length).
  WatertightRay(const Vec3& origin, const Vec3& dir);

  // The hit with t_min <= t <= t_max, if the ray crosses the triangle (p0, p1, p2).
  std::optional<RayTriangleHit> intersect(const Vec3& p0, const Vec3& p1, const Vec3& p2,
                                          double t_min, double t_max) const {
    const Projected a = project(p0), b = project(p1), c = project(p2);
    // Edge functions of the edges opposite p0, p1, p2: the unnormalised barycentric
    // weights of the ray's point in the projected triangle.
    const double eu = edge(c, b), ev = edge(a, c), ew = edge(b, a);
    if ((eu < 0 || ev < 0 || ew < 0) && (eu > 0 || ev > 0 || ew > 0)) return std::nullopt;
    const double det = eu + ev + ew;
    if (det == 0) return std::nullopt;
    if (eu == 0 || ev == 0 || ew == 0) {
      const float side = det > 0 ? 1.0f : -1.0f;
      if ((eu == 0 && !owns_edge(b, c, side)) || (ev == 0 && !owns_edge(c, a, side)) ||
          (ew == 0 && !owns_edge(a, b, side)))
        return std::nullopt;
    }
    const double t = (eu * a.z + ev * b.z + ew * c.z) / det;
    if (!(t >= t_min && t <= t_max)) return std::nullopt;
    return RayTriangleHit{t, static_cast<float>(ev / det), static_cast<float>(ew / det)};
  }

  const Vec3& origin() const { return origin_; }
  const Vec3& dir() const { return dir_; }

 private:
  struct Projected {
    float x, y, z;
  };
  Projected project(const Vec3& p) const {
    const float ax = p[kx_] - origin_[kx_], ay = p[ky_] - origin_[ky_], az = p[kz_] - origin_[kz_];
    return {ax - sx_ * az, ay - sy_ * az, sz_ * az};
  }
  // q.x*p.y - q.y*p.x, exact in sign: it is zero exactly when the ray's point (the 2D
  // origin) lies on the line through p and q.
  static double edge(const Projected& q, const Projected& p) {
    return double(q.x) * double(p.y) - double(q.y) * double(p.x);
  }
  // Tie break for a zero edge function on the edge p -> q: its sign after moving the
  // 2D origin by (eps, eps^2), times the triangle's orientation `side`.
  static bool owns_edge(const Projected& p, const Projected& q, float side) {
    const float dy = q.y - p.y;
    const float tie = dy != 0 ? dy : p.x - q.x;
    return side * tie > 0;
  }

  Vec3 origin_, dir_;
  int kx_ = 0, ky_ = 1, kz_ = 2;    // axis permutation: kz is dir's largest component
  float sx_ = 0, sy_ = 0, sz_ = 1;  // shear taking dir to +z
};

// The point of triangle (a, b, c) closest to p (Ericson, Real-Time Collision Detection
// 5.1.5: Voronoi regions of vertices, edges, face). Degenerate triangles are handled
// (the result is then on one of their edges).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace bodyskel
