// The OpenCL device and the one built bodyskel program (every kernels/*.cl, embedded at
// build time), shared by all OpenCL stages of a process.
//
// Device choice: OpenClOptions::device, else the environment variable
// BODYSKEL_OPENCL_DEVICE, else the first CPU device (PoCL on the target machines: the
// method is tuned for a few CPU cores and zero-copy host memory), else the first device
// of any type. The text is matched case-insensitively against "<platform> <device>".
//
// Build options: "-cl-std=CL1.2", plus "-cl-fp32-correctly-rounded-divide-sqrt" where the
// device supports it (so edge points match the C++ twin closely). Nothing that allows
// contraction or finite-only math (-cl-mad-enable, -cl-fast-relaxed-math,
// -cl-finite-math-only): the kernels must make the same cut decisions as the twin and
// must see +inf field values. The kernel source turns FP_CONTRACT off itself.
//
// PoCL caches compiled programs on disk (POCL_CACHE_DIR, default ~/.cache/pocl): a cold
// build costs about a second, a cached one a few milliseconds. The tests point it at
// <build>/pocl-cache. PoCL hangs in a forked child once OpenCL was used: do not fork.
//
// Thread safety: a context is immutable after construction. OpenCL API calls are
// thread-safe except setting arguments of one kernel object, so every launch creates its
// own cl::Kernel objects and command queue (make_kernel(), make_queue()).
#pragma once

#include <CL/opencl.hpp>

#include <memory>
#include <string>

namespace bodyskel {

struct OpenClOptions {
  // Substring of "<platform name> <device name>" (any case) naming the device to use;
  // empty: BODYSKEL_OPENCL_DEVICE if set, else prefer a CPU device. Default empty.
  std::string device;
};

class OpenClContext {
 public:
  // Picks the device and builds the program. Throws BackendError when there is no
  // platform or no (matching) device, or when the build fails (message has the log).
  explicit OpenClContext(const OpenClOptions& options = {});

  // The process-wide context with default options, created on first use; later calls,
  // from any thread, get the same one. A failure is remembered and rethrown (as
  // BackendError) without retrying, so a process without OpenCL pays for it once.
  static std::shared_ptr<const OpenClContext> shared();

  const cl::Context& context() const { return context_; }
  const cl::Device& device() const { return device_; }
  const cl::Program& program() const { return program_; }
  // "<device name> (<platform name>)"
  const std::string& description() const { return description_; }
  const std::string& build_options() const { return build_options_; }

  // A fresh kernel object / in-order queue, for one caller's exclusive use.
  cl::Kernel make_kernel(const char* name) const;
  cl::CommandQueue make_queue() const;

 private:
  cl::Context context_;
  cl::Device device_;
  cl::Program program_;
  std::string description_;
  std::string build_options_;
};

// "clEnqueueNDRangeKernel: CL_OUT_OF_RESOURCES (-5)" for an error of the C++ bindings.
std::string describe_cl_error(const cl::Error& error);

}  // namespace bodyskel
