// The in-memory triangle mesh every stage works on: flat arrays, 32-bit indices.
//
// Dense scans have millions of triangles, so the mesh is kept compact (12 bytes a
// vertex, 12 a triangle) and adjacency is built on demand, in CSR form, by the stage
// that needs it. Coordinates and units are the input file's own, less one offset
// (MeshMetadata::origin) where the file lies too far from its origin for float to hold
// it; every output is written in the file's coordinates.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace bodyskel {

using Vec3 = Eigen::Vector3f;
using Vec3d = Eigen::Vector3d;
using Tri = std::array<uint32_t, 3>;

enum class Axis : uint8_t { X = 0, Y = 1, Z = 2 };

// An axis with a direction: +Y, -Z, ...
struct SignedAxis {
  Axis axis = Axis::Y;
  int sign = 1;  // +1 or -1
  Vec3 vector() const;
  std::string name() const;  // "+y", "-z"
  static std::optional<SignedAxis> parse(std::string_view text);  // "+y", "y", "-Z"
  bool operator==(const SignedAxis&) const = default;
};

// What the file itself declares about its frame; empty where it says nothing.
struct MeshMetadata {
  std::string source_path;
  std::string format;                      // "obj", "ply", "stl", "off", "dae", "gltf", "glb"
  std::optional<SignedAxis> declared_up;   // Collada <up_axis>, glTF (always +y)
  std::optional<double> unit_meters;       // Collada <unit meter>, glTF (1.0)
  std::string unit_name;                   // Collada <unit name>, "meter" for glTF
  uint32_t input_vertices = 0;             // before welding
  uint32_t input_triangles = 0;            // before dropping degenerate faces
  uint32_t welded_vertices = 0;            // vertices merged by welding
  uint32_t dropped_triangles = 0;          // degenerate or out-of-range faces dropped
  double load_seconds = 0.0;
  // The file's coordinates of position (0, 0, 0): a file's coordinate is origin +
  // position. Zero unless the file lies far from its own origin (georeferenced or
  // scanner-frame coordinates, io/local_origin.h): float resolves 1/16.7M of a
  // coordinate's size, 0.5 m at a UTM northing, so positions are kept relative.
  Vec3d origin = Vec3d::Zero();
  // `p` (a position of the mesh, or a point computed from them) in the file's coordinates.
  Vec3d file_point(const Vec3& p) const { return origin + p.cast<double>(); }
  // The inverse: a point in the file's coordinates as a position.
  Vec3 local_point(const Vec3d& p) const { return (p - origin).cast<float>(); }
};

struct Aabb {
  Vec3 lo = Vec3::Constant(std::numeric_limits<float>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<float>::infinity());
  void extend(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Vec3 extent() const { return hi - lo; }
  float diagonal() const { return extent().norm(); }
  Vec3 center() const { return 0.5f * (lo + hi); }
  // Closed boxes: touching counts.
  bool overlaps(const Aabb& o) const { return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all(); }
  bool contains(const Vec3& p) const { return (lo.array() <= p.array()).all() && (p.array() <= hi.array()).all(); }
};

struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
  MeshMetadata meta;

  uint32_t vertex_count() const { return static_cast<uint32_t>(positions.size()); }
  uint32_t triangle_count() const { return static_cast<uint32_t>(triangles.size()); }
  double triangle_area(uint32_t t) const {
    const Vec3& a = positions[triangles[t][0]];
    return 0.5 * static_cast<double>((positions[triangles[t][1]] - a).cross(positions[triangles[t][2]] - a).norm());
  }
  // Raw float view (x0 y0 z0 x1 ...), e.g. for zero-copy OpenCL buffers.
  const float* position_data() const { return positions.empty() ? nullptr : positions[0].data(); }
  const uint32_t* index_data() const { return triangles.empty() ? nullptr : triangles[0].data(); }
};

// Compressed sparse rows: the neighbours of row r are targets[offsets[r] .. offsets[r+1]).
struct Csr {
  std::vector<uint32_t> offsets;  // rows + 1 entries
  std::vector<uint32_t> targets;
  uint32_t rows() const { return offsets.empty() ? 0 : static_cast<uint32_t>(offsets.size() - 1); }
  std::span<const uint32_t> row(uint32_t r) const {
    return {targets.data() + offsets[r], targets.data() + offsets[r + 1]};
  }
};

Aabb bounds(const Mesh& mesh);
Aabb bounds(std::span<const Vec3> points);

// Vertex -> sorted unique neighbour vertices over triangle edges. Parallel (TBB).
Csr vertex_adjacency(const Mesh& mesh);

// Vertex -> incident triangles (ascending). Parallel (TBB).
Csr vertex_triangles(const Mesh& mesh);

// Key of the undirected edge (a, b): the same for (a, b) and (b, a).
inline uint64_t edge_key(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t(a) << 32) | b : (uint64_t(b) << 32) | a;
}

// Connected components over triangle edges: component id per vertex, and their count.
struct Components {
  std::vector<uint32_t> vertex_component;
  uint32_t count = 0;
};
Components connected_components(const Mesh& mesh);

}  // namespace bodyskel
