#include "core/huge_pages.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>

namespace bodyskel {

ThpMode transparent_huge_page_mode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  if (!in || !std::getline(in, line)) return ThpMode::Unknown;
  // The active mode is the bracketed one: "always [madvise] never".
  if (line.find("[always]") != std::string::npos) return ThpMode::Always;
  if (line.find("[madvise]") != std::string::npos) return ThpMode::Madvise;
  if (line.find("[never]") != std::string::npos) return ThpMode::Never;
  return ThpMode::Unknown;
}

std::optional<std::string> huge_page_tunables(const ProcessMemorySetup& setup) {
  constexpr const char* kTunable = "glibc.malloc.hugetlb";
  if (setup.mode != ThpMode::Madvise || (setup.preload && *setup.preload) ||
      (setup.tunables && std::strstr(setup.tunables, kTunable)))
    return std::nullopt;
  std::string value = setup.tunables && *setup.tunables ? std::string(setup.tunables) + ":" : std::string();
  return value + kTunable + "=1";
}

void restart_with_huge_pages(char** argv) {
#ifdef __GLIBC__
  const std::optional<std::string> tunables =
      huge_page_tunables({std::getenv("GLIBC_TUNABLES"), std::getenv("LD_PRELOAD"), transparent_huge_page_mode()});
  if (!tunables || setenv("GLIBC_TUNABLES", tunables->c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Still here: exec failed. The variable stays set, so no child of ours tries again.
#else
  (void)argv;
#endif
}

}  // namespace bodyskel
