#include "core/huge_pages.h"

#include <gtest/gtest.h>

namespace bodyskel {
namespace {

ProcessMemorySetup madvise(const char* tunables = nullptr, const char* preload = nullptr) {
  return {tunables, preload, ThpMode::Madvise};
}

TEST(HugePages, MadviseModeAddsTheTunable) {
  EXPECT_EQ(huge_page_tunables(madvise()), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(huge_page_tunables(madvise("")), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(huge_page_tunables(madvise(nullptr, "")), "glibc.malloc.hugetlb=1");
}

TEST(HugePages, KeepsTheUsersOtherTunables) {
  EXPECT_EQ(huge_page_tunables(madvise("glibc.malloc.tcache_count=0")),
            "glibc.malloc.tcache_count=0:glibc.malloc.hugetlb=1");
}

TEST(HugePages, NoRestartOnceTheTunableIsSetEitherWay) {
  // By the restart itself (no loop), or by the user turning it off.
  EXPECT_EQ(huge_page_tunables(madvise("glibc.malloc.hugetlb=1")), std::nullopt);
  EXPECT_EQ(huge_page_tunables(madvise("glibc.malloc.arena_max=2:glibc.malloc.hugetlb=0")), std::nullopt);
}

TEST(HugePages, NoRestartWhereItCannotHelp) {
  // "always" gives large mappings huge pages already; "never" gives none to anyone.
  for (ThpMode mode : {ThpMode::Always, ThpMode::Never, ThpMode::Unknown})
    EXPECT_EQ(huge_page_tunables({nullptr, nullptr, mode}), std::nullopt);
}

TEST(HugePages, NoRestartUnderAPreloadedLibrary) {
  // valgrind's preload would be lost; a malloc replacement ignores glibc's tunables.
  EXPECT_EQ(huge_page_tunables(madvise(nullptr, "/usr/lib/x86_64-linux-gnu/libjemalloc.so.2")), std::nullopt);
}

}  // namespace
}  // namespace bodyskel
