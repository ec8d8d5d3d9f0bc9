// The third-party consumers the export tests check our files with: the Khronos glTF
// Validator (node + npm package gltf-validator under tests/export/node_modules) and assimp
// (Debian assimp-utils). scripts/setup.sh installs both; when one is missing the tests
// fail with a message saying so, they never skip.
#pragma once

#include <string>

namespace bodyskel::testing {

struct CommandResult {
  int exit_code = -1;   // -1: could not be run
  std::string output;   // stdout and stderr
};

// Runs a shell command line, capturing its output.
CommandResult run_command(const std::string& command);

// Empty if the tool is usable, else why not and what to run.
std::string gltf_validator_problem();
std::string assimp_problem();

// `node validate_gltf.js file`: the validator's JSON report and its exit code (0 = no
// errors, 1 = errors, 2 = could not validate).
CommandResult validate_gltf(const std::string& path);

// Shell-quotes a path.
std::string quoted(const std::string& path);

// A fresh, empty directory for one test's outputs, under the build directory.
std::string scratch_dir(const std::string& name);

}  // namespace bodyskel::testing
