// Level sets on procedural spheres of 1M and 5M triangles: slicing with 100 and 200
// planes (a slightly tilted direction, so planes do not follow the rings) and isolines
// of the distance from a point with 50 levels; OpenCL kernels vs the TBB twin vs the
// single-thread reference. Run e.g.
//   bodyskel_bench --benchmark_filter=LevelSets --benchmark_repetitions=5
//                  --benchmark_report_aggregates_only=true
#include "algo/level_sets.h"
#include "core/error.h"
#include "tests/level_sets/test_meshes.h"  // procedural test meshes, header-only

#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>

namespace bodyskel {
namespace {

// UV sphere with about `millions` million triangles (4 r (r - 1) with 2r segments).
const Mesh& sphere(int millions) {
  static std::map<int, Mesh> cache;
  auto it = cache.find(millions);
  if (it == cache.end()) {
    const uint32_t rings = millions == 1 ? 500 : 1118;
    it = cache.emplace(millions, test_meshes::uv_sphere(rings, 2 * rings)).first;
  }
  return it->second;
}

const std::vector<float>& distance_field(int millions) {
  static std::map<int, std::vector<float>> cache;
  auto it = cache.find(millions);
  if (it == cache.end()) {
    const Mesh& m = sphere(millions);
    std::vector<float> f(m.vertex_count());
    for (uint32_t v = 0; v < m.vertex_count(); ++v)
      f[v] = (m.positions[v] - Vec3(0.3f, -0.2f, 0.9f)).norm();
    it = cache.emplace(millions, std::move(f)).first;
  }
  return it->second;
}

enum Which { kOpenCl, kTbb, kReference };

// Null when the engine is the reference or OpenCL is missing (the benchmark then skips).
const LevelSetEngine* engine(Which which, std::string* why) {
  static const std::unique_ptr<LevelSetEngine> tbb = make_tbb_level_sets();
  static std::unique_ptr<LevelSetEngine> cl;
  static std::string cl_error;
  static bool tried = false;
  if (which == kTbb) return tbb.get();
  if (which == kReference) return nullptr;
  if (!tried) {
    tried = true;
    try {
      cl = make_opencl_level_sets();
    } catch (const BackendError& e) {
      cl_error = e.what();
    }
  }
  *why = cl_error;
  return cl.get();
}

void run(benchmark::State& state, Which which, const LevelSetQuery& q) {
  std::string why;
  const LevelSetEngine* e = engine(which, &why);
  if (which == kOpenCl && !e) {
    state.SkipWithError(("no OpenCL: " + why).c_str());
    return;
  }
  size_t segments = 0;
  for (auto _ : state) {
    const LevelSets r = e ? e->compute(q) : reference_level_sets(q);
    segments = r.segments.size();
    benchmark::DoNotOptimize(r.segments.data());
  }
  state.counters["triangles"] = double(q.mesh->triangle_count());
  state.counters["segments"] = double(segments);
}

// Args: millions of triangles, planes.
void BM_LevelSetsSlices(benchmark::State& state, Which which) {
  const Mesh& m = sphere(int(state.range(0)));
  const uint32_t planes = uint32_t(state.range(1));
  const Vec3 dir = Vec3(0.1f, 0.2f, 1.0f).normalized();
  // The sphere's extent along dir is [-1, 1]; planes strictly inside.
  const float step = 2.0f / float(planes + 1);
  run(state, which, LevelSetQuery::slices(m, dir, {-1.0f + step, step, planes}));
}

// Args: millions of triangles, levels.
void BM_LevelSetsIsolines(benchmark::State& state, Which which) {
  const int millions = int(state.range(0));
  const std::vector<float>& f = distance_field(millions);
  const float hi = *std::max_element(f.begin(), f.end());
  const uint32_t levels = uint32_t(state.range(1));
  run(state, which,
      LevelSetQuery::isolines(sphere(millions), f, {hi / float(levels + 1), hi / float(levels + 1), levels}));
}

void slice_args(benchmark::internal::Benchmark* b) {
  b->Args({1, 100})->Args({1, 200})->Args({5, 100})->Args({5, 200});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}
void isoline_args(benchmark::internal::Benchmark* b) {
  b->Args({1, 50})->Args({5, 50})->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK_CAPTURE(BM_LevelSetsSlices, opencl, kOpenCl)->Apply(slice_args);
BENCHMARK_CAPTURE(BM_LevelSetsSlices, tbb, kTbb)->Apply(slice_args);
BENCHMARK_CAPTURE(BM_LevelSetsSlices, reference, kReference)->Apply(slice_args);
BENCHMARK_CAPTURE(BM_LevelSetsIsolines, opencl, kOpenCl)->Apply(isoline_args);
BENCHMARK_CAPTURE(BM_LevelSetsIsolines, tbb, kTbb)->Apply(isoline_args);
BENCHMARK_CAPTURE(BM_LevelSetsIsolines, reference, kReference)->Apply(isoline_args);

}  // namespace
}  // namespace bodyskel
