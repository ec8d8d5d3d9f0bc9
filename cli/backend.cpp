#include "cli/backend.h"

#include <fmt/core.h>

#include <cstdio>

namespace bodyskel::cli {

void add_backend_option(CLI::App& cmd, std::string& backend) {
  cmd.add_option("--backend", backend,
                 fmt::format("Level-set backend (opencl: queries under {} triangles on its TBB twin)",
                             LevelSetEngineOptions{}.opencl_min_triangles))
      ->check(CLI::IsMember({"opencl", "tbb"}))
      ->capture_default_str();
}

std::unique_ptr<LevelSetEngine> make_engine(const std::string& backend) {
  return make_level_set_engine(backend == "tbb" ? Backend::Tbb : Backend::OpenCL,
                               [](const std::string& notice) { fmt::print(stderr, "bodyskel: {}\n", notice); });
}

}  // namespace bodyskel::cli
