// Bounding volume hierarchy over a mesh's triangles, for ray, segment and
// nearest-point queries (bone-inside-body checks of the joint stage, paper 3.3.2).
//
// Build, over triangle centroids: Morton (default; a linear BVH: the centroids sorted
// along a Z-order curve by a parallel radix sort, the tree split at the curve's code bits,
// boxes merged bottom-up), or top-down with a median split on the longest centroid axis,
// or binned SAH (all three axes, `sah_bins` bins). Subtrees are built as parallel TBB
// tasks and large nodes bin in parallel; the result does not depend on the thread count
// (sorting and partitioning are deterministic and the nodes are laid out in depth-first
// order). Layout: one flat array of 32-byte nodes, left child right after its parent,
// 32-bit indices; leaves index a permuted triangle-id array. Memory: 4 bytes a triangle
// plus 32 a node; SAH trees end in leaves of 1-2 triangles (~36 bytes a triangle in
// all), median trees of 2-4 (~21), Morton trees of 1-4 (~26). The mesh is referenced,
// not copied, and must outlive the BVH. Every split kind answers every query the same
// (hits and ties are decided per triangle); they differ in build time and query speed.
//
// Robustness: ray/triangle tests are watertight (algo/triangle_queries.h): a ray or
// segment through a shared edge or vertex crosses exactly one of the triangles there.
// Node boxes are padded outward by a tiny fraction of the mesh's coordinate range so
// that round-off in the box test never loses a triangle whose edge lies on a box face.
// All queries are const and thread-safe; non-finite query points or directions get no
// hits (nearest: the empty answer).
#pragma once

#include "core/mesh.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace bodyskel {

enum class BvhSplit : uint8_t {
  Median,  // half the triangles each side, along the longest centroid axis
  Sah,     // binned surface area heuristic: ~20% cheaper trees, twice the build time
  Morton,  // linear BVH: centroids sorted along a Morton curve, split at its code bits
};

struct BvhOptions {
  // How interior nodes are split. Default Morton: at 1M triangles it builds ~4x faster
  // than Median and ~10x faster than SAH (bench_bvh.cpp, BM_BvhBuild), and its queries
  // are about as fast as Median's; the joint stage makes a few thousand queries a mesh,
  // so the build dominates. Sah pays off for query-heavy uses (millions of rays).
  BvhSplit split = BvhSplit::Morton;
  // Leaves hold at most this many triangles (1..16). Default 4: SAH makes smaller
  // leaves where that pays; larger leaves shrink the tree (memory) but test more
  // triangles a query.
  int max_leaf_triangles = 4;
  // SAH candidate planes per axis are the boundaries of this many equal bins of the
  // centroid range (2..64). Default 16: more bins barely improve the tree.
  int sah_bins = 16;
};

class TriangleBvh {
 public:
  // Keeps a reference to mesh. Throws InputError if a triangle references a vertex
  // out of range or a position is not finite; std::invalid_argument on bad options.
  explicit TriangleBvh(const Mesh& mesh, const BvhOptions& options = {});

  struct Hit {
    float t;
    uint32_t triangle;
    float u, v;  // barycentrics: point = (1-u-v)*p0 + u*p1 + v*p2 of the triangle
  };

  // First hit of the ray origin + t*dir, 0 <= t <= t_max (dir need not be unit). Ties
  // in t go to the lower triangle index. Empty for a zero dir.
  std::optional<Hit> first_hit(const Vec3& origin, const Vec3& dir, float t_max) const;
  // Every hit along the segment a -> b (t in [0,1]), ascending (t, triangle).
  void all_hits(const Vec3& a, const Vec3& b, std::vector<Hit>& out) const;
  // Every hit of the ray origin + t*dir with t_min <= t <= t_max, in no particular
  // order, appended to out. Infinite bounds give whole lines (as the inside test uses).
  void ray_hits(const Vec3& origin, const Vec3& dir, float t_min, float t_max,
                std::vector<Hit>& out) const;
  // Whether the segment a -> b crosses any triangle (stops at the first found).
  bool segment_crosses_surface(const Vec3& a, const Vec3& b) const;

  // Nearest surface point, for "how deep inside is this point". Ties go to the lower
  // triangle index. Empty mesh: distance +inf, triangle UINT32_MAX, point = p.
  struct Nearest {
    float distance;
    uint32_t triangle;
    Vec3 point;
  };
  Nearest nearest(const Vec3& p) const;

  const Mesh& mesh() const { return mesh_; }

  // Introspection for tests and benchmarks.
  struct Stats {
    uint32_t nodes = 0, leaves = 0, max_depth = 0;
    double sah_cost = 0;  // expected traversal cost, node visits + triangle tests
  };
  Stats stats() const;

  // One node: its box; interior nodes have count 0, their left child right after them
  // and the right child at `index`; leaves cover triangle ids ids_[index .. +count).
  struct Node {
    float lo[3];
    uint32_t index;
    float hi[3];
    uint32_t count;
  };
  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<uint32_t>& leaf_triangles() const { return ids_; }

 private:
  template <typename Leaf>
  void traverse_ray(const Vec3& origin, const Vec3& dir, float t_min, float t_max,
                    Leaf&& leaf) const;

  const Mesh& mesh_;
  std::vector<Node> nodes_;
  std::vector<uint32_t> ids_;  // triangle ids in leaf order
};

// Brute-force references (a loop over all triangles, same hit rules), for tests.
std::optional<TriangleBvh::Hit> reference_first_hit(const Mesh& mesh, const Vec3& origin,
                                                    const Vec3& dir, float t_max);
void reference_all_hits(const Mesh& mesh, const Vec3& a, const Vec3& b,
                        std::vector<TriangleBvh::Hit>& out);
TriangleBvh::Nearest reference_nearest(const Mesh& mesh, const Vec3& p);

}  // namespace bodyskel
