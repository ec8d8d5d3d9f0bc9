// --backend, which `extract` and `batch` share: the option, and the engine it names.
#pragma once

#include "algo/level_sets.h"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace bodyskel::cli {

// Adds --backend opencl|tbb to `cmd`, stored in `backend` (its default shown).
void add_backend_option(CLI::App& cmd, std::string& backend);

// The engine `backend` names, as bodyskel runs it (make_level_set_engine): where OpenCL
// cannot start, TBB with a one-line notice on stderr.
std::unique_ptr<LevelSetEngine> make_engine(const std::string& backend);

}  // namespace bodyskel::cli
