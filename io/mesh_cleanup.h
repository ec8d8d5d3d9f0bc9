// Post-read cleanup: validate coordinates, weld coincident vertices, drop degenerate and
// out-of-range triangles and unused vertices.
//
// Welding is greedy in file order: a vertex joins the lowest-index earlier kept vertex
// within the distance, else it is kept itself; kept vertices stay in first-occurrence
// order and keep their own position. The same greedy rule, by brute force, is
// weld_map_reference (used by the tests). weld_map finds neighbours on a grid of cells
// much larger than the distance, so a vertex usually looks at its own cell only, and
// decides the rule in parallel (TBB): each cell's vertices in index order, all cells at
// once, leaving to a sequential pass only the vertices whose earlier neighbours in other
// cells could change their answer (rare). Where the distance is far above the point
// spacing (crowded cells), a sequential pass over kept vertices does the whole weld. The
// result does not depend on the thread count.
#pragma once

#include "core/mesh.h"
#include "io/load_options.h"

#include <cstdint>
#include <span>
#include <vector>

namespace bodyskel {

struct CleanupReport {
  uint32_t input_vertices = 0;
  uint32_t input_triangles = 0;
  uint32_t welded_vertices = 0;         // merged into an earlier vertex
  uint32_t unreferenced_vertices = 0;   // removed: no kept triangle uses them
  uint32_t degenerate_triangles = 0;    // repeated vertex (after welding) or zero area
  uint32_t out_of_range_triangles = 0;  // an index >= the vertex count
  double weld_distance = 0.0;           // absolute weld distance used (file units)
  uint32_t dropped_triangles() const { return degenerate_triangles + out_of_range_triangles; }
};

// Cleans `m` in place as `opt` says and records welded/dropped counts in m.meta.
// Throws InputError (naming m.meta.source_path) when a coordinate is NaN or infinite,
// std::invalid_argument when opt.weld_tolerance is negative or not finite.
// Parallel (TBB) but for the in-order compaction of triangles and vertices. Leaves an
// empty mesh empty; deciding that "no triangles" is an error is the caller's.
CleanupReport weld_and_clean(Mesh& m, const LoadOptions& opt);

// For each vertex, the index of the kept vertex it merges into (itself when kept), by the
// greedy rule above with absolute distance `distance` (0: exact duplicates only).
std::vector<uint32_t> weld_map(std::span<const Vec3> points, double distance);

// Same result by brute force, O(n * kept): the reference for weld_map.
std::vector<uint32_t> weld_map_reference(std::span<const Vec3> points, double distance);

// Twice-area threshold at or below which a triangle counts as zero-area:
// (relative_tolerance * box diagonal)^2.
double zero_area_threshold(const Aabb& box, double relative_tolerance);

// True when t repeats a vertex or |(b - a) x (c - a)| <= twice_area_threshold
// (computed in double).
bool is_degenerate(const Mesh& m, const Tri& t, double twice_area_threshold);

}  // namespace bodyskel
