// Triangle BVH and inside test at dense-scan size: a 1M-triangle tessellated sphere.
// Build time on one thread and on all (TBB), SAH, median and Morton; queries a second.
#include "../tests/bvh/shapes.h"
#include "algo/inside_test.h"
#include "algo/mesh_bvh.h"

#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <limits>
#include <random>

namespace bodyskel {
namespace {

const Mesh& sphere_1m() {
  // 2 * 1000 * 499 = 998,000 triangles, radius 1.
  static const Mesh mesh = shapes::uv_sphere(Vec3::Zero(), 1.0f, 500, 1000);
  return mesh;
}

// Split kinds by benchmark argument: 0 = SAH, 1 = median, 2 = Morton (the default).
BvhSplit split_of(int64_t arg) {
  constexpr BvhSplit kinds[] = {BvhSplit::Sah, BvhSplit::Median, BvhSplit::Morton};
  return kinds[arg];
}

// The 1M-triangle BVH, built once a split kind: range(0) as split_of.
const TriangleBvh& bvh_1m(const benchmark::State& state) {
  auto build = [](BvhSplit split) {
    BvhOptions o;
    o.split = split;
    return TriangleBvh(sphere_1m(), o);
  };
  static const TriangleBvh trees[] = {build(split_of(0)), build(split_of(1)), build(split_of(2))};
  return trees[state.range(0)];
}

std::vector<Vec3> random_points(int n, float radius, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-radius, radius);
  std::vector<Vec3> out(n);
  for (Vec3& p : out) p = Vec3(u(rng), u(rng), u(rng));
  return out;
}

// Points at radius 0.8 .. 1.2: near the surface, as the joint stage's queries are (at
// the sphere's centre every triangle is equally near and nothing can be pruned).
std::vector<Vec3> near_surface_points(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> r(0.8f, 1.2f);
  std::vector<Vec3> out = random_points(n, 1.0f, seed + 1);
  for (Vec3& p : out) p = p.normalized() * r(rng);
  return out;
}

// Arg 0: threads (0 = all); arg 1: the split kind (split_of).
void BM_BvhBuild(benchmark::State& state) {
  const Mesh& mesh = sphere_1m();
  BvhOptions options;
  options.split = split_of(state.range(1));
  tbb::task_arena arena(state.range(0) ? int(state.range(0)) : tbb::task_arena::automatic);
  TriangleBvh::Stats stats;
  for (auto _ : state) {
    arena.execute([&] {
      TriangleBvh bvh(mesh, options);
      stats = bvh.stats();
      benchmark::DoNotOptimize(stats);
    });
  }
  state.counters["triangles"] = mesh.triangle_count();
  state.counters["nodes"] = stats.nodes;
  state.counters["depth"] = stats.max_depth;
  state.counters["sah_cost"] = stats.sah_cost;
  state.SetItemsProcessed(state.iterations() * mesh.triangle_count());
}
BENCHMARK(BM_BvhBuild)
    ->ArgsProduct({{1, 0}, {0, 1, 2}})
    ->ArgNames({"threads", "split"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Rays from inside the sphere in random directions, closest hit (one thread).
void BM_FirstHit(benchmark::State& state) {
  const TriangleBvh& bvh = bvh_1m(state);
  const std::vector<Vec3> origins = random_points(4096, 0.5f, 1),
                          dirs = random_points(4096, 1.0f, 2);
  size_t i = 0, hits = 0;
  for (auto _ : state) {
    const size_t k = i++ & 4095;
    hits += bvh.first_hit(origins[k], dirs[k], std::numeric_limits<float>::infinity()).has_value();
  }
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FirstHit)->ArgName("split")->DenseRange(0, 2);

// Bone-like segments (length ~0.6 of the radius), about half crossing the surface.
void BM_SegmentCrosses(benchmark::State& state) {
  const TriangleBvh& bvh = bvh_1m(state);
  const std::vector<Vec3> a = random_points(4096, 0.8f, 3), d = random_points(4096, 0.35f, 4);
  size_t i = 0, crossed = 0;
  for (auto _ : state) {
    const size_t k = i++ & 4095;
    crossed += bvh.segment_crosses_surface(a[k], a[k] + d[k]);
  }
  benchmark::DoNotOptimize(crossed);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SegmentCrosses)->ArgName("split")->DenseRange(0, 2);

void BM_Nearest(benchmark::State& state) {
  const TriangleBvh& bvh = bvh_1m(state);
  const std::vector<Vec3> p = near_surface_points(4096, 5);
  size_t i = 0;
  float sum = 0;
  for (auto _ : state) sum += bvh.nearest(p[i++ & 4095]).distance;
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Nearest)->ArgName("split")->DenseRange(0, 2);

void BM_Inside(benchmark::State& state) {
  const TriangleBvh& bvh = bvh_1m(state);
  const InsideTest test(sphere_1m(), bvh);
  const std::vector<Vec3> p = random_points(4096, 1.0f, 6);
  size_t i = 0, inside = 0;
  for (auto _ : state) inside += test.inside(p[i++ & 4095]);
  benchmark::DoNotOptimize(inside);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Inside)->ArgName("split")->DenseRange(0, 2);

// inside_many over 64K points, all threads.
void BM_InsideMany(benchmark::State& state) {
  const TriangleBvh& bvh = bvh_1m(state);
  const InsideTest test(sphere_1m(), bvh);
  const std::vector<Vec3> p = random_points(1 << 16, 1.0f, 7);
  for (auto _ : state) benchmark::DoNotOptimize(test.inside_many(p));
  state.SetItemsProcessed(state.iterations() * p.size());
}
BENCHMARK(BM_InsideMany)
    ->ArgName("split")
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace bodyskel
