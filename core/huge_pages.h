// Transparent huge pages for the process's large arrays.
//
// A dense scan's arrays (positions, triangles, the vertex adjacency, the BVH, the level
// sets) are each touched once, fresh from the kernel, one 4 KiB page fault at a time. On
// the 2-core CI machine (a VM, where a fault is dear) that was 46k faults and a third of
// a 1M-triangle `bodyskel extract` (2026-12-25). With 2 MiB pages (13k faults) the
// process takes 0.71 -> 0.50 s at 1M (joints.json only; 1.37 -> 0.99 s with every output)
// and 3.49 -> 2.19 s at 5M, joints bit-identical, peak memory +4 %.
//
// Where the kernel gives huge pages only on request (THP mode "madvise", Debian's
// default), glibc's malloc (>= 2.35) requests them when GLIBC_TUNABLES holds
// glibc.malloc.hugetlb=1. Tunables are read once at start-up, so a program that wants
// them restarts itself with the variable set, before any other work (no thread, no
// OpenCL yet). A GLIBC_TUNABLES that names glibc.malloc.hugetlb already is left as it
// is: glibc.malloc.hugetlb=0 turns this off. Nor is a process restarted that runs with a
// library preloaded (LD_PRELOAD): a tool such as valgrind would lose it, and a malloc
// replacement does not read glibc's tunables.
#pragma once

#include <optional>
#include <string>

namespace bodyskel {

// The kernel's transparent-huge-page mode (/sys/kernel/mm/transparent_hugepage/enabled).
enum class ThpMode { Always, Madvise, Never, Unknown };

// Reads the mode; Unknown where the file is missing or unreadable (not Linux, a
// container without /sys).
ThpMode transparent_huge_page_mode();

// What the process runs with (environment values: nullptr where unset).
struct ProcessMemorySetup {
  const char* tunables = nullptr;  // GLIBC_TUNABLES
  const char* preload = nullptr;   // LD_PRELOAD
  ThpMode mode = ThpMode::Unknown;
};

// The GLIBC_TUNABLES value to restart with: the current tunables plus
// glibc.malloc.hugetlb=1 in madvise mode; nullopt when no restart helps or is wanted (the
// mode already gives huge pages, or none; glibc.malloc.hugetlb is set, by the user or by
// an earlier restart; a library is preloaded).
std::optional<std::string> huge_page_tunables(const ProcessMemorySetup& setup);

// Restarts this process (/proc/self/exe, the same argv) with huge_page_tunables set, when
// that returns a value and the C library is glibc; returns only when there is no restart
// (not needed, or exec failed: the run goes on with small pages).
void restart_with_huge_pages(char** argv);

}  // namespace bodyskel
