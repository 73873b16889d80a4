// Nanoseconds per bubble-step of one forward-Euler step (one rate evaluation plus the update)
// for 1e3, 1e4 and 1e5 bubbles, on one thread and on all threads. Goal: at most 100 ns per
// bubble-step on one core, flat (within 1.5x) from 1e3 to 1e5. Run:
//   build/release/tests/froth_bench_step
#include <benchmark/benchmark.h>
#include <omp.h>

#include "dynamics/integrator.hpp"
#include "dynamics/rates.hpp"
#include "geometry/generate.hpp"

namespace {

// A froth in the middle of coarsening: Lloyd-relaxed, then 2000 steps (t = 20, ten
// curvature relaxation times 1/(Gamma sigma)) so that films carry their Laplace curvatures and
// pressures differ as in a run. Its |kappa d / 2| then has quantiles 50/90/99/99.9% of about
// 0.06/0.17/0.29/0.39, like coarsening runs (0.05-0.10/0.14-0.25/0.22-0.32/0.29-0.34 measured
// on final and demo snapshots): the share of films outside the arc series is realistic.
// (Prepared afresh for each benchmark: timing a copy of a cached froth measured 10% slower at
// 1e5, from where the copy's arrays land in memory.)
froth::Froth prepared(int64_t n) {
  froth::GenerateParams g;
  g.bubbles = n;
  g.lloyd = 4;
  froth::Froth f = froth::generate_froth(g);
  froth::ModelParams m;
  froth::RateEvaluator eval(m);
  froth::Rates r;
  froth::ForwardEuler euler;
  for (int k = 0; k < 2000; ++k) {
    eval.evaluate(f, r);
    euler.advance(f, r, eval, 0.01);
  }
  return f;
}

void BM_EulerStep(benchmark::State& state) {
  const int64_t n = state.range(0);
  const int threads = state.range(1) == 0 ? omp_get_num_procs() : static_cast<int>(state.range(1));
  omp_set_num_threads(threads);
  froth::Froth f = prepared(n);
  froth::ModelParams m;
  froth::RateEvaluator eval(m);
  froth::Rates r;
  froth::ForwardEuler euler;
  for (auto _ : state) {
    eval.evaluate(f, r);
    euler.advance(f, r, eval, 0.01);
  }
  state.counters["threads"] = threads;
  // kIsRate | kInvert turns "items" into seconds per item; items in units of 1e-9 give ns.
  state.counters["ns_per_bubble_step"] = benchmark::Counter(
      1e-9 * static_cast<double>(state.iterations()) * static_cast<double>(n),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_EulerStep)
    ->ArgsProduct({{1'000, 10'000, 100'000}, {1, 0}})
    ->ArgNames({"bubbles", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
