// The OpenCL implementation of the level-set primitive (core/level_sets.h): the passes
// of kernels/level_set_triangle.h as kernels of kernels/level_sets.cl: vertex bins (one
// work-item per vertex, vectorised by PoCL), then count, scan and write (one work-item
// per chunk of triangles, or per level). Every buffer is zero-copy (CL_MEM_USE_HOST_PTR)
// over host memory: the mesh positions, indices and field are the caller's, the result
// arrays the returned LevelSets', and the scratch (bins, 4 bytes per vertex; the list of
// cut items, 4 bytes per triangle; the chunks x levels histogram table) one host
// allocation per call, which the host allocator recycles between calls (fresh device
// allocations page-faulted every time: about 8 ms a call at 5M triangles).
//
// algo/level_sets.h wraps this as a LevelSetEngine; use that unless you need the OpenCL
// engine by itself.
#pragma once

#include "core/level_sets.h"
#include "host/opencl_context.h"

#include <memory>
#include <string>

namespace bodyskel {

class OpenClLevelSets {
 public:
  // Throws BackendError when the default context cannot be created.
  OpenClLevelSets() : OpenClLevelSets(OpenClContext::shared()) {}
  explicit OpenClLevelSets(std::shared_ptr<const OpenClContext> context);

  // Same result as reference_level_sets() (algo/level_sets.h) up to rounding of the
  // points; callable from several threads at once. Throws std::invalid_argument for a
  // bad query (host/level_set_plan.h) and BackendError when a launch fails.
  LevelSets compute(const LevelSetQuery& query) const;

  // "opencl: <device> (<platform>)"
  std::string name() const;
  const OpenClContext& context() const { return *context_; }

 private:
  // `wanted` work-items per group, or fewer where the kernel allows fewer.
  size_t group_size(const cl::Kernel& kernel, size_t wanted) const;
  // work_items rounded up to a multiple of group_size(kernel, wanted).
  cl::NDRange padded(size_t work_items, const cl::Kernel& kernel, size_t wanted) const;

  std::shared_ptr<const OpenClContext> context_;
};

}  // namespace bodyskel
