// Shortest paths over a mesh's edge graph: the geodesic distances of the curve-skeleton
// stage (paper 3.2), approximated, as the paper does, by shortest paths along mesh edges.
//
// delta_stepping() is the fast one (Meyer & Sanders, "Delta-stepping: a parallelizable
// shortest path algorithm", 2003), parallel with TBB; dijkstra() is the plain reference the
// tests compare it with. Both return, per vertex, the distance from the nearest source.
// Both are reentrant: no global state, safe to call concurrently (e.g. one call per body
// part inside a tbb::task_group); the parallel one runs its loops isolated
// (tbb::this_task_arena::isolate), so a waiting thread never picks up a sibling call's
// work and stalls its own.
//
// Distances are float sums along the path, accumulated from the source outwards. Both
// algorithms compute the same minimum over paths of those sums (float addition of a
// non-negative weight is monotone and never decreases), so in practice they agree
// bit for bit; tests still compare with a tolerance.
#pragma once

#include "core/mesh.h"

#include <cstdint>
#include <span>
#include <vector>

namespace bodyskel {

// Undirected weighted graph in CSR form: the neighbours of v are
// targets[offsets[v] .. offsets[v+1]), with weights[] alongside. Each undirected edge is
// stored in both rows with the same weight. Weights must be finite and >= 0.
struct EdgeGraph {
  std::vector<uint32_t> offsets;  // vertex_count() + 1 entries
  std::vector<uint32_t> targets;
  std::vector<float> weights;     // Euclidean edge lengths for mesh graphs
  uint32_t vertex_count() const {
    return offsets.empty() ? 0 : static_cast<uint32_t>(offsets.size() - 1);
  }
  // Mean over stored (directed) entries; 0 for a graph without edges.
  float mean_weight() const;
};

// Edges of the mesh's triangles between vertices that are kept: all vertices when `keep`
// is empty, otherwise those with keep[v] != 0 (keep.size() must equal the vertex count).
// Vertex ids stay the mesh's; dropped vertices have empty rows. Each row is sorted by
// target, without duplicates (an edge shared by several triangles, or repeated by
// duplicate faces, appears once) and without self-loops (degenerate triangles).
// Weight = Euclidean length. Rows come from core's vertex_adjacency(); the checks,
// filtering and lengths run in parallel (TBB). Throws Error on a keep mask of the wrong
// size or a triangle index out of range.
EdgeGraph mesh_edge_graph(const Mesh& mesh, std::span<const uint8_t> keep = {});

// The same from the mesh's vertex_adjacency(), computed once by a caller that builds the
// graphs of several vertex subsets (the five body parts). The triangle index check is the
// adjacency's: it must come from this mesh.
EdgeGraph mesh_edge_graph(const Mesh& mesh, const Csr& adjacency, std::span<const uint8_t> keep);

struct DeltaSteppingOptions {
  // Bucket width, in the graph's weight units. 0 = automatic: delta_factor * mean edge
  // weight. Any positive value gives the exact result; only the speed depends on it.
  // A tiny delta degrades to one vertex per bucket (Dijkstra without a heap, plus a
  // round of bucket bookkeeping per vertex); a huge one to parallel Bellman-Ford
  // (vertices relaxed many times).
  float delta = 0.0f;
  // Used when delta == 0. Default 3, from bench/bench_sssp.cpp (jittered triangulated
  // grid, 1M vertices, one source, 2 threads): factor 1: 102 ms (many small rounds),
  // 2: 46.5, 3: 46.2, 4: 46.7, 6: 49.5, 8: 52.0 (more vertices relaxed more than once);
  // on 1 thread 2 to 8 are all ~100 ms and factor 1 ~200. Dijkstra: 154 ms.
  float delta_factor = 3.0f;
};

// A source that starts at a distance of its own: where a path enters this graph from
// outside it (a shell of clothing entered from the skin it covers).
struct SsspSeed {
  uint32_t vertex = 0;
  float distance = 0;  // finite, >= 0
};

// Distances from the nearest of `sources` (duplicates allowed; empty = all +inf); +inf
// where unreachable. Binary heap with lazy deletion. Throws Error on a malformed graph
// (see EdgeGraph) or a source out of range.
std::vector<float> dijkstra(const EdgeGraph& g, std::span<const uint32_t> sources);
// Per vertex, the least of seed distance + path length over all seeds (sources above are
// seeds at 0). Throws Error as above, and on a negative, NaN or infinite seed distance.
std::vector<float> dijkstra(const EdgeGraph& g, std::span<const SsspSeed> seeds);

// Same results as dijkstra(), computed by delta-stepping in parallel (TBB). Throw Error
// as dijkstra() does, and on a negative or NaN delta (or delta == 0 with a
// non-positive delta_factor).
std::vector<float> delta_stepping(const EdgeGraph& g, std::span<const uint32_t> sources,
                                  const DeltaSteppingOptions& opt = {});
std::vector<float> delta_stepping(const EdgeGraph& g, std::span<const SsspSeed> seeds,
                                  const DeltaSteppingOptions& opt = {});

}  // namespace bodyskel
