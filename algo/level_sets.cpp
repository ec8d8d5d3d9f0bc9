// Built with -ffp-contract=off (CMakeLists.txt): the twin and the reference must round
// s = dot(p, d), v_k and the edge points exactly like the OpenCL kernels.
#include "algo/level_sets.h"

#include "core/error.h"
#include "host/level_set_plan.h"
#include "host/opencl_level_sets.h"
#include "kernels/level_set_triangle.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <ranges>

namespace bodyskel {

LevelSetEngine::~LevelSetEngine() = default;

namespace {

namespace lk = level_set_kernel;

lk::bs_query kernel_query(const LevelSetPlan& plan) {
  const LevelSetQuery& q = plan.query;
  lk::bs_query k{};
  k.positions = q.mesh->position_data();
  k.indices = q.mesh->index_data();
  k.field = q.use_field ? q.field.data() : nullptr;
  k.subset = plan.subset().empty() ? nullptr : plan.subset().data();
  // No vertex bins: in scalar code the per-triangle level search hides under the
  // memory stalls of reading the triangles, so a bins pass would only add time
  // (measured: 5M triangles, 100 planes, 72 ms without, 80 ms with).
  k.bins = nullptr;
  k.items = plan.items;
  k.chunk = plan.chunk;
  k.levels = q.spacing.count;
  k.stride = plan.stride;
  k.dx = q.direction.x();
  k.dy = q.direction.y();
  k.dz = q.direction.z();
  k.first = q.spacing.first;
  k.step = q.spacing.step;
  k.inv_step = 1.0f / q.spacing.step;
  return k;
}

// The count, scan and write passes of kernels/level_set_triangle.h, chunks spread over
// TBB's threads.
class TbbLevelSets final : public LevelSetEngine {
 public:
  LevelSets compute(const LevelSetQuery& query) const override {
    const LevelSetPlan plan = plan_level_sets(query);
    if (plan.chunks == 0) return empty_level_sets(query.spacing);
    const uint32_t stride = plan.stride;
    const lk::bs_query kq = kernel_query(plan);
    std::vector<uint32_t> table(plan.table_entries());
    // Fully written before it is read (pass 1 lists, pass 3 reads the listed part).
    const std::unique_ptr<uint32_t[]> cut(new uint32_t[plan.items]);
    const auto each_chunk = [&](auto pass) {
      tbb::parallel_for(tbb::blocked_range<uint32_t>(0, plan.chunks, 1),
                        [&](const tbb::blocked_range<uint32_t>& r) {
                          for (uint32_t c = r.begin(); c != r.end(); ++c)
                            pass(c, table.data() + size_t(c) * stride);
                        });
    };
    each_chunk([&](uint32_t c, uint32_t* row) { lk::bs_count_chunk(&kq, c, row, cut.get()); });

    std::vector<uint32_t> totals(query.spacing.count);
    tbb::parallel_for(uint32_t(0), query.spacing.count, [&](uint32_t k) {
      totals[k] = lk::bs_scan_level(k, plan.chunks, stride, table.data());
    });
    LevelSets out;
    set_level_offsets(query.spacing, totals, out);
    out.segments.resize(out.level_offsets.back());
    if (out.segments.empty()) return out;
    each_chunk([&](uint32_t c, uint32_t* row) {
      lk::bs_write_chunk(&kq, c, row, cut.get(), out.level_offsets.data(), out.segments.data());
    });
    return out;
  }
  Backend backend() const override { return Backend::Tbb; }
  std::string name() const override { return "tbb"; }
};

class OpenClEngine final : public LevelSetEngine {
 public:
  explicit OpenClEngine(uint32_t min_triangles) : min_triangles_(min_triangles) {}
  LevelSets compute(const LevelSetQuery& query) const override {
    return backend_for(query) == Backend::Tbb ? twin_.compute(query) : impl_.compute(query);
  }
  Backend backend() const override { return Backend::OpenCL; }
  Backend backend_for(const LevelSetQuery& q) const override {
    // Counted before validation: a bad query throws the same from either backend.
    const size_t cut = q.triangles.empty() ? (q.mesh ? q.mesh->triangle_count() : 0) : q.triangles.size();
    return cut < min_triangles_ ? Backend::Tbb : Backend::OpenCL;
  }
  std::string name() const override {
    if (min_triangles_ == 0) return impl_.name();
    return impl_.name() + "; queries under " + std::to_string(min_triangles_) + " triangles on tbb";
  }

 private:
  OpenClLevelSets impl_;
  TbbLevelSets twin_;
  uint32_t min_triangles_;
};

}  // namespace

std::unique_ptr<LevelSetEngine> make_tbb_level_sets() { return std::make_unique<TbbLevelSets>(); }

std::unique_ptr<LevelSetEngine> make_opencl_level_sets(uint32_t min_triangles) {
  return std::make_unique<OpenClEngine>(min_triangles);
}

std::unique_ptr<LevelSetEngine> make_level_set_engine(
    Backend preferred, const std::function<void(const std::string&)>& notice,
    const LevelSetEngineOptions& options) {
  if (preferred == Backend::OpenCL) {
    try {
      return make_opencl_level_sets(options.opencl_min_triangles);
    } catch (const BackendError& e) {
      if (notice) {
        const std::string why = e.what();
        notice("OpenCL unavailable, using the TBB backend: " + why.substr(0, why.find('\n')));
      }
    }
  }
  return make_tbb_level_sets();
}

// Written from the contract in core/level_sets.h alone, not from the shared kernel code,
// so that the tests check that code against the words.
LevelSets reference_level_sets(const LevelSetQuery& q) {
  const LevelSetPlan plan = plan_level_sets(q);
  if (plan.chunks == 0) return empty_level_sets(q.spacing);
  const Mesh& mesh = *q.mesh;
  std::vector<float> s(mesh.vertex_count());
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3& p = mesh.positions[v];
    s[v] = q.use_field ? q.field[v]
                       : (p.x() * q.direction.x() + p.y() * q.direction.y()) +
                             p.z() * q.direction.z();
  }
  // Per item, the levels [first, last) cutting it: v_k does not decrease with k, so
  // the levels with lo < v_k <= hi are a range.
  std::vector<std::pair<uint32_t, uint32_t>> cuts(plan.items, {0, 0});
  std::vector<uint32_t> totals(q.spacing.count, 0);
  const auto triangle_of = [&](uint32_t item) {
    return plan.subset().empty() ? item : plan.subset()[item];
  };
  for (uint32_t item = 0; item < plan.items; ++item) {
    const Tri& tri = mesh.triangles[triangle_of(item)];
    const std::array<float, 3> ts = {s[tri[0]], s[tri[1]], s[tri[2]]};
    if (!(std::isfinite(ts[0]) && std::isfinite(ts[1]) && std::isfinite(ts[2]))) continue;
    const float lo = std::min({ts[0], ts[1], ts[2]});
    const float hi = std::max({ts[0], ts[1], ts[2]});
    const auto levels = std::views::iota(uint32_t(0), q.spacing.count);
    cuts[item].first = *std::ranges::partition_point(
        levels, [&](uint32_t k) { return q.spacing.value(k) <= lo; });
    cuts[item].second = *std::ranges::partition_point(
        levels, [&](uint32_t k) { return q.spacing.value(k) <= hi; });
    for (uint32_t k = cuts[item].first; k < cuts[item].second; ++k) ++totals[k];
  }
  LevelSets out;
  set_level_offsets(q.spacing, totals, out);
  out.segments.resize(out.level_offsets.back());
  std::vector<uint32_t> cursor(out.level_offsets.begin(), out.level_offsets.end() - 1);
  for (uint32_t item = 0; item < plan.items; ++item) {
    const uint32_t t = triangle_of(item);
    const Tri& tri = mesh.triangles[t];
    for (uint32_t k = cuts[item].first; k < cuts[item].second; ++k) {
      const float v = q.spacing.value(k);
      // Corner c is above iff s >= v; winding edge (c, c+1) crosses when exactly one end
      // is above. The segment starts on the crossing edge that goes above -> below.
      LevelSegment& seg = out.segments[cursor[k]++];
      seg.level = k;
      seg.triangle = t;
      for (int c = 0; c < 3; ++c) {
        const uint32_t i = tri[c], j = tri[(c + 1) % 3];
        const bool above_i = s[i] >= v, above_j = s[j] >= v;
        if (above_i == above_j) continue;
        const uint32_t a = std::min(i, j), b = std::max(i, j);
        const float f = (v - s[a]) / (s[b] - s[a]);
        const Vec3 p = mesh.positions[a] + f * (mesh.positions[b] - mesh.positions[a]);
        if (above_i) {
          seg.a = p;
          seg.edge_a = edge_key(a, b);
        } else {
          seg.b = p;
          seg.edge_b = edge_key(a, b);
        }
      }
    }
  }
  return out;
}

}  // namespace bodyskel
