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

std::optional<std::string> huge_page_tunables(const char* current, ThpMode mode) {
  if (mode != ThpMode::Madvise) return std::nullopt;
  constexpr const char* kTunable = "glibc.malloc.hugetlb";
  if (current && std::strstr(current, kTunable)) return std::nullopt;
  std::string value = current && *current ? std::string(current) + ":" : std::string();
  return value + kTunable + "=1";
}

void restart_with_huge_pages(char** argv) {
#ifdef __GLIBC__
  const std::optional<std::string> tunables =
      huge_page_tunables(std::getenv("GLIBC_TUNABLES"), transparent_huge_page_mode());
  if (!tunables || setenv("GLIBC_TUNABLES", tunables->c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Still here: exec failed. The variable stays set, so no child of ours tries again.
#else
  (void)argv;
#endif
}

}  // namespace bodyskel
