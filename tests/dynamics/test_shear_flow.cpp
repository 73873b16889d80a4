// Imposed shear in runs (MODEL.md §8: the affine flow, vertex friction relative to it, the box
// tilting with the strain): the linear response of a hexagonal froth to a step strain and to
// an oscillation against the standard linear solid it is, steady shear of a random froth, and
// every integrator on one sheared trajectory.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "dynamics/flow_pass.hpp"
#include "dynamics/processes/topology.hpp"
#include "dynamics/run/run.hpp"
#include "geometry/errors.hpp"
#include "geometry/generate.hpp"
#include "geometry/shear.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

namespace froth {
namespace {

// The rows of a run (t, strain, stress) and its T1s.
class Rows : public RunObserver {
 public:
  std::vector<SeriesRow> rows;
  int64_t t1 = 0;
  std::string failed;
  void row(const SeriesRow& r) override { rows.push_back(r); }
  void snapshot(const Froth&, int64_t) override {}
  void checkpoint(const Froth&, const RunState&) override {}
  void failure(const Froth&, const std::string& m) override { failed = m; }
  void event(const TopoEvent& e, const SeriesRow&) override {
    t1 += e.kind == EventKind::T1 || e.kind == EventKind::Contact;
  }
};

// A hexagonal froth of 12 bubbles of area 1: edge L = sqrt(2 / (3 sqrt 3)), G0 = sigma /
// (2 sqrt(3) L) (MODEL.md §8), and the relaxation time of its non-affine mode tau = L / (3
// gamma sigma): displaced by delta against each other, the two vertices of a film feel
// -(3 / (2 L)) sigma (2 delta) each, so their separation relaxes at 3 gamma sigma / L.
struct Hexagons {
  Froth froth;
  double L, G0, tau;
  Hexagons() {
    GenerateParams g;
    g.bubbles = 12;
    g.mean_area = 1.0;
    g.lattice = Lattice::Hex;
    froth = generate_froth(g);
    L = std::sqrt(2.0 / (3.0 * std::sqrt(3.0)));
    G0 = 1.0 / (2.0 * std::sqrt(3.0) * L);
    tau = L / 3.0;
  }
};

// No gas diffusion (the clock is t), rows every `interval`, until t_end.
RunParams rows_every(double interval, double t_end, double dt) {
  RunParams p;
  p.dt = dt;
  p.threads = 1;
  p.t_tilde_end = t_end;
  p.stop_bubbles = 0;
  p.series_interval = interval;
  p.checkpoint_steps = 0;
  p.checkpoint_seconds = 0;
  p.validate_steps = 2000;
  return p;
}

// A run with the contact screen's audit on (after every step a fresh screen checks the whole
// froth, and the run stops if it finds a contact the running one did not) and full validation
// after every process: it must end on its planned stop, valid, with more than ten T1s.
void audited_run(Froth& f, const ModelParams& m, RunParams p, const char* what) {
  p.audit_contacts = true;
  p.validate_processes = true;
  Rows obs;
  RunState s;
  const RunResult r = run(f, m, p, s, obs);
  ASSERT_EQ(r.end, RunEnd::Finished) << r.reason << obs.failed;
  EXPECT_TRUE(validate(f).valid());
  EXPECT_GT(obs.t1, 10);
  std::printf("%s: strain %.3f, %lld T1s, %lld of them on contacts, none missed\n", what, f.strain,
              static_cast<long long>(obs.t1),
              static_cast<long long>(s.counts.n[static_cast<size_t>(Counter::T1Contact)]));
}

TEST(ShearFlow, AStepStrainRelaxesAsTheStandardLinearSolid) {
  // An affine step strain g0 = 1e-4 of the hexagonal froth, then no flow: the stress relaxes
  // as G(t) = G0 (1 + exp(-t / tau) / 2) g0, from the affine 3/2 G0 to G0. Tolerance 2e-3 G0
  // g0: the nonlinear part is of order g0 = 1e-4 of it, forward Euler's error of order
  // dt / tau = 2.4e-3 of the decaying part (half of the stress).
  Hexagons hex;
  ModelParams m;
  m.D = 0.0;
  const double g0 = 1e-4;
  shear_affinely(hex.froth, g0);
  Rows obs;
  RunState s;
  const RunResult r = run(hex.froth, m, rows_every(0.02, 6 * hex.tau, 0.0005), s, obs);
  ASSERT_EQ(r.end, RunEnd::Finished) << r.reason << obs.failed;
  ASSERT_GT(obs.rows.size(), 50u);
  double worst = 0;
  for (const SeriesRow& row : obs.rows) {
    const double law = hex.G0 * (1.0 + 0.5 * std::exp(-row.t / hex.tau)) * g0;
    worst = std::max(worst, std::fabs(row.stress_xy - law) / (hex.G0 * g0));
    EXPECT_NEAR(row.stress_xy, law, 2e-3 * hex.G0 * g0) << "t " << row.t;
  }
  std::printf("step strain: worst |stress - G(t) g0| = %.3g G0 g0 over %zu rows\n", worst, obs.rows.size());
}

TEST(ShearFlow, AnOscillationLagsByTheSolidsPhase) {
  // Strain g0 sin(w t) at w tau = 0.3, 1 and 3: the standard linear solid G(t) = G0 (1 +
  // exp(-t/tau)/2) has G' = G0 (1 + (w tau)^2 / (2 (1 + (w tau)^2))) and G'' = G0 w tau / (2 (1 +
  // (w tau)^2)), the stress leading the strain by atan(G'' / G'). Fitted over the last four of
  // eight periods (the transient has decayed by at least exp(-8 pi / 3)); phase within 0.005
  // and moduli within 1% of G0 (forward Euler at dt = tau / 400, and the splitting of flow and
  // relaxation, each of order dt / tau).
  for (const double wtau : {0.3, 1.0, 3.0}) {
    Hexagons hex;
    ModelParams m;
    m.D = 0.0;
    const double g0 = 1e-4, w = wtau / hex.tau, period = 2.0 * M_PI / w;
    m.shear.amplitude = g0;
    m.shear.period = period;
    Rows obs;
    RunState s;
    const RunResult r = run(hex.froth, m, rows_every(period / 50, 8 * period, hex.tau / 400), s, obs);
    ASSERT_EQ(r.end, RunEnd::Finished) << r.reason << obs.failed;
    // Least squares of stress = a sin(w t) + b cos(w t) over the last four periods.
    double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0;
    for (const SeriesRow& row : obs.rows) {
      if (row.t < 4 * period) continue;
      const double sn = std::sin(w * row.t), cs = std::cos(w * row.t);
      ss += sn * sn;
      sc += sn * cs;
      cc += cs * cs;
      ys += row.stress_xy * sn;
      yc += row.stress_xy * cs;
      EXPECT_NEAR(row.strain, g0 * sn, 1e-12) << "t " << row.t;
    }
    const double det = ss * cc - sc * sc, a = (ys * cc - yc * sc) / det, b = (yc * ss - ys * sc) / det;
    const double storage = a / g0, loss = b / g0, phase = std::atan2(b, a);
    const double x2 = wtau * wtau, want_storage = 1.0 + x2 / (2.0 * (1.0 + x2)), want_loss = wtau / (2.0 * (1.0 + x2));
    std::printf("oscillation at w tau = %.1f: G' = %.5f G0, G'' = %.5f G0, phase %.5f (solid: %.5f, %.5f, %.5f)\n",
                wtau, storage / hex.G0, loss / hex.G0, phase, want_storage, want_loss,
                std::atan(want_loss / want_storage));
    EXPECT_NEAR(phase, std::atan(want_loss / want_storage), 0.005) << wtau;
    EXPECT_NEAR(storage, want_storage * hex.G0, 0.01 * hex.G0) << wtau;
    EXPECT_NEAR(loss, want_loss * hex.G0, 0.01 * hex.G0) << wtau;
  }
}

TEST(ShearFlow, SteadyShearOfARandomFrothHasAPositiveStressAndT1s) {
  // A random froth of 300 bubbles (<A> = 1000, L = sqrt(<A>)) sheared at Ca = rate L /
  // (gamma sigma) = 0.1 and 0.03 without coarsening, to strain 1: the shear stress is positive
  // over the second half, the films yield by T1s, and the froth is valid throughout
  // (validation every 2000 steps and at the end).
  for (double ca : {0.1, 0.03}) {
    Froth f = test::random_froth(300, 3, 4);
    const double L = std::sqrt(f.box.area() / f.num_bubbles());
    ModelParams m;
    m.D = 0.0;
    m.shear.rate = ca / L;
    Rows obs;
    RunState s;
    const RunResult r = run(f, m, rows_every(10.0, 1.0 / m.shear.rate, 0.01), s, obs);
    ASSERT_EQ(r.end, RunEnd::Finished) << r.reason << obs.failed;
    // The run ends at the first step past the end time: the strain is the flow's at its time.
    EXPECT_NEAR(f.strain, m.shear.rate * f.time, 1e-9);
    EXPECT_GE(f.strain, 1.0);
    EXPECT_TRUE(validate(f).valid());
    double sum = 0;
    int n = 0;
    for (const SeriesRow& row : obs.rows)
      if (row.strain >= 0.5) {
        sum += row.stress_xy;
        ++n;
      }
    ASSERT_GT(n, 5);
    const double mean = sum / n;
    std::printf("steady shear at Ca %.2f: mean stress_xy over strain 0.5-1 = %.5f sigma / L, %lld T1s, "
                "%.4f per bubble per unit strain\n",
                ca, mean * L, static_cast<long long>(obs.t1), static_cast<double>(obs.t1) / f.num_bubbles());
    EXPECT_GT(mean, 0.0);
    EXPECT_GT(obs.t1, 0);
  }
}

TEST(ShearFlow, EveryIntegratorFollowsTheSameShearedTrajectory) {
  // The hexagonal froth at Ca = 0.05 to strain 0.5 (no T1 before 2/sqrt(3)), at every model
  // level (its films stay straight: the levels agree): the stress at the end from each method
  // against forward Euler at a ten times smaller step, within 2e-3 of it. The bound is the
  // splitting's lag of the flow behind the relaxation, (G0 / 2) rate dt over the stress, 1e-3
  // for adaptive's largest step (shear.max_strain_step / rate); measured: 6e-4 at most.
  auto sheared = [](const std::string& method, double dt, CurvatureLevel level = CurvatureLevel::Dynamic) {
    Hexagons hex;
    ModelParams m;
    m.D = 0.0;
    m.curvature = level;
    m.shear.rate = 0.05 / hex.L;
    RunParams p = rows_every(1.0, 0.5 / m.shear.rate, dt);
    p.integrator = method;
    Rows obs;
    RunState s;
    const RunResult r = run(hex.froth, m, p, s, obs);
    EXPECT_EQ(r.end, RunEnd::Finished) << method << ": " << r.reason << obs.failed;
    EXPECT_NEAR(hex.froth.strain, m.shear.rate * hex.froth.time, 1e-9) << method;
    // At strain 0.5: the stress less its slope G0 times the overshoot of the last step.
    return froth_stress(hex.froth).xy() - hex.G0 * (hex.froth.strain - 0.5);
  };
  const double reference = sheared("euler", 0.0002);
  for (const auto& [method, dt] : std::vector<std::pair<std::string, double>>{
           {"euler", 0.002}, {"heun", 0.005}, {"adaptive", 0.005}, {"multirate", 0.05}}) {
    const double s = sheared(method, dt);
    std::printf("%s: stress_xy %.8f (reference %.8f)\n", method.c_str(), s, reference);
    EXPECT_NEAR(s, reference, 2e-3 * std::fabs(reference)) << method;
  }
  for (const CurvatureLevel level : {CurvatureLevel::Straight, CurvatureLevel::Equilibrated})
    for (const char* method : {"euler", "multirate"}) {
      const double s = sheared(method, std::string(method) == "euler" ? 0.002 : 0.05, level);
      EXPECT_NEAR(s, reference, 2e-3 * std::fabs(reference)) << method << " " << curvature_level_name(level);
    }
}

TEST(ShearFlow, AFixedPecletNumberSetsTheRateFromTheMeanArea) {
  // shear.pe: the rate is Pe D sigma / <A> at each step. Over steps without a T2 (N fixed) the
  // strain is Pe D sigma N t / A_box, to the rounding of its sum over the steps (1e-12 of it).
  Froth f = test::random_froth(300, 6, 8);
  ModelParams m;
  m.shear.pe = 0.5;
  RunParams p = rows_every(0.5, 0.0, 0.01);
  p.max_steps = 500;
  Rows obs;
  RunState s;
  const int32_t N = f.num_bubbles();
  const RunResult r = run(f, m, p, s, obs);
  ASSERT_EQ(r.end, RunEnd::Finished) << r.reason << obs.failed;
  ASSERT_EQ(f.num_bubbles(), N) << "a T2 in the window: choose a calmer froth";
  const double want = m.shear.pe * m.D * m.sigma * N / f.box.area() * f.time;
  EXPECT_NEAR(f.strain, want, 1e-12 * want);
  EXPECT_GT(f.strain, 0.0);
  // Refused where it has no meaning.
  ModelParams bad = m;
  bad.D = 0.0;
  EXPECT_THROW(check_model_params(bad), InputError);
  bad = m;
  bad.shear.rate = 1e-3;
  EXPECT_THROW(check_model_params(bad), InputError);
}

TEST(ShearFlow, TheVectorFlowPassIsTheScalarOneBitForBit) {
  // flow_pass::run against run_scalar on 1001 vertices (a vector tail), positions anywhere in
  // the box and on its edges, strain steps of both signs up to the largest one pass allows:
  // the same coordinates, paths and count past the limits, bit for bit; and the count is
  // that of the paths past their limits.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double Lx = 37.5, Ly = 41.0;
  for (const double d : {3e-6, -3e-6, 0.4, -0.9 * Lx / Ly}) {
    const int32_t V = 1001;
    std::vector<double> x(V), y(V), path(V);
    std::vector<float> limit(V);
    for (int32_t v = 0; v < V; ++v) {
      x[v] = v % 50 == 0 ? std::nextafter(Lx, 0.0) : v % 50 == 1 ? 0.0 : Lx * u(rng);
      y[v] = v % 7 == 0 ? 0.0 : Ly * u(rng);
      path[v] = u(rng);
      limit[v] = static_cast<float>(u(rng) + 0.25 * std::fabs(d) * Ly * u(rng));
    }
    std::vector<double> x2 = x, path2 = path;
    flow_pass::Block a;
    a.x = x.data();
    a.y = y.data();
    a.path = path.data();
    a.limit = limit.data();
    a.begin = 3;
    a.end = V;
    a.d = d;
    a.Lx = Lx;
    a.gain = 0.5 * std::fabs(d) * Ly * u(rng);
    flow_pass::Block b = a;
    b.x = x2.data();
    b.path = path2.data();
    const flow_pass::Result ra = flow_pass::run(a), rb = flow_pass::run_scalar(b);
    EXPECT_EQ(ra.over, rb.over) << d;
    EXPECT_EQ(ra.edge, rb.edge) << d;
    int64_t past = 0;
    for (int32_t v = 0; v < V; ++v) {
      ASSERT_EQ(std::bit_cast<uint64_t>(x[v]), std::bit_cast<uint64_t>(x2[v])) << d << " vertex " << v;
      ASSERT_EQ(std::bit_cast<uint64_t>(path[v]), std::bit_cast<uint64_t>(path2[v])) << d << " vertex " << v;
      past += v >= 3 && path[v] > static_cast<double>(limit[v]);
      if (!rb.edge) {
        EXPECT_TRUE(x[v] >= 0.0 && x[v] < Lx) << v;
      }
    }
    EXPECT_EQ(ra.over, past);
    EXPECT_GT(past, 0);
  }
}

TEST(ShearFlow, TheContactScreenMissesNothingAtLargeStrainSteps) {
  // The screen's bound on the flow, |d| (H/2 + r) per vertex (stages.cpp, shear_flow), at the
  // largest strain steps runs take: multirate at a slow step of 0.2 under shear at Pe = 10
  // (a strain of 4e-3 per step at the start), a coarsening froth of 150 bubbles, 3000 steps
  // with the screen's audit (a fresh screen checks the whole froth after every step) and full
  // validation after every process.
  Froth f = test::random_froth(150, 9);
  ModelParams m;
  m.shear.pe = 10.0;
  RunParams p = rows_every(1.0, 0.0, 0.2);
  p.integrator = "multirate";
  p.max_steps = 3000;
  audited_run(f, m, p, "multirate at Pe = 10");
  EXPECT_GT(f.strain, 1.0);
}

TEST(ShearFlow, AStrainStopEndsTheRunAtTheFirstStepPastIt) {
  // stop.strain: the run ends on the first step whose |strain| reaches it, before its time
  // limit, with that reason; a negative rate counts its strain's size.
  for (const double rate : {2e-3, -2e-3}) {
    Hexagons hex;
    ModelParams m;
    m.D = 0.0;
    m.shear.rate = rate;
    RunParams p = rows_every(1.0, 1000.0, 0.01);
    p.strain_end = 0.05;
    Rows obs;
    RunState s;
    const RunResult r = run(hex.froth, m, p, s, obs);
    ASSERT_EQ(r.end, RunEnd::Finished) << r.reason << obs.failed;
    EXPECT_EQ(r.reason, "reached stop.strain");
    // 25 s of flow at |rate| 2e-3; the step before fell short of it.
    EXPECT_GE(std::abs(hex.froth.strain), p.strain_end);
    EXPECT_LT(std::abs(hex.froth.strain), p.strain_end + std::abs(rate) * p.dt * (1 + 1e-9));
    EXPECT_NEAR(hex.froth.time, 25.0, 0.011);
  }
  RunParams bad = rows_every(1.0, 10.0, 0.01);
  bad.strain_end = -1.0;
  EXPECT_THROW(check_run_params(bad), InputError);
}

TEST(ShearFlow, TheContactScreenMissesNothingUnderShear) {
  // A coarsening froth (D = 1, 100 bubbles) under fast shear (Ca = 0.3) for 12000 steps (strain 1.14), with
  // the audit of the contact screen on: after every step a fresh screen checks the whole
  // froth, and the run stops if it finds a contact the running one did not (the running one's
  // paths include the affine flow's, stages.cpp). Every process is followed by full validation.
  Froth f = test::random_froth(100, 2);
  const double L = std::sqrt(f.box.area() / f.num_bubbles());
  ModelParams m;
  m.D = 1.0;
  m.shear.rate = 0.3 / L;
  RunParams p = rows_every(1.0, 0.0, 0.01);
  p.max_steps = 12000;
  audited_run(f, m, p, "under shear");
}

}  // namespace
}  // namespace froth
