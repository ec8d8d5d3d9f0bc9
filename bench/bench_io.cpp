// Mesh reading at dense-scan size: a 1M-triangle torus written by save_mesh as binary
// PLY, OBJ and binary STL. For each format: the file-read floor (the bytes into memory),
// OpenMesh's reader (the reference path, into flat arrays through bodyskel's importer),
// bodyskel's fast reader, and the full load_mesh (fast reader + weld + cleanup).
#include "io/file_util.h"
#include "io/mesh_cleanup.h"
#include "io/mesh_io.h"
#include "io/obj_fast_reader.h"
#include "io/openmesh_io.h"
#include "io/ply_fast_reader.h"
#include "io/stl_fast_reader.h"

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>

namespace bodyskel {
namespace {

// 1000 x 500 grid on a torus: 500,000 vertices, 1,000,000 triangles, one component.
Mesh torus_1m() {
  constexpr uint32_t nu = 1000, nv = 500;
  Mesh m;
  m.positions.reserve(nu * nv);
  for (uint32_t i = 0; i < nu; ++i) {
    const double u = 2 * M_PI * i / nu;
    for (uint32_t j = 0; j < nv; ++j) {
      const double v = 2 * M_PI * j / nv;
      const double r = 1.0 + 0.3 * std::cos(v);
      m.positions.emplace_back(float(r * std::cos(u)), float(r * std::sin(u)), float(0.3 * std::sin(v)));
    }
  }
  for (uint32_t i = 0; i < nu; ++i)
    for (uint32_t j = 0; j < nv; ++j) {
      const uint32_t a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv,
                     d = i * nv + (j + 1) % nv;
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  return m;
}

// The test files, written once per run into the temp dir and removed at exit.
class Files {
 public:
  static const std::string& path(const std::string& ext) {
    static Files files;
    return files.paths_.at(ext);
  }

 private:
  Files() : dir_(std::filesystem::temp_directory_path() / ("bodyskel_bench_io_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
    const Mesh m = torus_1m();
    for (const char* ext : {".ply", ".obj", ".stl"}) {
      paths_[ext] = (dir_ / (std::string("torus_1m") + ext)).string();
      save_mesh(paths_[ext], m);
    }
  }
  ~Files() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::filesystem::path dir_;
  std::map<std::string, std::string> paths_;
};

void report(benchmark::State& state, const std::string& path, size_t triangles) {
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(std::filesystem::file_size(path)));
  state.counters["triangles"] = double(triangles);
}

void BM_FileReadFloor(benchmark::State& state, const char* ext) {
  const std::string& path = Files::path(ext);
  for (auto _ : state) benchmark::DoNotOptimize(read_file(path));
  report(state, path, 0);
}

void BM_OpenMeshReader(benchmark::State& state, const char* ext) {
  const std::string& path = Files::path(ext);
  size_t tris = 0;
  for (auto _ : state) tris = read_with_openmesh(path, ext).triangles.size();
  report(state, path, tris);
}

void BM_FastReader(benchmark::State& state, const char* ext) {
  const std::string& path = Files::path(ext);
  const std::string e = ext;
  size_t tris = 0;
  for (auto _ : state) {
    const Mesh m = e == ".ply" ? read_ply_fast(path) : e == ".obj" ? read_obj_fast(path) : parse_binary_stl(read_file(path), path);
    tris = m.triangles.size();
  }
  report(state, path, tris);
}

void BM_LoadMesh(benchmark::State& state, const char* ext) {
  const std::string& path = Files::path(ext);
  size_t tris = 0;
  for (auto _ : state) tris = load_mesh(path).triangles.size();
  report(state, path, tris);
}

// Weld + cleanup alone, on the PLY's 500k vertices and on the STL's 3M (three per triangle).
void BM_WeldAndClean(benchmark::State& state, const char* ext) {
  const std::string& path = Files::path(ext);
  const Mesh raw = std::string(ext) == ".stl" ? parse_binary_stl(read_file(path), path) : read_ply_fast(path);
  for (auto _ : state) {
    state.PauseTiming();
    Mesh m = raw;
    state.ResumeTiming();
    weld_and_clean(m, {});
    benchmark::DoNotOptimize(m.positions.data());
  }
  state.counters["vertices_in"] = double(raw.vertex_count());
}

#define BODYSKEL_IO_BENCH(fn)                                                    \
  BENCHMARK_CAPTURE(fn, ply, ".ply")->Unit(benchmark::kMillisecond)->UseRealTime(); \
  BENCHMARK_CAPTURE(fn, obj, ".obj")->Unit(benchmark::kMillisecond)->UseRealTime(); \
  BENCHMARK_CAPTURE(fn, stl, ".stl")->Unit(benchmark::kMillisecond)->UseRealTime()

BODYSKEL_IO_BENCH(BM_FileReadFloor);
BODYSKEL_IO_BENCH(BM_OpenMeshReader);
BODYSKEL_IO_BENCH(BM_FastReader);
BODYSKEL_IO_BENCH(BM_LoadMesh);
BENCHMARK_CAPTURE(BM_WeldAndClean, ply, ".ply")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_WeldAndClean, stl, ".stl")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace bodyskel
