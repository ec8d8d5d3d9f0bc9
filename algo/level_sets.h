// The level-set engine: all segments of all levels of a per-vertex scalar over a mesh
// (core/level_sets.h has the query, the result and the cut, point and orientation
// conventions). Two backends compute the same thing:
//   OpenCL  kernels/level_sets.cl on the device picked by host/opencl_context.h (PoCL on
//           the CPU by default); the default.
//   Tbb     the C++ twin: the same per-triangle code (kernels/level_set_triangle.h),
//           compiled by the host compiler, chunks run by TBB.
// reference_level_sets() is a plain single-thread loop, written independently, that the
// tests check both against.
//
// Agreement between backends (tested): the set of (level, triangle, edge_a, edge_b) is
// identical, in the same order (levels ascending, then triangles ascending), because the
// scalars and level values come from the same IEEE operations without contraction and a
// cut is decided by comparisons only. The end points agree to |delta| <= 1e-5 * the mesh's
// bounding-box diagonal per coordinate (on PoCL with correctly rounded division they
// are usually bit-identical). Within one backend, the two segments on either side of a
// mesh edge have bit-identical end points there.
//
// Triangles with a non-finite scalar at any corner (+inf: outside the isoline domain)
// give no segments. A subset (LevelSetQuery::triangles) may come in any order and with
// repeats; it is treated as the sorted set. Bad queries (null mesh, field size != vertex
// count, step <= 0, more than 2^24 levels, subset index out of range) throw
// std::invalid_argument; see host/level_set_plan.h.
//
// Speed (bench/bench_level_sets.cpp, medians, 2 cores, PoCL 3.1; 5M-triangle sphere):
// 100 / 200 planes 28 / 50 ms on OpenCL, 36 / 63 ms on TBB, 129 / 165 ms reference;
// 50 isolines 21 / 23 / 113 ms. PoCL's worker threads are woken for every kernel, so
// the OpenCL backend loses more than TBB when other processes compete for the cores.
#pragma once

#include "core/level_sets.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace bodyskel {

enum class Backend { OpenCL, Tbb };

class LevelSetEngine {
 public:
  virtual ~LevelSetEngine();
  // Thread-safe: may be called from several threads at once on one engine.
  virtual LevelSets compute(const LevelSetQuery& q) const = 0;
  // The backend of the engine: the one named on the command line.
  virtual Backend backend() const = 0;
  // The backend that computes q: backend(), except where an OpenCL engine sends small
  // queries to its TBB twin (make_opencl_level_sets).
  virtual Backend backend_for(const LevelSetQuery& /*q*/) const { return backend(); }
  // "tbb", "opencl: <device> (<platform>)", or the latter with
  // "; queries under N triangles on tbb"
  virtual std::string name() const = 0;
};

std::unique_ptr<LevelSetEngine> make_tbb_level_sets();

// Uses the process-wide OpenCL context (host/opencl_context.h: built once, shared).
// Throws BackendError when there is no platform or device, or the build fails.
// A query that cuts fewer than min_triangles triangles (its subset, or the whole mesh)
// runs on the TBB twin instead, whose result is the same to the tolerance above; 0 (the
// default here, for the tests and the kernels' bench) sends every query to the kernels.
std::unique_ptr<LevelSetEngine> make_opencl_level_sets(uint32_t min_triangles = 0);

struct LevelSetEngineOptions {
  // The OpenCL engine's min_triangles (make_opencl_level_sets). A kernel call has a fixed
  // cost of launches and synchronisation (four kernels, two blocking maps), and when the
  // five body parts' isoline queries run at once from TBB tasks, PoCL's threads compete
  // with TBB's; the twin has neither. Default 150000: measured 2026-12-25 (2 cores,
  // bench/bench_pipeline.cpp, medians of 5): on 100k-triangle bodies every query is
  // smaller (the curve skeleton 10.0 -> 8.0 ms, end to end 56.6 -> 52.3 ms, as on TBB;
  // batch of 20 bodies 17.9 / 19.5 -> 21.3 / 21.7 scans/s in two alternating runs each);
  // at 1M triangles the slicing and the legs' and torso's isolines stay on the kernels
  // (end to end 286 -> 299 ms, within the runs' spread), and at 5M every query does.
  uint32_t opencl_min_triangles = 150000;
};

// The engine for `preferred`, as bodyskel runs it (options above). For OpenCL, when the
// OpenCL engine cannot be created (BackendError: no platform, no device, build failure),
// falls back to TBB and calls notice (if given) with one line saying why.
std::unique_ptr<LevelSetEngine> make_level_set_engine(
    Backend preferred, const std::function<void(const std::string&)>& notice = {},
    const LevelSetEngineOptions& options = {});

// Plain single-thread loop over levels and triangles, for tests; same validation and
// same result as the engines.
LevelSets reference_level_sets(const LevelSetQuery& q);

}  // namespace bodyskel
