// Vertex clustering (Rossignac and Borrel 1993): a coarse copy of a dense mesh made by
// merging all vertices of one grid cell, here per (cell, label) so that vertices of
// different body parts never merge, e.g. a hand touching a thigh on a scan stays two
// surfaces. Used to solve skin weights on dense scans.
#pragma once

#include "core/mesh.h"

#include <cstdint>
#include <span>
#include <vector>

namespace bodyskel {

struct ClusteredMesh {
  // One vertex per non-empty (cell, label), at the mean of its vertices; triangles are the
  // input's with clusters substituted, without collapsed and duplicate ones (winding kept).
  Mesh mesh;
  std::vector<uint32_t> cluster_of;  // input vertex -> coarse vertex
  std::vector<uint8_t> label;        // coarse vertex -> label of its input vertices
  float cell_size = 0.0f;            // edge of the grid cells, input units
};

// Clusters `mesh` to about `target_vertices` vertices (within a factor of ~1.5; the cell
// size is estimated from the surface area, then corrected). `labels` has one entry per
// vertex, or is empty (all one label). target_vertices must be >= 1; a mesh with fewer
// vertices than the target is still clustered (cells then hold about one vertex each).
ClusteredMesh cluster_vertices(const Mesh& mesh, std::span<const uint8_t> labels,
                               uint32_t target_vertices);

}  // namespace bodyskel
