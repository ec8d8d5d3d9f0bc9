#include "host/opencl_context.h"

#include "bodyskel_kernels.h"
#include "core/error.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <mutex>
#include <vector>

namespace bodyskel {

namespace {

const char* cl_error_name(cl_int code) {
  switch (code) {
    case CL_DEVICE_NOT_FOUND: return "CL_DEVICE_NOT_FOUND";
    case CL_DEVICE_NOT_AVAILABLE: return "CL_DEVICE_NOT_AVAILABLE";
    case CL_COMPILER_NOT_AVAILABLE: return "CL_COMPILER_NOT_AVAILABLE";
    case CL_MEM_OBJECT_ALLOCATION_FAILURE: return "CL_MEM_OBJECT_ALLOCATION_FAILURE";
    case CL_OUT_OF_RESOURCES: return "CL_OUT_OF_RESOURCES";
    case CL_OUT_OF_HOST_MEMORY: return "CL_OUT_OF_HOST_MEMORY";
    case CL_BUILD_PROGRAM_FAILURE: return "CL_BUILD_PROGRAM_FAILURE";
    case CL_MAP_FAILURE: return "CL_MAP_FAILURE";
    case CL_INVALID_VALUE: return "CL_INVALID_VALUE";
    case CL_INVALID_DEVICE: return "CL_INVALID_DEVICE";
    case CL_INVALID_BUFFER_SIZE: return "CL_INVALID_BUFFER_SIZE";
    case CL_INVALID_HOST_PTR: return "CL_INVALID_HOST_PTR";
    case CL_INVALID_MEM_OBJECT: return "CL_INVALID_MEM_OBJECT";
    case CL_INVALID_BUILD_OPTIONS: return "CL_INVALID_BUILD_OPTIONS";
    case CL_INVALID_KERNEL_NAME: return "CL_INVALID_KERNEL_NAME";
    case CL_INVALID_KERNEL_ARGS: return "CL_INVALID_KERNEL_ARGS";
    case CL_INVALID_ARG_INDEX: return "CL_INVALID_ARG_INDEX";
    case CL_INVALID_ARG_SIZE: return "CL_INVALID_ARG_SIZE";
    case CL_INVALID_WORK_GROUP_SIZE: return "CL_INVALID_WORK_GROUP_SIZE";
    case CL_INVALID_GLOBAL_WORK_SIZE: return "CL_INVALID_GLOBAL_WORK_SIZE";
    case CL_PLATFORM_NOT_FOUND_KHR: return "CL_PLATFORM_NOT_FOUND_KHR";
    default: return "OpenCL error";
  }
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

struct Candidate {
  cl::Platform platform;
  cl::Device device;
  std::string label;  // "<platform> <device>"
  bool cpu = false;
};

std::vector<Candidate> list_devices() {
  std::vector<cl::Platform> platforms;
  try {
    cl::Platform::get(&platforms);
  } catch (const cl::Error&) {
    platforms.clear();  // the ICD loader reports "no platform" as an error
  }
  if (platforms.empty())
    throw BackendError(
        "OpenCL: no platform found (install an OpenCL driver, e.g. Debian's "
        "pocl-opencl-icd, or use the TBB backend)");
  std::vector<Candidate> out;
  for (const cl::Platform& p : platforms) {
    std::vector<cl::Device> devices;
    try {
      p.getDevices(CL_DEVICE_TYPE_ALL, &devices);
    } catch (const cl::Error&) {
      continue;  // a platform without devices answers CL_DEVICE_NOT_FOUND
    }
    for (const cl::Device& d : devices)
      out.push_back({p, d, p.getInfo<CL_PLATFORM_NAME>() + " " + d.getInfo<CL_DEVICE_NAME>(),
                     (d.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_CPU) != 0});
  }
  if (out.empty()) throw BackendError("OpenCL: the installed platforms have no devices");
  return out;
}

Candidate pick_device(const OpenClOptions& options) {
  const std::vector<Candidate> all = list_devices();
  std::string wanted = options.device;
  if (wanted.empty())
    if (const char* env = std::getenv("BODYSKEL_OPENCL_DEVICE")) wanted = env;
  if (!wanted.empty()) {
    for (const Candidate& c : all)
      if (lower(c.label).find(lower(wanted)) != std::string::npos) return c;
    std::string names;
    for (const Candidate& c : all) names += (names.empty() ? "" : "; ") + c.label;
    throw BackendError("OpenCL: no device matches \"" + wanted +
                       "\" (BODYSKEL_OPENCL_DEVICE); available: " + names);
  }
  for (const Candidate& c : all)
    if (c.cpu) return c;
  return all.front();
}

}  // namespace

std::string describe_cl_error(const cl::Error& error) {
  return std::string(error.what()) + ": " + cl_error_name(error.err()) + " (" +
         std::to_string(error.err()) + ")";
}

OpenClContext::OpenClContext(const OpenClOptions& options) {
  const Candidate chosen = pick_device(options);
  device_ = chosen.device;
  description_ = device_.getInfo<CL_DEVICE_NAME>() + " (" +
                 chosen.platform.getInfo<CL_PLATFORM_NAME>() + ")";
  build_options_ = "-cl-std=CL1.2";
  if (device_.getInfo<CL_DEVICE_SINGLE_FP_CONFIG>() & CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT)
    build_options_ += " -cl-fp32-correctly-rounded-divide-sqrt";
  try {
    context_ = cl::Context(device_);
    program_ = cl::Program(context_, std::string(kernels::kProgramSource));
  } catch (const cl::Error& e) {
    throw BackendError("OpenCL: cannot set up " + description_ + ": " + describe_cl_error(e));
  }
  try {
    program_.build(std::vector<cl::Device>{device_}, build_options_.c_str());
  } catch (const cl::Error& e) {
    std::string log;
    try {
      log = program_.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device_);
    } catch (const cl::Error&) {
      log = "(no build log)";
    }
    throw BackendError("OpenCL: building the kernels for " + description_ + " with \"" +
                       build_options_ + "\" failed: " + describe_cl_error(e) +
                       "\nbuild log:\n" + log);
  }
}

std::shared_ptr<const OpenClContext> OpenClContext::shared() {
  // Never destroyed: releasing OpenCL objects from static destructors can race the
  // driver's own teardown at exit.
  static std::mutex* mutex = new std::mutex;
  static std::shared_ptr<const OpenClContext>* instance = nullptr;
  static std::string* failure = nullptr;
  std::lock_guard<std::mutex> lock(*mutex);
  if (instance) return *instance;
  if (failure) throw BackendError(*failure);
  try {
    instance = new std::shared_ptr<const OpenClContext>(std::make_shared<OpenClContext>());
  } catch (const BackendError& e) {
    failure = new std::string(e.what());
    throw;
  }
  return *instance;
}

cl::Kernel OpenClContext::make_kernel(const char* name) const {
  try {
    return cl::Kernel(program_, name);
  } catch (const cl::Error& e) {
    throw BackendError(std::string("OpenCL: kernel ") + name + ": " + describe_cl_error(e));
  }
}

cl::CommandQueue OpenClContext::make_queue() const {
  try {
    return cl::CommandQueue(context_, device_);
  } catch (const cl::Error& e) {
    throw BackendError("OpenCL: command queue on " + description_ + ": " + describe_cl_error(e));
  }
}

}  // namespace bodyskel
