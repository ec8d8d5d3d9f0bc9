// Synthetic body generation time (datasets_gen): parameters to a closed mesh with labels,
// at 100k, 1M and 5M triangles. The first iteration includes the resolution search (a
// pilot and up to three meshings), as every real call does.
#include "datasets_gen/synthetic_body.h"

#include <benchmark/benchmark.h>

namespace {

void BM_GenerateBody(benchmark::State& state) {
  const bodyskel::BodyParams body = bodyskel::random_body_params(3);
  bodyskel::GenOptions gen;
  gen.target_triangles = uint32_t(state.range(0));
  uint64_t triangles = 0;
  for (auto _ : state) {
    bodyskel::SyntheticBody b = bodyskel::generate_body(body, gen);
    triangles = b.mesh.triangle_count();
    benchmark::DoNotOptimize(b.mesh.positions.data());
  }
  state.counters["triangles"] = double(triangles);
  state.counters["tris_per_s"] = benchmark::Counter(double(triangles), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_GenerateBody)->Arg(100000)->Arg(1000000)->Arg(5000000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_GenerateBodyWithArtefacts(benchmark::State& state) {
  const bodyskel::BodyParams body = bodyskel::random_body_params(3);
  bodyskel::GenOptions gen;
  gen.target_triangles = uint32_t(state.range(0));
  gen.artefacts = bodyskel::Artefacts::all();
  for (auto _ : state) benchmark::DoNotOptimize(bodyskel::generate_body(body, gen).mesh.positions.data());
}
BENCHMARK(BM_GenerateBodyWithArtefacts)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
