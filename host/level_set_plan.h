// A LevelSetQuery checked and cut into chunks for the count-scan-write passes of
// kernels/level_set_triangle.h. Shared by both backends (the OpenCL engine here in host/
// and the TBB twin in algo/), so they validate alike and lay out work alike.
#pragma once

#include "core/level_sets.h"

#include <cstdint>
#include <span>
#include <vector>

namespace bodyskel {

// Limits of the chunked passes.
struct LevelSetLimits {
  // Levels are indexed by float(k) in v_k = first + k * step, exact only below 2^24.
  static constexpr uint32_t kMaxLevels = 1u << 24;
  // Fewer items per chunk would make the per-chunk level rows dominate.
  static constexpr uint32_t kMinChunkItems = 1024;
  // Enough chunks to balance a few CPU cores (PoCL or TBB) without a large table.
  static constexpr uint32_t kMaxChunks = 256;
  // Bound on the chunks x (levels + 1) histogram table (entries; 4 bytes each).
  static constexpr uint64_t kMaxTableEntries = 1u << 22;
};

struct LevelSetPlan {
  LevelSetQuery query;                 // as given, except triangles (see subset())
  uint32_t items = 0;                  // triangles to cut
  uint32_t chunk = 0;                  // items per chunk
  uint32_t chunks = 0;                 // ceil(items / chunk); 0 when nothing to do
  uint32_t stride = 0;                 // histogram row length: levels + 1
  // Whether a vectorised backend (OpenCL) should bin every vertex first
  // (kernels/level_set_triangle.h): when the items are at least half the vertex count,
  // binning each vertex once is cheaper than searching levels per item (a closed mesh
  // has about two triangles per vertex).
  bool use_bins = false;
  std::vector<uint32_t> sorted_subset; // the caller's subset sorted and deduplicated,
                                       // when it was not strictly ascending already
  // Triangles to cut, strictly ascending; empty = all of them.
  std::span<const uint32_t> subset() const {
    return sorted_subset.empty() ? query.triangles : std::span<const uint32_t>(sorted_subset);
  }
  uint32_t table_entries() const { return chunks * stride; }
};

// Checks the query and plans the chunks. Throws std::invalid_argument (naming the
// problem) for a null mesh, a field whose size is not the vertex count, a spacing with
// count > kMaxLevels or a non-positive or non-finite step / non-finite first, a
// non-finite direction, or a subset index out of range. Mesh indices are trusted
// (io/ validates them on load).
LevelSetPlan plan_level_sets(const LevelSetQuery& query);

// Fills out.spacing and out.level_offsets (count + 1 entries) from the per-level segment
// totals. Throws std::length_error when the total exceeds what uint32 offsets can hold.
void set_level_offsets(const LevelSpacing& spacing, std::span<const uint32_t> totals,
                       LevelSets& out);

// The empty result of a plan with nothing to cut: count + 1 zero offsets, no segments.
LevelSets empty_level_sets(const LevelSpacing& spacing);

}  // namespace bodyskel
