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
  virtual Backend backend() const = 0;
  // "tbb" or "opencl: <device> (<platform>)"
  virtual std::string name() const = 0;
};

std::unique_ptr<LevelSetEngine> make_tbb_level_sets();

// Uses the process-wide OpenCL context (host/opencl_context.h: built once, shared).
// Throws BackendError when there is no platform or device, or the build fails.
std::unique_ptr<LevelSetEngine> make_opencl_level_sets();

// The engine for `preferred`. For OpenCL, when the OpenCL engine cannot be created
// (BackendError: no platform, no device, build failure), falls back to TBB and calls
// notice (if given) with one line saying why.
std::unique_ptr<LevelSetEngine> make_level_set_engine(
    Backend preferred, const std::function<void(const std::string&)>& notice = {});

// Plain single-thread loop over levels and triangles, for tests; same validation and
// same result as the engines.
LevelSets reference_level_sets(const LevelSetQuery& q);

}  // namespace bodyskel
