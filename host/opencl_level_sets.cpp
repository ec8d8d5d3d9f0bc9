#include "host/opencl_level_sets.h"

#include "core/error.h"
#include "host/level_set_plan.h"

#include <algorithm>
#include <memory>
#include <vector>

namespace bodyskel {

namespace {

// A zero-copy buffer over host memory. Read-only inputs wrap the caller's memory, which
// the kernels never write (the const_cast is for the OpenCL signature only).
template <typename T>
cl::Buffer wrap(const cl::Context& ctx, cl_mem_flags access, const T* data, size_t count) {
  return cl::Buffer(ctx, access | CL_MEM_USE_HOST_PTR, count * sizeof(T),
                    const_cast<T*>(data));
}

// The leading BS_QUERY_PARAMS arguments of the bins, count and write kernels; returns
// the next argument index.
cl_uint set_query_args(cl::Kernel& k, const LevelSetPlan& plan, const cl::Buffer& positions,
                       const cl::Buffer& indices, const cl::Buffer* field,
                       const cl::Buffer* subset, const cl::Buffer* bins) {
  const LevelSetQuery& q = plan.query;
  cl_uint i = 0;
  k.setArg(i++, positions);
  k.setArg(i++, indices);
  // A null buffer argument reads as a null pointer in the kernel.
  if (field) k.setArg(i++, *field); else k.setArg(i++, sizeof(cl_mem), nullptr);
  if (subset) k.setArg(i++, *subset); else k.setArg(i++, sizeof(cl_mem), nullptr);
  if (bins) k.setArg(i++, *bins); else k.setArg(i++, sizeof(cl_mem), nullptr);
  k.setArg(i++, cl_uint(plan.items));
  k.setArg(i++, cl_uint(plan.chunk));
  k.setArg(i++, cl_uint(q.spacing.count));
  k.setArg(i++, q.direction.x());
  k.setArg(i++, q.direction.y());
  k.setArg(i++, q.direction.z());
  k.setArg(i++, q.spacing.first);
  k.setArg(i++, q.spacing.step);
  return i;
}

}  // namespace

size_t OpenClLevelSets::group_size(const cl::Kernel& kernel, size_t wanted) const {
  return std::min<size_t>(
      wanted, kernel.getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(context_->device()));
}

cl::NDRange OpenClLevelSets::padded(size_t work_items, const cl::Kernel& kernel,
                                    size_t wanted) const {
  const size_t g = group_size(kernel, wanted);
  return cl::NDRange((work_items + g - 1) / g * g);
}

OpenClLevelSets::OpenClLevelSets(std::shared_ptr<const OpenClContext> context)
    : context_(std::move(context)) {}

std::string OpenClLevelSets::name() const { return "opencl: " + context_->description(); }

LevelSets OpenClLevelSets::compute(const LevelSetQuery& query) const {
  const LevelSetPlan plan = plan_level_sets(query);
  if (plan.chunks == 0) return empty_level_sets(query.spacing);
  const Mesh& mesh = *query.mesh;
  const uint32_t levels = query.spacing.count;
  LevelSets out;
  try {
    const cl::Context& ctx = context_->context();
    cl::CommandQueue queue = context_->make_queue();
    const cl::Buffer positions =
        wrap(ctx, CL_MEM_READ_ONLY, mesh.position_data(), 3 * size_t(mesh.vertex_count()));
    const cl::Buffer indices =
        wrap(ctx, CL_MEM_READ_ONLY, mesh.index_data(), 3 * size_t(mesh.triangle_count()));
    cl::Buffer field, subset;
    if (query.use_field) field = wrap(ctx, CL_MEM_READ_ONLY, query.field.data(), query.field.size());
    if (!plan.subset().empty())
      subset = wrap(ctx, CL_MEM_READ_ONLY, plan.subset().data(), plan.subset().size());
    const cl::Buffer* field_arg = query.use_field ? &field : nullptr;
    const cl::Buffer* subset_arg = plan.subset().empty() ? nullptr : &subset;
    // Scratch for the passes, in host memory as well: the host allocator reuses it from
    // one call to the next, where fresh device allocations cost page faults every call.
    // Uninitialised: every entry is written before it is read.
    const size_t vertices = plan.use_bins ? mesh.vertex_count() : 0;
    const std::unique_ptr<uint32_t[]> scratch(
        new uint32_t[size_t(plan.table_entries()) + size_t(plan.items) + vertices]);
    uint32_t* const table_mem = scratch.get();
    uint32_t* const cut_mem = table_mem + plan.table_entries();
    cl::Buffer table = wrap(ctx, CL_MEM_READ_WRITE, table_mem, plan.table_entries());
    cl::Buffer cut = wrap(ctx, CL_MEM_READ_WRITE, cut_mem, plan.items);
    cl::Buffer bins;
    if (plan.use_bins) bins = wrap(ctx, CL_MEM_READ_WRITE, cut_mem + plan.items, vertices);
    const cl::Buffer* bins_arg = plan.use_bins ? &bins : nullptr;
    std::vector<uint32_t> totals(levels);
    cl::Buffer totals_buf = wrap(ctx, CL_MEM_WRITE_ONLY, totals.data(), totals.size());

    cl_uint arg = 0;
    if (plan.use_bins) {
      // Data-parallel over vertices: PoCL vectorises it across a work-group.
      cl::Kernel binning = context_->make_kernel(query.use_field ? "level_sets_bins_field"
                                                                 : "level_sets_bins_slices");
      arg = set_query_args(binning, plan, positions, indices, field_arg, subset_arg, nullptr);
      binning.setArg(arg++, cl_uint(vertices));
      binning.setArg(arg, bins);
      queue.enqueueNDRangeKernel(binning, cl::NullRange, padded(vertices, binning, 256),
                                 cl::NDRange(group_size(binning, 256)));
    }

    // Count and write: one work-item per work-group, each a serial loop over its chunk
    // (nothing to vectorise across work-items); PoCL spreads work-groups over cores.
    const cl::NDRange one(1);
    cl::Kernel count = context_->make_kernel("level_sets_count");
    arg = set_query_args(count, plan, positions, indices, field_arg, subset_arg, bins_arg);
    count.setArg(arg++, table);
    count.setArg(arg, cut);
    queue.enqueueNDRangeKernel(count, cl::NullRange, cl::NDRange(plan.chunks), one);

    cl::Kernel scan = context_->make_kernel("level_sets_scan");
    scan.setArg(0, cl_uint(plan.chunks));
    scan.setArg(1, cl_uint(levels));
    scan.setArg(2, table);
    scan.setArg(3, totals_buf);
    // Work-groups of several levels: there may be millions of levels.
    queue.enqueueNDRangeKernel(scan, cl::NullRange, padded(levels, scan, 64),
                               cl::NDRange(group_size(scan, 64)));
    void* mapped = queue.enqueueMapBuffer(totals_buf, CL_TRUE, CL_MAP_READ, 0,
                                          totals.size() * sizeof(uint32_t));
    set_level_offsets(query.spacing, totals, out);
    queue.enqueueUnmapMemObject(totals_buf, mapped);

    const uint32_t total = out.level_offsets.back();
    if (total > 0) {
      out.segments.resize(total);
      const cl::Buffer offsets =
          wrap(ctx, CL_MEM_READ_ONLY, out.level_offsets.data(), out.level_offsets.size());
      const cl::Buffer segments =
          wrap(ctx, CL_MEM_WRITE_ONLY, out.segments.data(), out.segments.size());
      cl::Kernel write = context_->make_kernel("level_sets_write");
      arg = set_query_args(write, plan, positions, indices, field_arg, subset_arg, bins_arg);
      write.setArg(arg++, table);
      write.setArg(arg++, cut);
      write.setArg(arg++, offsets);
      write.setArg(arg++, segments);
      queue.enqueueNDRangeKernel(write, cl::NullRange, cl::NDRange(plan.chunks), one);
      mapped = queue.enqueueMapBuffer(segments, CL_TRUE, CL_MAP_READ, 0,
                                      out.segments.size() * sizeof(LevelSegment));
      queue.enqueueUnmapMemObject(segments, mapped);
    }
    queue.finish();
  } catch (const cl::Error& e) {
    throw BackendError("OpenCL level sets on " + context_->description() + ": " +
                       describe_cl_error(e));
  }
  return out;
}

}  // namespace bodyskel
