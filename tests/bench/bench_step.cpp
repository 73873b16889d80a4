// Nanoseconds per bubble-step of one forward-Euler step (one rate evaluation plus the update)
// for 1e3, 1e4 and 1e5 bubbles, on one thread and on all threads. Goal: at most 100 ns per
// bubble-step on one core, flat (within 1.5x) from 1e3 to 1e5. Run:
//   build/release/tests/froth_bench_step
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "dynamics/film_pass.hpp"
#include "dynamics/integrate/euler.hpp"
#include "dynamics/processes/contact.hpp"
#include "dynamics/rates.hpp"
#include "dynamics/run/run.hpp"
#include "geometry/generate.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/validate.hpp"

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

// The same step with the contact screen on, as runs have it (contact.hpp): the curvature
// envelopes checked in the film pass, the vertex paths accumulated in the update, and the
// screen's update after each evaluation (bubbles whose budget ran out checked again). The
// full check of the froth (after a topological process) is done once before timing and
// reported apart as full_check_us. Goal: at most 5% above BM_EulerStep.
// Contacts the screen finds are counted (counter contacts_per_step), not handled: a run would
// take the step back and do a process; 2000 steps of a generated 1e6-bubble froth without the
// screen, or a run's own froth, can hold one, and one bubble's extra checks do not show in
// the time.
void time_steps(benchmark::State& state, froth::Froth f, int threads, int parts) {
  omp_set_num_threads(threads);
  const int64_t n = f.num_bubbles();
  froth::ModelParams m;
  froth::RateEvaluator eval(m);
  froth::Rates r;
  froth::ForwardEuler euler;
  froth::ContactScreen screen;
  // parts: 1 envelopes in the film pass, 2 vertex paths in the update, 4 screen updates; 7 is
  // what runs do, 0 the plain step, the others show where the cost goes.
  eval.set_envelope(&screen.envelope_center(), screen.envelope_width());
  euler.set_motion(&screen.motion());
  froth::Contact c;
  eval.evaluate(f, r);
  const auto t0 = std::chrono::steady_clock::now();
  screen.update(f, eval, c);
  int64_t contacts = 0;
  const double full_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  const int64_t checks0 = screen.stats().bubble_checks;
  if (!(parts & 1)) eval.set_envelope(nullptr, 0.0);
  if (!(parts & 2)) euler.set_motion(nullptr);
  for (auto _ : state) {
    eval.evaluate(f, r);
    if ((parts & 4) && screen.update(f, eval, c)) ++contacts;
    euler.advance(f, r, eval, 0.01);
  }
  state.counters["threads"] = threads;
  state.counters["contacts_per_step"] = static_cast<double>(contacts) / static_cast<double>(state.iterations());
  state.counters["full_check_us"] = full_us;
  state.counters["bubble_checks_per_step"] =
      static_cast<double>(screen.stats().bubble_checks - checks0) / static_cast<double>(state.iterations());
  state.counters["ns_per_bubble_step"] = benchmark::Counter(
      1e-9 * static_cast<double>(state.iterations()) * static_cast<double>(n),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

int threads_of(int64_t arg) { return arg == 0 ? omp_get_num_procs() : static_cast<int>(arg); }

// One froth's stepping as runs have it (the contact screen on: contacts counted, not
// handled) or the plain step.
struct Stepper {
  froth::RateEvaluator eval{froth::ModelParams{}};
  froth::Rates r;
  froth::ForwardEuler euler;
  froth::ContactScreen screen;
  froth::Contact c;
  bool screened = false;
  int64_t contacts = 0;
  void start(const froth::Froth& f, bool with_screen) {
    screened = with_screen;
    if (screened) {
      eval.set_envelope(&screen.envelope_center(), screen.envelope_width());
      euler.set_motion(&screen.motion());
    }
    eval.evaluate(f, r);
    if (screened) screen.update(f, eval, c);
  }
  void step(froth::Froth& f) {
    eval.evaluate(f, r);
    if (screened && screen.update(f, eval, c)) ++contacts;
    euler.advance(f, r, eval, 0.01);
  }
};

// Froths stepped in alternating blocks within each benchmark iteration, so that all see the
// same machine (this VM's speed drifts by tens of percent over minutes): before each block
// `before(i)`, then blocks[i] calls of step(i). Returns each froth's seconds per step.
template <class Before, class Step>
std::vector<double> alternating_seconds(benchmark::State& state, const std::vector<int64_t>& blocks, Before before,
                                        Step step) {
  const size_t froths = blocks.size();
  std::vector<double> t(froths, 0.0);
  int64_t turns = 0;
  for (auto _ : state) {
    for (size_t i = 0; i < froths; ++i) {
      before(static_cast<int>(i));
      const auto a = std::chrono::steady_clock::now();
      for (int64_t k = 0; k < blocks[i]; ++k) step(static_cast<int>(i));
      t[i] += std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    }
    ++turns;
  }
  for (size_t i = 0; i < froths; ++i) t[i] /= static_cast<double>(std::max<int64_t>(1, turns * blocks[i]));
  return t;
}
// The same with blocks of `block` steps for all froths.
template <class Before, class Step>
std::vector<double> alternating_seconds(benchmark::State& state, int froths, int block, Before before, Step step) {
  return alternating_seconds(state, std::vector<int64_t>(froths, block), before, step);
}

void step_benchmark(benchmark::State& state, int parts) {
  time_steps(state, prepared(state.range(0)), threads_of(state.range(1)), parts);
}

// simd = 0: the film pass's scalar reference instead of its vectorised code (film_pass.hpp).
void BM_EulerStep(benchmark::State& state) {
  froth::film_pass::set_simd(state.range(2) != 0);
  step_benchmark(state, 0);
  froth::film_pass::set_simd(true);
  state.SetLabel(state.range(2) ? froth::film_pass::target_name() : "scalar");
}
void BM_EulerStepWithContacts(benchmark::State& state) {
  step_benchmark(state, static_cast<int>(state.range(2)));
}

// The contact screen's cost as a ratio, robust to a machine whose speed drifts (this VM's does,
// by 30% over minutes): the plain step and the screened step on two froths prepared alike,
// timed in alternating blocks of 10 steps within one benchmark iteration, so that both see the
// same machine. Counters: plain_ns and screened_ns per bubble-step, overhead_percent.
void BM_ContactOverhead(benchmark::State& state) {
  const int64_t n = state.range(0);
  omp_set_num_threads(1);
  froth::Froth f[2] = {prepared(n), prepared(n)};
  Stepper run[2];
  run[0].start(f[0], false);
  run[1].start(f[1], true);
  const std::vector<double> t =
      alternating_seconds(state, 2, 10, [](int) {}, [&](int i) { run[i].step(f[i]); });
  if (run[1].contacts > 0) state.SkipWithError("contact in the benchmark froth");
  state.counters["plain_ns"] = t[0] * 1e9 / static_cast<double>(n);
  state.counters["screened_ns"] = t[1] * 1e9 / static_cast<double>(n);
  state.counters["overhead_percent"] = 100.0 * (t[1] / t[0] - 1.0);
}

// What imposed shear costs a run (MODEL.md §8; issue: within 10% of the unsheared run): two
// froths prepared alike, one run unsheared and one at Ca = rate sqrt(A0) / (gamma sigma) =
// 0.01, the reference model (gas diffusion on), forward Euler at 0.01 on one thread with the
// contact screen, the whole run loop (froth::run: the flow, the screen's rechecks of the
// paths it lengthens, T1s and T2s as they come), advanced in alternating blocks of 500 steps
// within each iteration so that both see the same machine. Each block ends with the run's
// end-of-run validation, outside the stages counted in step_us (evaluate, contacts,
// processes, step); total_us counts it too. Counters per step: plain_step_us, sheared_step_us,
// step_overhead_percent, and the same for the totals.
class NoOutputs : public froth::RunObserver {
 public:
  void row(const froth::SeriesRow&) override {}
  void snapshot(const froth::Froth&, int64_t) override {}
  void checkpoint(const froth::Froth&, const froth::RunState&) override {}
  void event(const froth::TopoEvent&, const froth::SeriesRow&) override {}
  void failure(const froth::Froth&, const std::string& m) override { failed = m; }
  std::string failed;
};
void BM_ShearOverhead(benchmark::State& state) {
  const int64_t n = state.range(0);
  constexpr int64_t kBlock = 500;
  froth::Froth f[2] = {prepared(n), prepared(n)};
  froth::ModelParams m[2];
  m[1].shear.rate = 0.01 * m[1].gamma * m[1].sigma / std::sqrt(f[1].box.area() / static_cast<double>(n));
  froth::RunParams p;
  p.threads = 1;
  p.t_tilde_end = 0.0;
  p.stop_bubbles = 0;
  p.series_interval = 1e9;  // a row at the start only
  p.checkpoint_steps = 0;
  p.checkpoint_seconds = 0.0;
  p.validate_steps = 0;
  froth::RunState s[2];
  NoOutputs obs[2];
  double step_s[2] = {0.0, 0.0}, total_s[2] = {0.0, 0.0}, stage_s[2][froth::RunResult::kStages] = {};
  int64_t checks[2] = {0, 0};
  int64_t steps = 0;
  for (auto _ : state) {
    for (int i = 0; i < 2; ++i) {
      p.max_steps = s[i].step + kBlock;
      const auto a = std::chrono::steady_clock::now();
      const froth::RunResult r = froth::run(f[i], m[i], p, s[i], obs[i]);
      total_s[i] += std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
      if (r.end != froth::RunEnd::Finished) {
        state.SkipWithError((r.reason + " " + obs[i].failed).c_str());
        return;
      }
      for (int k = 0; k < froth::RunResult::kStages; ++k) {
        if (k != static_cast<int>(froth::Stage::Outputs)) step_s[i] += r.stage_seconds[k];
        stage_s[i][k] += r.stage_seconds[k];
      }
      checks[i] += r.contact_bubble_checks;
    }
    steps += kBlock;
  }
  const double per = 1e6 / static_cast<double>(std::max<int64_t>(1, steps));
  state.counters["plain_step_us"] = step_s[0] * per;
  state.counters["sheared_step_us"] = step_s[1] * per;
  state.counters["step_overhead_percent"] = 100.0 * (step_s[1] / step_s[0] - 1.0);
  state.counters["plain_total_us"] = total_s[0] * per;
  state.counters["sheared_total_us"] = total_s[1] * per;
  state.counters["total_overhead_percent"] = 100.0 * (total_s[1] / total_s[0] - 1.0);
  state.counters["strain"] = f[1].strain;
  // Where the difference goes: each stage's microseconds per step more under shear, and the
  // bubbles the contact screen checked again per step.
  for (int k = 0; k < froth::RunResult::kStages; ++k)
    state.counters[std::string("extra_us_") + froth::kStageNames[k]] = (stage_s[1][k] - stage_s[0][k]) * per;
  state.counters["plain_rechecks"] = static_cast<double>(checks[0]) / static_cast<double>(std::max<int64_t>(1, steps));
  state.counters["sheared_rechecks"] = static_cast<double>(checks[1]) / static_cast<double>(std::max<int64_t>(1, steps));
}

// The froth with its vertices and films numbered again in the order a walk of the bubble
// boundaries (bubbles in index order) first meets them, as generated froths are numbered;
// films keep their orientation, bubbles their order. Every per-element rate is the same bits
// (each is summed in slot or boundary order, which this keeps); only the block totals of the
// series are summed in another order.
froth::Froth renumbered(const froth::Froth& f) {
  const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
  std::vector<int32_t> pv(V, -1), pe(E, -1);
  int32_t nv = 0, ne = 0;
  for (int32_t b = 0; b < F; ++b) {
    const int32_t start = f.bubble_he[b];
    int32_t k = start;
    do {
      if (pv[f.he_origin[k]] < 0) pv[f.he_origin[k]] = nv++;
      if (pe[froth::Froth::film_of(k)] < 0) pe[froth::Froth::film_of(k)] = ne++;
      k = f.he_next[k];
    } while (k != start);
  }
  auto he = [&](int32_t k) { return 2 * pe[k >> 1] + (k & 1); };
  froth::Froth g = f;
  for (int32_t v = 0; v < V; ++v) {
    g.x[pv[v]] = f.x[v];
    g.y[pv[v]] = f.y[v];
    for (int j = 0; j < 3; ++j) g.vertex_he[3 * pv[v] + j] = he(f.vertex_he[3 * v + j]);
  }
  for (int32_t k = 0; k < 2 * E; ++k) {
    g.he_origin[he(k)] = pv[f.he_origin[k]];
    g.he_next[he(k)] = he(f.he_next[k]);
    g.he_bubble[he(k)] = f.he_bubble[k];
  }
  for (int32_t e = 0; e < E; ++e) {
    g.kappa[pe[e]] = f.kappa[e];
    g.film_fresh_until[pe[e]] = f.film_fresh_until[e];
  }
  for (int32_t b = 0; b < F; ++b) g.bubble_he[b] = he(f.bubble_he[b]);
  return g;
}

// FROTH_BENCH_SNAPSHOT, or null after marking the benchmark skipped.
const char* snapshot_path(benchmark::State& state) {
  const char* path = std::getenv("FROTH_BENCH_SNAPSHOT");
  if (path && *path) return path;
  state.SkipWithError("set FROTH_BENCH_SNAPSHOT to a snapshot");
  for (auto _ : state) {
  }
  return nullptr;
}

// The step as a run has it (contact screen on, parts 7) on the froth of a snapshot named by
// FROTH_BENCH_SNAPSHOT (a run's final.h5 or checkpoint.h5), against BM_EulerStepWithContacts
// on a generated froth of the same size: what the run's own froth costs (its numbering after
// many processes, its films); renumbered:1 the same froth numbered as a generated one is
// (renumbered() above), to tell the numbering from the shapes. Skipped without the variable.
void BM_EulerStepOnSnapshot(benchmark::State& state) {
  const char* path = snapshot_path(state);
  if (!path) return;
  froth::Froth f = froth::read_snapshot(path);
  if (state.range(1)) {
    froth::Froth g = renumbered(f);
    // The same froth: valid (structure only: the exact checks take a minute at 1e6), and
    // each bubble's area the same bits.
    froth::ValidateOptions o;
    o.exact = false;
    if (!froth::validate(g, o).valid()) state.SkipWithError("renumbered froth is not valid");
    for (int32_t b = 0; b < f.num_bubbles(); ++b)
      if (froth::bubble_area(g, b) != froth::bubble_area(f, b)) {
        state.SkipWithError("renumbered froth has other areas");
        break;
      }
    f = std::move(g);
  }
  time_steps(state, std::move(f), threads_of(state.range(0)), 7);
}

// The snapshot's froth as it is, renumbered, and a generated froth of as many bubbles
// (prepared() above), stepped in alternating blocks of 5 steps within one iteration (as
// BM_ContactOverhead does: this VM's speed drifts by tens of percent), contact screen on.
// Counters: ns per bubble-step of each, and the ratios to the generated froth.
void BM_SnapshotAgainstGenerated(benchmark::State& state) {
  const char* path = snapshot_path(state);
  if (!path) return;
  omp_set_num_threads(threads_of(state.range(0)));
  constexpr int K = 3;
  froth::Froth f[K] = {froth::read_snapshot(path), {}, {}};
  f[1] = renumbered(f[0]);
  f[2] = prepared(f[0].num_bubbles());
  Stepper run[K];
  for (int i = 0; i < K; ++i) run[i].start(f[i], true);
  const std::vector<double> t =
      alternating_seconds(state, K, 5, [](int) {}, [&](int i) { run[i].step(f[i]); });
  const char* names[K] = {"snapshot_ns", "renumbered_ns", "generated_ns"};
  for (int i = 0; i < K; ++i) state.counters[names[i]] = t[i] * 1e9 / static_cast<double>(f[i].num_bubbles());
  state.counters["snapshot_over_generated"] = t[0] / t[2];
  state.counters["renumbered_over_generated"] = t[1] / t[2];
}

// Two threads against one (the goal: at least 1.7x at 1e5 and 1e6): two copies of
// the same generated froth, one stepped on one thread and the other on all the machine's
// threads, in alternating blocks of 5 steps within one process, because this VM's speed
// drifts by tens of percent between runs (separate BM_EulerStep runs of one thread and two
// minutes apart gave ratios from 1.3x to 2.4x). The plain step, as BM_EulerStep.
void BM_ThreadScaling(benchmark::State& state) {
  const int threads[2] = {1, omp_get_num_procs()};
  froth::Froth f[2] = {prepared(state.range(0)), {}};
  f[1] = f[0];
  Stepper run[2];
  for (int i = 0; i < 2; ++i) run[i].start(f[i], false);
  const std::vector<double> t = alternating_seconds(
      state, 2, 5, [&](int i) { omp_set_num_threads(threads[i]); }, [&](int i) { run[i].step(f[i]); });
  const double n = static_cast<double>(f[0].num_bubbles());
  state.counters["one_thread_ns"] = t[0] * 1e9 / n;
  state.counters["all_threads_ns"] = t[1] * 1e9 / n;
  state.counters["threads"] = threads[1];
  state.counters["speedup"] = t[0] / t[1];
  // The trajectory does not depend on the thread count (rates.hpp): the two copies agree.
  if (f[0].x != f[1].x || f[0].kappa != f[1].kappa || f[0].gas != f[1].gas)
    state.SkipWithError("one thread and many stepped the froth differently");
}

// How the step's cost grows with the froth (the goal: at most 1.3x from 1e3 to 1e6
// bubbles, one thread): generated froths of 1e3, 1e4, 1e5 and 1e6 bubbles, prepared alike,
// stepped in turn within one process, each for about 5e6 bubble-steps a turn (5000 steps of
// 1e3, 5 of 1e6), because this VM's speed drifts by tens of percent between runs (separate
// BM_EulerStep runs gave 1.2x to 2.1x for the same code). The plain step, as BM_EulerStep.
// Counters: ns per bubble-step of each size, and each against 1e3.
void BM_SizeScaling(benchmark::State& state) {
  omp_set_num_threads(threads_of(state.range(0)));
  constexpr int K = 4;
  const int64_t sizes[K] = {1'000, 10'000, 100'000, 1'000'000};
  froth::Froth f[K];
  Stepper run[K];
  for (int i = 0; i < K; ++i) {
    f[i] = prepared(sizes[i]);
    run[i].start(f[i], false);
  }
  std::vector<int64_t> blocks(K);
  for (int i = 0; i < K; ++i) blocks[i] = 5'000'000 / f[i].num_bubbles();
  const std::vector<double> t =
      alternating_seconds(state, blocks, [](int) {}, [&](int i) { run[i].step(f[i]); });
  const char* names[K] = {"ns_1e3", "ns_1e4", "ns_1e5", "ns_1e6"};
  double ns[K];
  for (int i = 0; i < K; ++i) {
    ns[i] = t[i] * 1e9 / static_cast<double>(f[i].num_bubbles());
    state.counters[names[i]] = ns[i];
  }
  state.counters["1e4_over_1e3"] = ns[1] / ns[0];
  state.counters["1e5_over_1e3"] = ns[2] / ns[0];
  state.counters["1e6_over_1e3"] = ns[3] / ns[0];
  state.counters["threads"] = threads_of(state.range(0));
}

}  // namespace

BENCHMARK(BM_SizeScaling)->Arg(1)->Arg(0)->ArgName("threads")->UseRealTime()->MinTime(30.0)->Unit(benchmark::kSecond);
BENCHMARK(BM_ThreadScaling)->Arg(1'000)->Arg(1'500)->Arg(2'000)->Arg(3'000)->Arg(4'000)->Arg(10'000)->Arg(100'000)->Arg(1'000'000)->ArgName("bubbles")->UseRealTime()->MinTime(10.0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SnapshotAgainstGenerated)->Arg(0)->Arg(1)->ArgName("threads")->UseRealTime()->MinTime(20.0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EulerStepOnSnapshot)
    ->ArgsProduct({{1, 0}, {0, 1}})
    ->ArgNames({"threads", "renumbered"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ShearOverhead)->Arg(1'000)->Arg(10'000)->ArgName("bubbles")->UseRealTime()->MinTime(20.0)->Unit(benchmark::kSecond);
BENCHMARK(BM_ContactOverhead)->Arg(1'000)->Arg(10'000)->Arg(100'000)->ArgName("bubbles")->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_EulerStepWithContacts)
    ->ArgsProduct({{1'000, 10'000, 100'000, 1'000'000}, {1, 0}, {7}})
    ->ArgsProduct({{1'000, 100'000}, {1}, {1, 2}})
    ->ArgNames({"bubbles", "threads", "parts"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EulerStep)
    ->ArgsProduct({{1'000, 10'000, 100'000, 1'000'000}, {1, 0}, {1}})
    ->ArgsProduct({{1'000, 10'000, 100'000}, {1}, {0}})
    ->ArgNames({"bubbles", "threads", "simd"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
