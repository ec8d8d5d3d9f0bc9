#include "host/level_set_plan.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace bodyskel {

namespace {

void fail(const std::string& what) { throw std::invalid_argument("level sets: " + what); }

}  // namespace

LevelSetPlan plan_level_sets(const LevelSetQuery& query) {
  if (!query.mesh) fail("the query has no mesh (use LevelSetQuery::slices or ::isolines)");
  const Mesh& mesh = *query.mesh;
  const LevelSpacing& sp = query.spacing;
  if (sp.count > LevelSetLimits::kMaxLevels)
    fail(std::to_string(sp.count) + " levels requested, at most " +
         std::to_string(LevelSetLimits::kMaxLevels) + " are supported; use a larger step");
  if (sp.count > 0 && !(std::isfinite(sp.step) && sp.step > 0.0f && std::isfinite(sp.first)))
    fail("level spacing needs a finite first value and a finite step > 0 (got first " +
         std::to_string(sp.first) + ", step " + std::to_string(sp.step) + ")");
  if (query.use_field && query.field.size() != mesh.positions.size())
    fail("the field has " + std::to_string(query.field.size()) + " values but the mesh has " +
         std::to_string(mesh.positions.size()) + " vertices");
  if (!query.use_field && !query.direction.allFinite())
    fail("the slicing direction is not finite");

  LevelSetPlan plan;
  plan.query = query;
  plan.stride = sp.count + 1;
  const std::span<const uint32_t> given = query.triangles;
  const uint32_t tris = mesh.triangle_count();
  for (uint32_t t : given)
    if (t >= tris)
      fail("subset triangle " + std::to_string(t) + " is out of range (the mesh has " +
           std::to_string(tris) + " triangles)");
  if (!std::is_sorted(given.begin(), given.end(), std::less_equal<uint32_t>())) {
    plan.sorted_subset.assign(given.begin(), given.end());
    std::sort(plan.sorted_subset.begin(), plan.sorted_subset.end());
    plan.sorted_subset.erase(std::unique(plan.sorted_subset.begin(), plan.sorted_subset.end()),
                             plan.sorted_subset.end());
  }
  plan.items = given.empty() ? tris : static_cast<uint32_t>(plan.subset().size());
  if (plan.items == 0 || sp.count == 0) return plan;

  const uint64_t by_table = std::max<uint64_t>(1, LevelSetLimits::kMaxTableEntries / plan.stride);
  const uint64_t by_size =
      (uint64_t(plan.items) + LevelSetLimits::kMinChunkItems - 1) / LevelSetLimits::kMinChunkItems;
  const uint64_t chunks = std::min<uint64_t>({by_table, by_size, LevelSetLimits::kMaxChunks});
  plan.chunk = static_cast<uint32_t>((uint64_t(plan.items) + chunks - 1) / chunks);
  plan.chunks = (plan.items + plan.chunk - 1) / plan.chunk;
  plan.use_bins = uint64_t(plan.items) * 2 >= mesh.vertex_count();
  return plan;
}

void set_level_offsets(const LevelSpacing& spacing, std::span<const uint32_t> totals,
                       LevelSets& out) {
  out.spacing = spacing;
  out.level_offsets.assign(size_t(spacing.count) + 1, 0);
  uint64_t running = 0;
  for (uint32_t k = 0; k < spacing.count; ++k) {
    running += totals[k];
    if (running > UINT32_MAX)
      throw std::length_error("level sets: more than 2^32-1 segments; use fewer levels");
    out.level_offsets[k + 1] = static_cast<uint32_t>(running);
  }
}

LevelSets empty_level_sets(const LevelSpacing& spacing) {
  LevelSets out;
  out.spacing = spacing;
  out.level_offsets.assign(size_t(spacing.count) + 1, 0);
  return out;
}

}  // namespace bodyskel
