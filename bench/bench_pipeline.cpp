// The whole pipeline on generated bodies (datasets_gen) of 100k, 1M and 5M triangles:
//  - BM_EndToEnd: binary PLY -> joints.json (load included), the targets' measure, with
//    each stage's share as counters, and the peak memory it needed; on OpenCL as bodyskel
//    runs it, on OpenCL for every query (opencl_kernels) and on TBB;
//  - BM_LoadOnly: the same file loaded only (the "3 x load" target's reference);
//  - the stages one by one on the loaded body, with the OpenCL kernels (every query) and
//    their TBB twin where the stage uses a level-set engine: orientation, segmentation
//    (slicing + loops), curve skeleton (SSSP + isolines), SSSP over the whole body
//    (Dijkstra, delta-stepping), joints and embedding, outputs (rigged files with skin
//    weights);
//  - BM_BatchThroughput: scans per second of run_batch over 20 bodies of 100k triangles.
// The level-set kernels themselves on large spheres are in bench_level_sets.cpp, SSSP on a
// 1M grid in bench_sssp.cpp, the readers in bench_io.cpp.
//
// Generated bodies are written once, as binary PLY, to $BODYSKEL_BENCH_CACHE (default
// <temp>/bodyskel-bench-cache) and reused by later runs; delete that folder after changing
// datasets_gen. scripts/bench.sh runs the suite; bench/README.md has the results.
#include "algo/inside_test.h"
#include "algo/mesh_bvh.h"
#include "algo/sssp.h"
#include "datasets_gen/synthetic_body.h"
#include "io/mesh_io.h"
#include "pipeline/batch.h"
#include "pipeline/extract.h"
#include "pipeline/outputs.h"

#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>

namespace bodyskel {
namespace {

namespace fs = std::filesystem;

fs::path cache_dir() {
  const char* env = std::getenv("BODYSKEL_BENCH_CACHE");
  const fs::path dir = env && *env ? fs::path(env) : fs::temp_directory_path() / "bodyskel-bench-cache";
  fs::create_directories(dir);
  return dir;
}

// Binary PLY of the generated body (seed, about `triangles` triangles), written once.
std::string body_file(uint64_t seed, uint32_t triangles) {
  const fs::path path = cache_dir() / ("body_s" + std::to_string(seed) + "_" + std::to_string(triangles) + ".ply");
  if (!fs::exists(path)) {
    GenOptions gen;
    gen.target_triangles = triangles;
    save_mesh(path.string(), generate_body(random_body_params(seed), gen).mesh);
  }
  return path.string();
}

// The bench sizes, as benchmark arguments: thousands of triangles.
void sizes(benchmark::internal::Benchmark* b) {
  b->ArgName("ktris")->Arg(100)->Arg(1000)->Arg(5000)->Unit(benchmark::kMillisecond)->UseRealTime();
}
uint32_t triangles_of(const benchmark::State& state) { return static_cast<uint32_t>(state.range(0)) * 1000; }

// The level-set engines: OpenCL as bodyskel runs it (queries under
// LevelSetEngineOptions::opencl_min_triangles on the TBB twin), OpenCL for every query
// (the kernels inside the pipeline, against their twin), TBB.
enum class Engine { OpenCl, OpenClKernels, Tbb };

const LevelSetEngine& engine(Engine which) {
  static const std::unique_ptr<LevelSetEngine> cl = make_level_set_engine(Backend::OpenCL);
  static const std::unique_ptr<LevelSetEngine> kernels = make_opencl_level_sets();
  static const std::unique_ptr<LevelSetEngine> tbb = make_tbb_level_sets();
  switch (which) {
    case Engine::OpenCl: return *cl;
    case Engine::OpenClKernels: return *kernels;
    case Engine::Tbb: break;
  }
  return *tbb;
}

// Adds up the time spent in the level-set engine, to split a stage's time into its
// level-set part and the rest.
class TimedEngine : public LevelSetEngine {
 public:
  explicit TimedEngine(const LevelSetEngine& inner) : inner_(inner) {}
  LevelSets compute(const LevelSetQuery& q) const override {
    const auto t0 = std::chrono::steady_clock::now();
    LevelSets r = inner_.compute(q);
    nanos_ += std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }
  Backend backend() const override { return inner_.backend(); }
  Backend backend_for(const LevelSetQuery& q) const override { return inner_.backend_for(q); }
  std::string name() const override { return inner_.name(); }
  double seconds() const { return double(nanos_.load()) * 1e-9; }

 private:
  const LevelSetEngine& inner_;
  mutable std::atomic<int64_t> nanos_{0};
};

// One body with the results of every stage, so a stage's benchmark starts from the
// previous stages' real output. Built once per size (OpenCL engine).
struct BodyCase {
  Mesh mesh;
  BodyFrame frame;
  Mesh canonical;
  Segmentation seg;
  CurveSkeleton skeleton;
  ExtractResult result;
};

// Null (and the benchmark skipped with the pipeline's message) when a stage fails on the
// body, so that one failing stage does not end the whole suite.
const BodyCase* body_case(benchmark::State& state) {
  static std::map<uint32_t, std::unique_ptr<BodyCase>> cache;
  static std::map<uint32_t, std::string> failures;
  const uint32_t triangles = triangles_of(state);
  auto& slot = cache[triangles];
  if (!slot && !failures.count(triangles)) {
    try {
      auto c = std::make_unique<BodyCase>();
      c->mesh = load_mesh(body_file(1, triangles));
      const LevelSetEngine& e = engine(Engine::OpenCl);
      c->frame = find_body_frame(c->mesh, e);
      c->canonical = canonical_copy(c->mesh, c->frame);
      c->seg = segment_body(c->canonical, c->frame.stature, e);
      c->skeleton = extract_curve_skeleton(c->canonical, c->seg, e);
      c->result = extract_skeleton(c->mesh, e);
      slot = std::move(c);
    } catch (const std::exception& e) {
      failures[triangles] = e.what();
    }
  }
  if (!slot) state.SkipWithError(("the pipeline fails on the body: " + failures[triangles]).c_str());
  return slot.get();
}

// Peak resident memory since reset_peak_rss() (Linux: VmHWM after writing 5 to
// clear_refs; where that is refused, the process's peak so far), in KiB.
void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }
double status_kib(const char* field) {
  std::ifstream f("/proc/self/status");
  std::string key;
  double value = 0;
  while (f >> key) {
    if (key == field) {
      f >> value;
      return value;
    }
    f.ignore(1 << 12, '\n');
  }
  return 0;
}

void add_stage_counters(benchmark::State& state, const std::map<std::string, double>& sums) {
  for (const auto& [stage, seconds] : sums)
    state.counters[stage + "_ms"] = benchmark::Counter(seconds * 1e3, benchmark::Counter::kAvgIterations);
}

OutputOptions joints_only() {
  OutputOptions o;
  o.glb = o.dae = o.bvh = o.svg = false;
  return o;
}

// Binary PLY -> joints.json (and curve_skeleton.*, which write_outputs always writes),
// load included, as `bodyskel extract --no-glb --no-dae --no-bvh --no-svg` does.
void BM_EndToEnd(benchmark::State& state, Engine backend) {
  const std::string path = body_file(1, triangles_of(state));
  const fs::path out = cache_dir() / "out_end_to_end";
  const LevelSetEngine& e = engine(backend);
  std::map<std::string, double> sums;
  double wall = 0;
  reset_peak_rss();
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const Mesh mesh = load_mesh(path);
    ExtractResult r;
    try {
      r = extract_skeleton(mesh, e);
    } catch (const std::exception& x) {
      state.SkipWithError(("the pipeline fails on the body: " + std::string(x.what())).c_str());
      break;
    }
    r.timings.insert(r.timings.begin(), {"load", mesh.meta.load_seconds});
    write_outputs(out.string(), mesh, r, joints_only());
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const StageTiming& t : r.timings) sums[t.stage] += t.seconds;
  }
  add_stage_counters(state, sums);
  // An upper bound of what the file needs: the process also holds other benchmarks' inputs
  // (scripts/bench.sh measures a `bodyskel extract` process on its own).
  state.counters["peak_rss_MiB"] = status_kib("VmHWM:") / 1024;
  // Wall time per iteration over load time per iteration: the "at most 3 x load" target.
  state.counters["x_load"] = sums["load"] > 0 ? wall / sums["load"] : 0;
  state.counters["triangles"] = double(load_mesh(path).triangle_count());
}
BENCHMARK_CAPTURE(BM_EndToEnd, opencl, Engine::OpenCl)->Apply(sizes);
BENCHMARK_CAPTURE(BM_EndToEnd, opencl_kernels, Engine::OpenClKernels)->Apply(sizes);
BENCHMARK_CAPTURE(BM_EndToEnd, tbb, Engine::Tbb)->Apply(sizes);

void BM_LoadOnly(benchmark::State& state) {
  const std::string path = body_file(1, triangles_of(state));
  for (auto _ : state) benchmark::DoNotOptimize(load_mesh(path).triangles.data());
  state.counters["MB"] = double(fs::file_size(path)) / 1e6;
}
BENCHMARK(BM_LoadOnly)->Apply(sizes);

// Up axis, facing direction, canonical copy; level_sets_ms is the slicing it uses.
void BM_Orientation(benchmark::State& state, Engine backend) {
  const BodyCase* body = body_case(state);
  if (!body) return;
  const BodyCase& c = *body;
  const TimedEngine e(engine(backend));
  for (auto _ : state) {
    const BodyFrame f = find_body_frame(c.mesh, e);
    benchmark::DoNotOptimize(canonical_copy(c.mesh, f).positions.data());
  }
  state.counters["level_sets_ms"] = benchmark::Counter(e.seconds() * 1e3, benchmark::Counter::kAvgIterations);
}
BENCHMARK_CAPTURE(BM_Orientation, opencl, Engine::OpenClKernels)->Apply(sizes);
BENCHMARK_CAPTURE(BM_Orientation, tbb, Engine::Tbb)->Apply(sizes);

// Slicing, loops, regions, sweep and labelling; level_sets_ms is the slicing part.
void BM_Segmentation(benchmark::State& state, Engine backend) {
  const BodyCase* body = body_case(state);
  if (!body) return;
  const BodyCase& c = *body;
  const TimedEngine e(engine(backend));
  for (auto _ : state) benchmark::DoNotOptimize(segment_body(c.canonical, c.frame.stature, e).vertex_part.data());
  state.counters["level_sets_ms"] = benchmark::Counter(e.seconds() * 1e3, benchmark::Counter::kAvgIterations);
}
BENCHMARK_CAPTURE(BM_Segmentation, opencl, Engine::OpenClKernels)->Apply(sizes);
BENCHMARK_CAPTURE(BM_Segmentation, tbb, Engine::Tbb)->Apply(sizes);

// Per-part SSSP, isolines and their pieces; level_sets_ms is the isoline part.
void BM_CurveSkeleton(benchmark::State& state, Engine backend) {
  const BodyCase* body = body_case(state);
  if (!body) return;
  const BodyCase& c = *body;
  const TimedEngine e(engine(backend));
  for (auto _ : state) benchmark::DoNotOptimize(extract_curve_skeleton(c.canonical, c.seg, e).parts.data());
  state.counters["level_sets_ms"] = benchmark::Counter(e.seconds() * 1e3, benchmark::Counter::kAvgIterations);
}
BENCHMARK_CAPTURE(BM_CurveSkeleton, opencl, Engine::OpenClKernels)->Apply(sizes);
BENCHMARK_CAPTURE(BM_CurveSkeleton, tbb, Engine::Tbb)->Apply(sizes);

// Geodesic distance from the head top over the whole body's edge graph (the curve
// skeleton runs it per part, on fifths of this).
void BM_BodySssp(benchmark::State& state, bool parallel) {
  const BodyCase* body = body_case(state);
  if (!body) return;
  const BodyCase& c = *body;
  static std::map<uint32_t, EdgeGraph> graphs;
  static std::mutex m;
  const EdgeGraph* g;
  {
    std::lock_guard lock(m);
    auto [it, fresh] = graphs.try_emplace(c.mesh.triangle_count());
    if (fresh) it->second = mesh_edge_graph(c.canonical);
    g = &it->second;
  }
  const uint32_t source[] = {c.seg.head_top};
  for (auto _ : state) benchmark::DoNotOptimize((parallel ? delta_stepping(*g, source) : dijkstra(*g, source)).data());
  state.counters["vertices"] = double(g->vertex_count());
}
BENCHMARK_CAPTURE(BM_BodySssp, dijkstra, false)->Apply(sizes);
BENCHMARK_CAPTURE(BM_BodySssp, delta_stepping, true)->Apply(sizes);

// Joint placement with the embedding refinement, including the BVH and inside test it
// needs (as extract_skeleton builds them).
void BM_JointsAndEmbedding(benchmark::State& state) {
  const BodyCase* body = body_case(state);
  if (!body) return;
  const BodyCase& c = *body;
  for (auto _ : state) {
    const TriangleBvh bvh(c.canonical);
    const InsideTest inside(c.canonical, bvh);
    benchmark::DoNotOptimize(place_joints(c.canonical, c.frame.stature, c.seg, c.skeleton, {&bvh, &inside}).joints.position.data());
  }
}
BENCHMARK(BM_JointsAndEmbedding)->Apply(sizes);

// Every file `bodyskel extract` writes by default: rigged glTF and Collada (skin
// weights), BVH, preview, curve skeleton, joints.json.
void BM_Outputs(benchmark::State& state) {
  const BodyCase* body = body_case(state);
  if (!body) return;
  const BodyCase& c = *body;
  const fs::path out = cache_dir() / "out_outputs";
  for (auto _ : state) write_outputs(out.string(), c.mesh, c.result, OutputOptions{});
}
BENCHMARK(BM_Outputs)->Apply(sizes);

// Scans per second over an archive of 20 generated bodies of 100k triangles, joints.json
// only (arg 0) or every default output (arg 1), all cores.
void BM_BatchThroughput(benchmark::State& state) {
  const fs::path archive = cache_dir() / "archive_20x100k";
  std::error_code ec;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const fs::path dst = archive / ("body" + std::to_string(seed) + ".ply");
    if (!fs::exists(dst)) {
      fs::create_directories(archive);
      fs::copy_file(body_file(seed, 100000), dst, ec);
    }
  }
  BatchOptions opt;
  opt.input = archive.string();
  opt.out_dir = (cache_dir() / "out_batch").string();
  if (state.range(0) == 0) opt.outputs = joints_only();
  BatchSummary s;
  for (auto _ : state) s = run_batch(opt, engine(Engine::OpenCl));
  state.counters["scans_per_s"] = benchmark::Counter(double(s.ok), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["failed"] = double(s.failed);
}
BENCHMARK(BM_BatchThroughput)->ArgName("all_outputs")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace bodyskel
