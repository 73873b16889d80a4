// The cost of one topological process as the froth grows (issue: local processes). A random
// froth of N bubbles has K films (K = min(1000, N / 10), spread over the froth) squeezed
// below rc; the timed part does the K T1s one after another through one TopologyEngine, as
// the processes of one step are done (one spatial index for all, undo records instead of
// copies), each followed by the local re-evaluation of the rates the run driver does
// (RateEvaluator::update); with indexed = 0 every local check scans the whole froth instead
// (what each check cost before the index; K = min(100, N / 10) there). Counters:
// us_per_process (goal: flat in N; it includes the index built once for the K processes,
// index_build_us / K of it, which a run builds once every hundred steps or so), update_us
// (the re-evaluation's part of it), done (processes that succeeded), and evaluate_us, the
// cost of one full rate evaluation at this N (what the driver paid after every process
// before the local re-evaluation). Run:
//   build/release/tests/froth_bench_process
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "dynamics/processes/topology.hpp"
#include "dynamics/rates.hpp"
#include "geometry/generate.hpp"

namespace {

struct Scene {
  froth::Froth froth;
  std::vector<int32_t> films;
};

Scene squeezed(int64_t n, int64_t most) {
  froth::GenerateParams g;
  g.bubbles = n;
  g.seed = 3;
  Scene s{froth::generate_froth(g), {}};
  froth::Froth& f = s.froth;
  const int32_t K = static_cast<int32_t>(std::min<int64_t>(most, n / 10));
  const int32_t E = f.num_films();
  for (int32_t k = 0; k < K; ++k) {
    const int32_t e = static_cast<int32_t>(static_cast<int64_t>(k) * E / K);
    const int32_t u = f.he_origin[2 * e], v = f.he_origin[2 * e + 1];
    const froth::Vec2 c = f.chord(2 * e), mid = f.pos(u) + 0.5 * c;
    const froth::Vec2 half = (0.0025 / froth::norm(c)) * c;
    const froth::Vec2 pu = f.box.wrap(mid - half), pv = f.box.wrap(mid + half);
    f.x[u] = pu.x;
    f.y[u] = pu.y;
    f.x[v] = pv.x;
    f.y[v] = pv.y;
    s.films.push_back(e);
  }
  return s;
}

void BM_ProcessCost(benchmark::State& state) {
  omp_set_num_threads(1);
  const bool indexed = state.range(1) != 0;
  const Scene s = squeezed(state.range(0), indexed ? 1000 : 100);
  froth::ModelParams m;
  int64_t done = 0, tried = 0;
  double seconds = 0.0, update_seconds = 0.0;
  std::vector<double> update_each, process_each;
  for (auto _ : state) {
    state.PauseTiming();
    froth::Froth f = s.froth;
    froth::TopologyEngine topo(m);
    froth::RateEvaluator eval(m);
    topo.listen(&eval);  // the layout follows the compaction of T2s
    froth::Rates rates;
    eval.evaluate(f, rates);
    std::vector<froth::TopoEvent> events;
    std::string why;
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    if (indexed) topo.begin_processes();
    for (int32_t e : s.films) {
      if (e >= f.num_films() || froth::norm(f.chord(2 * e)) >= m.rc) continue;  // gone in a T2
      ++tried;
      events.clear();
      const froth::EditLog& ch = topo.changes();
      const size_t v0 = ch.vertices.size();
      const auto p0 = std::chrono::steady_clock::now();
      done += topo.t1(f, e, 0.1, events, why);
      const auto u0 = std::chrono::steady_clock::now();
      process_each.push_back(1e6 * std::chrono::duration<double>(u0 - p0).count());
      eval.update(f, rates, ch.vertices, v0);
      const double us = std::chrono::duration<double>(std::chrono::steady_clock::now() - u0).count();
      update_seconds += us;
      update_each.push_back(1e6 * us);
    }
    topo.end_processes();
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  froth::Froth f = s.froth;
  {
    froth::LocalCheckIndex index;
    const auto b0 = std::chrono::steady_clock::now();
    index.build(f);
    state.counters["index_build_us"] =
        1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - b0).count();
  }
  froth::RateEvaluator eval(m);
  froth::Rates r;
  eval.evaluate(f, r);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 3; ++k) eval.evaluate(f, r);
  state.counters["evaluate_us"] =
      1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 3;
  state.counters["us_per_process"] = 1e6 * seconds / static_cast<double>(std::max<int64_t>(1, tried));
  state.counters["update_us"] = 1e6 * update_seconds / static_cast<double>(std::max<int64_t>(1, tried));
  std::sort(update_each.begin(), update_each.end());
  if (!update_each.empty()) {
    state.counters["update_median_us"] = update_each[update_each.size() / 2];
    state.counters["update_max_us"] = update_each.back();
    std::sort(process_each.begin(), process_each.end());
    state.counters["t1_median_us"] = process_each[process_each.size() / 2];
  }
  state.counters["done"] = static_cast<double>(done) / static_cast<double>(state.iterations());
  state.counters["tried"] = static_cast<double>(tried) / static_cast<double>(state.iterations());
}

}  // namespace

BENCHMARK(BM_ProcessCost)
    ->ArgsProduct({{1'000, 10'000, 100'000, 1'000'000}, {1}})
    ->ArgsProduct({{1'000, 10'000, 100'000}, {0}})
    ->ArgNames({"bubbles", "indexed"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_MAIN();
