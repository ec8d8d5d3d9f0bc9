// Topology and size summary of a mesh, for `bodyskel info` and for tests that check a
// loaded file against the counts its provider states.
#pragma once

#include "core/mesh.h"

#include <nlohmann/json.hpp>

#include <cstdint>

namespace bodyskel {

struct MeshStats {
  uint32_t vertices = 0;
  uint32_t triangles = 0;
  Aabb box;
  uint32_t components = 0;          // connected over triangle edges; unused vertices not counted
  uint64_t boundary_edges = 0;      // edges of exactly one triangle
  uint64_t non_manifold_edges = 0;  // edges of three or more triangles
  uint32_t degenerate_faces = 0;    // repeated vertex or zero area (io/mesh_cleanup.h, default tolerance)
  uint32_t duplicate_faces = 0;     // extra copies of a triangle with the same three vertices (any order)
};

// Edges and faces are counted by sorting keys (parallel, TBB): O(T log T).
MeshStats mesh_stats(const Mesh& mesh);

// The stats plus what the file declared and what loading did (meta): format, up axis
// and units (null when the file says nothing), input counts, welded vertices, load
// time. degenerate_faces adds the faces dropped on load (meta.dropped_triangles) to
// those still in the mesh, so it describes the file. The bounding box is in the file's
// coordinates; "origin" is meta.origin (io/local_origin.h), null when zero.
nlohmann::json to_json(const MeshStats& stats, const MeshMetadata& meta);

}  // namespace bodyskel
