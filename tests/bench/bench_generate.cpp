// Wall time of generate + validate (the full check, exact predicates included) for 1e4, 1e5
// and 1e6 bubbles. Goal: 1e6 bubbles in under 10 s. Run: build/release/tests/froth_bench
#include <benchmark/benchmark.h>

#include "geometry/generate.hpp"
#include "geometry/validate.hpp"

namespace {

void BM_Generate(benchmark::State& state) {
  froth::GenerateParams p;
  p.bubbles = state.range(0);
  for (auto _ : state) benchmark::DoNotOptimize(froth::generate_froth(p));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_Validate(benchmark::State& state) {
  froth::GenerateParams p;
  p.bubbles = state.range(0);
  const froth::Froth f = froth::generate_froth(p);
  for (auto _ : state) {
    const froth::ValidationReport r = froth::validate(f);
    if (!r.valid()) state.SkipWithError("generated froth is not valid");
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_GenerateAndValidate(benchmark::State& state) {
  froth::GenerateParams p;
  p.bubbles = state.range(0);
  for (auto _ : state) {
    const froth::Froth f = froth::generate_froth(p);
    const froth::ValidationReport r = froth::validate(f);
    if (!r.valid()) state.SkipWithError("generated froth is not valid");
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

}  // namespace

BENCHMARK(BM_Generate)->Arg(10'000)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Validate)->Arg(10'000)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GenerateAndValidate)->Arg(10'000)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK_MAIN();
