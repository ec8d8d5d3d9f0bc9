// The OpenCL implementation of the level-set primitive (core/level_sets.h): the count,
// scan and write passes of kernels/level_set_triangle.h as three kernels of
// kernels/level_sets.cl, one work-item per chunk of triangles. Mesh positions, indices,
// field and the result arrays are zero-copy buffers (CL_MEM_USE_HOST_PTR) over the
// caller's memory; only the chunks x levels histogram table and the list of cut items
// are device memory.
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
  std::shared_ptr<const OpenClContext> context_;
};

}  // namespace bodyskel
