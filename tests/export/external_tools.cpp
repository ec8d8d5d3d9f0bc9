#include "external_tools.h"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <sys/wait.h>

namespace bodyskel::testing {

namespace fs = std::filesystem;

namespace {
const std::string kExportTests = std::string(BODYSKEL_SOURCE_DIR) + "/tests/export";
}

std::string quoted(const std::string& path) {
  std::string q = "'";
  for (char c : path) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

CommandResult run_command(const std::string& command) {
  CommandResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t got;
  while ((got = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), got);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string gltf_validator_problem() {
  if (run_command("node --version").exit_code != 0)
    return "node (Node.js) is not on PATH: run scripts/setup.sh (Debian package nodejs)";
  if (!fs::exists(kExportTests + "/node_modules/gltf-validator/package.json"))
    return "the npm package gltf-validator is not installed in " + kExportTests +
           "/node_modules: run scripts/setup.sh (npm ci --prefix tests/export)";
  return {};
}

std::string assimp_problem() {
  if (run_command("assimp version").exit_code != 0)
    return "the assimp command line tool is missing: run scripts/setup.sh (Debian package assimp-utils)";
  return {};
}

CommandResult validate_gltf(const std::string& path) {
  return run_command("node " + quoted(kExportTests + "/validate_gltf.js") + " " + quoted(path));
}

std::string scratch_dir(const std::string& name) {
  // Per process: ctest -j runs the tests of this executable side by side, and one test's
  // remove_all must not wipe another's files.
  const fs::path dir = fs::path(BODYSKEL_BINARY_DIR) / "test_export_out" / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

}  // namespace bodyskel::testing
