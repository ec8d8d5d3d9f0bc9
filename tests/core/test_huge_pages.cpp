#include "core/huge_pages.h"

#include <gtest/gtest.h>

namespace bodyskel {
namespace {

TEST(HugePages, MadviseModeAddsTheTunable) {
  EXPECT_EQ(huge_page_tunables(nullptr, ThpMode::Madvise), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(huge_page_tunables("", ThpMode::Madvise), "glibc.malloc.hugetlb=1");
}

TEST(HugePages, KeepsTheUsersOtherTunables) {
  EXPECT_EQ(huge_page_tunables("glibc.malloc.tcache_count=0", ThpMode::Madvise),
            "glibc.malloc.tcache_count=0:glibc.malloc.hugetlb=1");
}

TEST(HugePages, NoRestartOnceTheTunableIsSetEitherWay) {
  // By the restart itself (no loop), or by the user turning it off.
  EXPECT_EQ(huge_page_tunables("glibc.malloc.hugetlb=1", ThpMode::Madvise), std::nullopt);
  EXPECT_EQ(huge_page_tunables("glibc.malloc.arena_max=2:glibc.malloc.hugetlb=0", ThpMode::Madvise), std::nullopt);
}

TEST(HugePages, NoRestartWhereItCannotHelp) {
  // "always" gives large mappings huge pages already; "never" gives none to anyone.
  for (ThpMode mode : {ThpMode::Always, ThpMode::Never, ThpMode::Unknown})
    EXPECT_EQ(huge_page_tunables(nullptr, mode), std::nullopt);
}

}  // namespace
}  // namespace bodyskel
