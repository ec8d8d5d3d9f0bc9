// libFuzzer target: the OpenMesh path (OBJ, PLY, STL, OFF) with bodyskel's pre-checks.
// OpenMesh reads files, so each input goes to a temporary file; the first byte picks the
// format. Slower than the in-memory targets: give it more time.
#include "fuzz_common.h"
#include "io/openmesh_io.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

// bodyskel detaches OpenMesh's log streams from std::cerr once per process (to capture
// them); OpenMesh does not free the detached target, a one-time 48-byte leak inside
// libOpenMeshCore that is not a parser finding.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOpenMeshCore.so\n"; }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* kExt[4] = {".obj", ".ply", ".stl", ".off"};
  const std::string ext = kExt[data[0] % 4];
  static const std::string base =
      (std::filesystem::temp_directory_path() / ("bodyskel_fuzz_" + std::to_string(::getpid()))).string();
  const std::string path = base + ext;
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
  bodyskel::fuzz::run(data, size, [&](std::string_view) { return bodyskel::read_with_openmesh(path, ext); });
  std::remove(path.c_str());
  return 0;
}
