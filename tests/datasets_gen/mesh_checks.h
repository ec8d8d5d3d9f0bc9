// Topology and inside tests on triangle meshes, shared by the datasets_gen tests.
#pragma once

#include "core/mesh.h"

#include <cstdint>

namespace bodyskel::test {

struct TopologyReport {
  uint64_t edges = 0;                // undirected edges
  uint64_t boundary_edges = 0;       // in one triangle
  uint64_t nonmanifold_edges = 0;    // in three or more
  uint64_t misoriented_edges = 0;    // in two triangles that traverse it the same way
  uint64_t nonmanifold_vertices = 0; // incident triangles not one single fan
  uint64_t degenerate_triangles = 0; // a repeated index
  uint32_t components = 0;
  int64_t euler = 0;                 // V - E + F over referenced vertices
  double signed_volume = 0.0;        // > 0 when normals point outward
  bool closed_manifold() const {
    return boundary_edges == 0 && nonmanifold_edges == 0 && misoriented_edges == 0 &&
           nonmanifold_vertices == 0 && degenerate_triangles == 0;
  }
};

TopologyReport topology(const Mesh& mesh);

// Generalised winding number of the mesh around p (1 inside a closed outward mesh, 0 outside).
double winding_number(const Mesh& mesh, const Vec3& p);

// Closed loops in which the plane dot(p, up) = height cuts the mesh (triangles with
// min < height <= max, joined across the edges the plane crosses).
uint32_t slice_loops(const Mesh& mesh, const Vec3& up, float height);

}  // namespace bodyskel::test
