// Rigged outputs on synthetic bodies (datasets_gen): skin weights and every writer, at
// 100k and 1M triangles.
//
// Skin weights at 1M triangles (~500k vertices) are solved on a vertex-clustered copy of
// ~30k vertices (SkinWeightOptions::coarse_vertices) and carried back barycentrically:
// BM_SkinWeights/1000000 is the whole cost (clustering, nearest bones, cotangent system,
// one sparse Cholesky factorisation, 16 solves, transfer and influence selection);
// BM_VertexClustering/1000000 is the clustering part of it. BM_SkinWeightsFullSolve shows
// what the direct solve on every vertex would cost instead, at 100k triangles.
//
// Measured (Release, 2 cores shared with other jobs, load average ~8; default body, arms
// down, 1,002,484 triangles / 501,244 vertices -> 26,217 coarse vertices): skin weights
// 0.27 s of CPU time in total over both threads (0.8-1.0 s wall under that load), of which
// clustering 0.06 s; glb 0.05-0.17 s CPU (28 MB); Collada 0.25-0.5 s CPU (67 MB); preview
// 0.05 s CPU (10 kB). So on two free cores the whole skinning costs about a quarter of a
// second at 1M triangles.
#include "datasets_gen/synthetic_body.h"
#include "export/bvh_writer.h"
#include "export/collada_rig_writer.h"
#include "export/gltf_writer.h"
#include "export/preview_svg.h"
#include "export/skin_weights.h"
#include "export/vertex_clustering.h"
#include "tests/export/synthetic_rig.h"

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <map>
#include <memory>

namespace bodyskel {
namespace {

// One body per triangle count, generated once (arms down: hands next to the thighs).
const SyntheticBody& body(uint32_t triangles) {
  static std::map<uint32_t, std::unique_ptr<SyntheticBody>> cache;
  auto& slot = cache[triangles];
  if (!slot) {
    BodyParams params;
    params.pose = Pose::Down;
    GenOptions gen;
    gen.target_triangles = triangles;
    slot = std::make_unique<SyntheticBody>(generate_body(params, gen));
  }
  return *slot;
}

using testing::rig_of;

const SkinWeights& skin_of(uint32_t triangles) {
  static std::map<uint32_t, SkinWeights> cache;
  auto it = cache.find(triangles);
  if (it == cache.end()) it = cache.emplace(triangles, compute_skin_weights(rig_of(body(triangles)))).first;
  return it->second;
}

// A file in the temp folder for one writer benchmark, removed when it ends (the 1M-body
// glb and Collada files are 28 and 67 MB).
class ScratchFile {
 public:
  explicit ScratchFile(const std::string& name)
      : path_((std::filesystem::temp_directory_path() /
               ("bodyskel_bench_" + std::to_string(::getpid()) + "_" + name)).string()) {}
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  ~ScratchFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

void count(benchmark::State& state, const SyntheticBody& b) {
  state.counters["vertices"] = b.mesh.vertex_count();
  state.counters["triangles"] = b.mesh.triangle_count();
}

void BM_SkinWeights(benchmark::State& state) {
  const SyntheticBody& b = body(static_cast<uint32_t>(state.range(0)));
  const RigInput rig = rig_of(b);
  for (auto _ : state) benchmark::DoNotOptimize(compute_skin_weights(rig));
  count(state, b);
}
BENCHMARK(BM_SkinWeights)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SkinWeightsFullSolve(benchmark::State& state) {
  const SyntheticBody& b = body(static_cast<uint32_t>(state.range(0)));
  const RigInput rig = rig_of(b);
  SkinWeightOptions options;
  options.max_solve_vertices = b.mesh.vertex_count();
  for (auto _ : state) benchmark::DoNotOptimize(compute_skin_weights(rig, options));
  count(state, b);
}
BENCHMARK(BM_SkinWeightsFullSolve)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RigidSkinWeights(benchmark::State& state) {
  const SyntheticBody& b = body(static_cast<uint32_t>(state.range(0)));
  const RigInput rig = rig_of(b);
  for (auto _ : state) benchmark::DoNotOptimize(compute_rigid_skin_weights(rig));
  count(state, b);
}
BENCHMARK(BM_RigidSkinWeights)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_VertexClustering(benchmark::State& state) {
  const SyntheticBody& b = body(static_cast<uint32_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(cluster_vertices(b.mesh, b.vertex_part, SkinWeightOptions{}.coarse_vertices));
  count(state, b);
}
BENCHMARK(BM_VertexClustering)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WriteGlb(benchmark::State& state) {
  const uint32_t tris = static_cast<uint32_t>(state.range(0));
  const RigInput rig = rig_of(body(tris));
  const SkinWeights& skin = skin_of(tris);
  const ScratchFile file("body.glb");
  const std::string& path = file.path();
  for (auto _ : state) write_glb(path, rig, skin, JointNaming::Mixamo);
  count(state, body(tris));
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
}
BENCHMARK(BM_WriteGlb)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WriteColladaRig(benchmark::State& state) {
  const uint32_t tris = static_cast<uint32_t>(state.range(0));
  const RigInput rig = rig_of(body(tris));
  const SkinWeights& skin = skin_of(tris);
  const ScratchFile file("body.dae");
  const std::string& path = file.path();
  for (auto _ : state) write_collada_rig(path, rig, skin, JointNaming::Bodyskel);
  count(state, body(tris));
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
}
BENCHMARK(BM_WriteColladaRig)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WriteBvh(benchmark::State& state) {
  const RigInput rig = rig_of(body(static_cast<uint32_t>(state.range(0))));
  const ScratchFile file("body.bvh");
  const std::string& path = file.path();
  for (auto _ : state) write_bvh(path, rig, JointNaming::Bodyskel);
}
BENCHMARK(BM_WriteBvh)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PreviewSvg(benchmark::State& state) {
  const SyntheticBody& b = body(static_cast<uint32_t>(state.range(0)));
  const RigInput rig = rig_of(b);
  const ScratchFile file("preview.svg");
  const std::string& path = file.path();
  for (auto _ : state) write_preview_svg(path, rig);
  count(state, b);
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
}
BENCHMARK(BM_PreviewSvg)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace bodyskel
