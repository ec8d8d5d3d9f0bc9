// Is a point inside the body? Inside means inside the union of the mesh's shells
// (connected components over triangle edges: body, clothes, hair, shoes, ... as
// separate overlapping pieces), robust to small holes and to open pieces.
//
// Rule: the point is tested along `lines` fixed lines through it, in well-spread
// directions. Along one line, each half (the ray forwards and the ray backwards) counts
// the crossings of each component separately; a half leaves the body when it crosses
// some component an odd number of times. The line votes
//   inside   when both halves leave the body (through one component or two),
//   outside  when neither does (every component crossed an even number of times, or
//            missed),
//   nothing  when one does: the line went through a hole or past an open edge, so its
//            parity says nothing.
// The point is inside when the inside votes outnumber the outside votes. A ray through a
// small hole is outvoted by the other lines; an open sheet (a plane, a hair card) never
// gets an inside vote, since a line crosses it once at most; a point between two nested
// shells is inside the outer one; a point where two open pieces meet (a sleeve sewn to a
// shirt, each with an open edge along the seam) is inside, its lines leaving through
// one piece forwards and the other backwards (counted per piece, as this test first
// did, such lines abstained for both, and bones across the seam left the body).
//
// Why lines and not plain rays: with rays alone, a point near a large open sheet would
// see odd counts on every ray towards it, and some hemisphere always holds most of any
// fixed direction set, so "a majority of odd rays" calls such points inside.
//
// Parity is exact on shared edges and vertices (watertight hits, algo/triangle_queries.h).
// The directions are a golden-angle spiral over a hemisphere turned by a fixed rotation,
// so that none lies along an axis or in a coordinate plane (a line in the plane of a flat
// patch, as on axis-aligned CAD-like geometry, is the one case parity cannot count).
// Points exactly on the surface may go either way.
#pragma once

#include "algo/mesh_bvh.h"
#include "core/mesh.h"

#include <cstdint>
#include <span>
#include <vector>

namespace bodyskel {

struct InsideTestOptions {
  // Lines (directions) voted over, 1..64. Default 7: odd, so a single ray through a
  // hole never decides, and cheap (each line is one BVH traversal). More lines tolerate
  // larger holes at proportionally higher cost.
  int rays = 7;
};

// The fixed line directions used for `lines` lines (unit vectors).
std::vector<Vec3> inside_test_directions(int lines);

class InsideTest {
 public:
  // Keeps references to mesh and bvh (built on the same mesh), which must outlive it.
  // Throws std::invalid_argument on bad options or a bvh built on another mesh.
  InsideTest(const Mesh& mesh, const TriangleBvh& bvh, const InsideTestOptions& options = {});

  // Inside the union of the shells (see the rule above). Thread-safe.
  bool inside(const Vec3& p) const;
  // Fraction of `samples` evenly spaced points on a -> b (end points included; one
  // sample is a itself) that are outside; 0 = the bone stays inside. samples >= 1.
  // The samples are tested in parallel (TBB).
  float outside_fraction(const Vec3& a, const Vec3& b, int samples = 16) const;
  // inside() for many points, in parallel (TBB); 1 = inside.
  std::vector<uint8_t> inside_many(std::span<const Vec3> points) const;

  uint32_t component_count() const { return component_count_; }
  const std::vector<Vec3>& directions() const { return directions_; }

 private:
  const Mesh& mesh_;
  const TriangleBvh& bvh_;
  std::vector<Vec3> directions_;
  std::vector<uint32_t> triangle_component_;
  uint32_t component_count_ = 0;
  Aabb box_;  // points outside it are outside (every line leaves one half empty)
};

// Brute-force reference: the same rule, every triangle tested on every line.
bool reference_inside(const Mesh& mesh, const InsideTestOptions& options, const Vec3& p);

}  // namespace bodyskel
