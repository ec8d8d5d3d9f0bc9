// Shortest paths on a mesh-like graph of 1M vertices (a jittered, randomly triangulated
// 1000 x 1000 grid): edge-graph build, Dijkstra, delta-stepping on 1 and 2 threads, the
// delta_factor sweep behind DeltaSteppingOptions' default, and five parts at once.
// Polyline chaining of 100 slices of a 1M-triangle sphere.
#include "algo/level_sets.h"
#include "algo/polylines.h"
#include "algo/sssp.h"
#include "tests/sssp/test_meshes.h"

#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <map>

namespace bodyskel {
namespace {

const Mesh& grid_1m() {
  static const Mesh m = test::jittered_grid(1000, 1000, 1);
  return m;
}

const EdgeGraph& graph_1m() {
  static const EdgeGraph g = mesh_edge_graph(grid_1m());
  return g;
}

// One source in the middle of the grid: the wavefront grows in every direction.
const uint32_t kCentre[] = {500 * 1000 + 500};

void BM_MeshEdgeGraph(benchmark::State& state) {
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  for (auto _ : state) arena.execute([&] { benchmark::DoNotOptimize(mesh_edge_graph(grid_1m())); });
  state.SetItemsProcessed(state.iterations() * grid_1m().triangle_count());
}
BENCHMARK(BM_MeshEdgeGraph)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_Dijkstra(benchmark::State& state) {
  const EdgeGraph& g = graph_1m();
  for (auto _ : state) benchmark::DoNotOptimize(dijkstra(g, kCentre));
  state.SetItemsProcessed(state.iterations() * g.vertex_count());
}
BENCHMARK(BM_Dijkstra)->UseRealTime()->Unit(benchmark::kMillisecond);

// Args: threads, delta_factor * 10 (0 = the default options).
void BM_DeltaStepping(benchmark::State& state) {
  const EdgeGraph& g = graph_1m();
  DeltaSteppingOptions opt;
  if (state.range(1) > 0) opt.delta_factor = static_cast<float>(state.range(1)) / 10.0f;
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  for (auto _ : state) arena.execute([&] { benchmark::DoNotOptimize(delta_stepping(g, kCentre, opt)); });
  state.SetItemsProcessed(state.iterations() * g.vertex_count());
}
BENCHMARK(BM_DeltaStepping)
    ->ArgNames({"threads", "factor_x10"})
    ->ArgsProduct({{1, 2}, {0, 10, 20, 30, 40, 60, 80}})
    ->UseRealTime()->Unit(benchmark::kMillisecond);

// Five independent parts (200k vertices each), one after another or in a task_group.
void BM_FiveParts(benchmark::State& state) {
  static const std::vector<EdgeGraph> parts = [] {
    std::vector<EdgeGraph> v;
    for (uint32_t p = 0; p < 5; ++p) v.push_back(mesh_edge_graph(test::jittered_grid(500, 400, p + 2)));
    return v;
  }();
  const uint32_t source[] = {200 * 500 + 250};
  const bool concurrent = state.range(0) != 0;
  for (auto _ : state) {
    std::vector<std::vector<float>> out(parts.size());
    if (concurrent) {
      tbb::task_group group;
      for (size_t p = 0; p < parts.size(); ++p) group.run([&, p] { out[p] = delta_stepping(parts[p], source); });
      group.wait();
    } else {
      for (size_t p = 0; p < parts.size(); ++p) out[p] = delta_stepping(parts[p], source);
    }
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_FiveParts)->ArgName("concurrent")->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMillisecond);

// 100 horizontal slices of a UV sphere with 1M triangles, one closed loop per level:
// 500 rings x 1000 sectors gives ~2k segments a level (an evenly meshed 1M-triangle
// body is near that), 100 rings x 5000 sectors ~10k a level, 1M in all (the dense end).
void BM_ChainPolylines(benchmark::State& state) {
  static std::map<int64_t, LevelSets> cache;
  LevelSets& sets = cache[state.range(1)];
  if (sets.segments.empty()) {
    const uint32_t sectors = static_cast<uint32_t>(state.range(1));
    const Mesh sphere = test::uv_sphere(500'000 / sectors, sectors);
    const LevelSpacing spacing{-0.99f, 0.02f, 100};
    sets = make_tbb_level_sets()->compute(LevelSetQuery::slices(sphere, Vec3::UnitZ(), spacing));
  }
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  for (auto _ : state) arena.execute([&] { benchmark::DoNotOptimize(chain_polylines(sets)); });
  state.SetItemsProcessed(state.iterations() * sets.segments.size());
}
BENCHMARK(BM_ChainPolylines)
    ->ArgNames({"threads", "sectors"})
    ->ArgsProduct({{1, 2}, {1000, 5000}})
    ->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bodyskel
