// bodyskel_bench's main: Google Benchmark's, after the restart with huge pages that the
// bodyskel executable makes too (core/huge_pages.h), so that the stage timings here are
// those of a real run.
#include "core/huge_pages.h"

#include <benchmark/benchmark.h>

int main(int argc, char** argv) {
  bodyskel::restart_with_huge_pages(argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
