// docs/methods.md promises the same trajectory for any number of threads. A random froth with
// many topological processes is run for the same steps on one thread and on two, and the
// whole state (positions, curvatures, gas, the network, the film and bubble ids, time, event
// counters and the event log) is hashed and compared: bit for bit, not within a tolerance,
// since every parallel pass writes disjoint elements and every sum is taken in element order.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dynamics/parallel.hpp"
#include "dynamics/processes/topology.hpp"
#include "dynamics/run/run.hpp"
#include "geometry/generate.hpp"
#include "geometry/validate.hpp"
#include "dynamics/state_hash.hpp"
#include "support.hpp"

namespace froth {
namespace {

using test::Hash;

class EventLog : public RunObserver {
 public:
  Hash log;
  int64_t count = 0;
  std::string message;
  void row(const SeriesRow& r) override {
    log.val(r.step);
    log.val(r.energy_ratio);
    log.val(r.gas_total);
  }
  void snapshot(const Froth&, int64_t) override {}
  void checkpoint(const Froth&, const RunState&) override {}
  void failure(const Froth&, const std::string& m) override { message = m; }
  void event(const TopoEvent& e, const SeriesRow& w) override {
    ++count;
    log.val(w.step);
    log.val(e.kind);
    log.val(e.sides);
    log.vec(e.bubbles);
    log.vec(e.areas);
  }
};

struct Outcome {
  uint64_t state = 0, log = 0;
  int64_t events = 0, steps = 0;
  std::string failure;
};

Outcome run_on(int threads) {
#ifdef _OPENMP
  omp_set_num_threads(threads);
#else
  (void)threads;
#endif
  // 2000 bubbles: above the size below which the passes stay on one thread (checked at the
  // end: the processes must not take the froth below it).
  Froth f = test::random_froth(2000, 17);
  // The reference setting of MODEL.md §6 but rc = 0.5, so that the short films of a fresh
  // Voronoi froth make many processes in a few hundred steps (dt = 0.01 is far below the
  // stability limit rc / (gamma sigma)).
  ModelParams m;
  m.rc = 0.5;
  RunParams p;
  p.max_steps = 400;
  p.t_tilde_end = 0;
  p.stop_bubbles = 0;
  p.validate_steps = 100;
  p.checkpoint_steps = 0;
  p.checkpoint_seconds = 0;
  RunState s;
  EventLog obs;
  const RunResult r = run(f, m, p, s, obs);
  Outcome o;
  o.failure = r.end == RunEnd::Failed ? r.reason : obs.message;
  o.state = test::state_hash(f, s);
  o.log = obs.log.h;
  o.events = obs.count;
  o.steps = s.step;
  EXPECT_GT(f.num_bubbles(), kParallelBubbles);
  EXPECT_TRUE(validate(f).valid());
  return o;
}

TEST(Determinism, OneAndTwoThreadsGiveTheSameStateBitForBit) {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP: there is no second thread to compare with";
#endif
  test::ThreadCountGuard restore;
  const Outcome one = run_on(1), two = run_on(2);
  ASSERT_EQ(one.failure, "");
  ASSERT_EQ(two.failure, "");
  EXPECT_EQ(one.steps, 400);
  // A fresh random froth of 2000 bubbles has many processes in its first 400 steps: the
  // comparison covers the topological processes, not only the smooth motion.
  EXPECT_GT(one.events, 50);
  EXPECT_EQ(one.events, two.events);
  EXPECT_EQ(one.log, two.log);
  EXPECT_EQ(one.state, two.state);
}

}  // namespace
}  // namespace froth
