// Golden trajectories: one fixed scene per integrator and model level, run for a few hundred
// steps through many topological processes, its whole end state, time series and event log
// hashed (state_hash.hpp) and compared with a pinned value. Any change of a trajectory, even
// in the last bit of one coordinate, fails here: a change that is meant is a deliberate edit
// of the pinned value, with its reason in the commit message.
//
// The values hold for the release build on x86-64 with glibc (the film pass gives the same
// bits on every SIMD target, test_film_pass.cpp). A build with other floating-point code
// (-ffast-math, fused multiply-adds outside the film pass, another libm) may compute other
// bits; it does not skip, it fails, so that the difference is seen.
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <string>

#include "dynamics/processes/topology.hpp"
#include "dynamics/run/run.hpp"
#include "dynamics/state_hash.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

namespace froth {
namespace {

class Recorder : public RunObserver {
 public:
  test::Hash log;
  int64_t events = 0, t2 = 0, rows = 0;
  std::string failed;
  void row(const SeriesRow& r) override {
    ++rows;
    log.val(r.step);
    log.val(r.t);
    log.val(r.bubbles);
    log.val(r.mean_area);
    log.val(r.energy_ratio);
    log.val(r.mu2);
    log.val(r.gas_total);
    log.val(r.area_error);
    log.val(r.max_speed);
    log.val(r.counts.n);
  }
  void snapshot(const Froth&, int64_t) override {}
  void checkpoint(const Froth&, const RunState&) override {}
  void failure(const Froth&, const std::string& m) override { failed = m; }
  void event(const TopoEvent& e, const SeriesRow& when) override {
    ++events;
    t2 += e.kind == EventKind::T2;
    log.val(when.step);
    log.val(e.kind);
    log.val(e.sides);
    log.val(e.sides_at_ell);
    log.vec(e.bubbles);
    log.vec(e.areas);
    log.val(e.macroscopic);
    log.val(e.repair.scale);
  }
};

struct Golden {
  const char* integrator;
  CurvatureLevel level;
  double dt;
  uint64_t state, log;  // the pinned hashes
};

// Small bubbles (mean area 30) of an unrelaxed random froth coarsening fast (D = 1) with a
// large microscopic length (rc = 0.5: T1 below 0.5, T2 below an area of 2.5), so that T1s and
// T2s come from the first steps (dt = 0.01 is far below the stability limit rc / (gamma sigma)). Full validation every 50 steps and after every process.
void check(const Golden& g) {
  SCOPED_TRACE(std::string(g.integrator) + " / " + curvature_level_name(g.level));
  test::ThreadCountGuard one_thread(1);
  Froth f = test::random_froth(200, 41, 0, 30.0);
  ModelParams m;
  m.D = 1.0;
  m.rc = 0.5;
  m.curvature = g.level;
  RunParams p;
  p.integrator = g.integrator;
  p.dt = g.dt;
  p.t_tilde_end = 0;
  p.stop_bubbles = 0;
  p.max_steps = 300;
  p.series_per_decade = 20;
  p.checkpoint_steps = 0;
  p.checkpoint_seconds = 0;
  p.validate_steps = 50;
  p.validate_processes = true;
  RunState s;
  Recorder rec;
  const RunResult r = run(f, m, p, s, rec);
  ASSERT_EQ(r.end, RunEnd::Finished) << r.reason;
  ASSERT_EQ(rec.failed, "");
  ASSERT_TRUE(validate(f).valid());
  EXPECT_EQ(s.step, 300);
  // The trajectory covers the processes, not only the smooth motion.
  EXPECT_GE(rec.events, 20);
  EXPECT_GE(rec.t2, 2);
  const uint64_t state = test::state_hash(f, s);
  EXPECT_EQ(state, g.state) << "state hash now 0x" << std::hex << state;
  EXPECT_EQ(rec.log.h, g.log) << "series and event log hash now 0x" << std::hex << rec.log.h;
  std::printf("golden %s/%s: %" PRId64 " events (%" PRId64 " T2), %" PRId64
              " rows, state 0x%016" PRIx64 ", log 0x%016" PRIx64 "\n",
              g.integrator, curvature_level_name(g.level), rec.events, rec.t2, rec.rows, state,
              rec.log.h);
}

// The pinned values: the trajectories as they were when the table was last edited. Changing
// one is a deliberate edit, with the reason the trajectory changed in the commit message.
const Golden kGolden[] = {
    {"euler", CurvatureLevel::Dynamic, 0.01, 0xb206c7b1734a3012, 0x60fbbd970d174dbe},
    {"euler", CurvatureLevel::Straight, 0.01, 0x5e57869ddb17a439, 0xdf82e073f887f22c},
    {"euler", CurvatureLevel::Equilibrated, 0.01, 0xfb290dca56504836, 0x2e2482635d5dd6e},
    {"heun", CurvatureLevel::Dynamic, 0.01, 0xed81aab2b6fa0d0f, 0xf25661feb28d5a04},
    {"heun", CurvatureLevel::Straight, 0.01, 0xf920cf709a64e9e3, 0x6e312c9a87eec338},
    {"adaptive", CurvatureLevel::Dynamic, 0.01, 0x60a2c8ec2e4356d8, 0xb4babbe967baf05a},
    {"adaptive", CurvatureLevel::Straight, 0.01, 0xc2f8cf946ea6200f, 0xdc83a28c6e5afe91},
    {"multirate", CurvatureLevel::Dynamic, 0.1, 0xe9fdd5d8c339e887, 0x8c8e6ad7c2b4f68b},
    {"multirate", CurvatureLevel::Straight, 0.1, 0xbee18f41fd675924, 0xb61792a591363d3f},
    {"multirate", CurvatureLevel::Equilibrated, 0.1, 0x42c4847184dfa28b, 0x59948d03ace191bf},
};

class GoldenTrajectory : public testing::TestWithParam<Golden> {};

TEST_P(GoldenTrajectory, MatchesItsPinnedHash) { check(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Golden, GoldenTrajectory, testing::ValuesIn(kGolden),
                         [](const testing::TestParamInfo<Golden>& param) {
                           return std::string(param.param.integrator) + "_" +
                                  curvature_level_name(param.param.level);
                         });

}  // namespace
}  // namespace froth
