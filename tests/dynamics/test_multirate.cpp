// Multirate forward Euler (dynamics/integrate/multirate.hpp): its order of convergence, its
// linearly implicit curvatures where Euler is unstable, conservation as in forward Euler,
// and its steps stopping where a trigger is reached.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "dynamics/convergence.hpp"
#include "dynamics/integrate/laplace.hpp"
#include "dynamics/integrate/multirate.hpp"
#include "dynamics/stepper.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

using namespace froth;
using froth::test::measured_order;

namespace {

AdaptiveParams multirate_params(double fast_factor, double substep) {
  AdaptiveParams a;
  a.fast_factor = fast_factor;
  a.substep = substep;
  return a;
}

}  // namespace

TEST(Physics, MultirateConvergesAtFirstOrder) {
  // With fast_factor = 30 the films shorter than 30 dt are fast (at dt = 0.04 a fifth of the
  // froth's vertices, at 0.0025 a few) and take substeps of 0.02 l_min: the substeps and the
  // linear interpolation of the slow ends are exercised, and each is first order.
  // The fast set changes with dt, so each halving's ratio is allowed 2 +- 0.3 and the fitted
  // order 1 +- 0.1.
  MultirateEuler method(multirate_params(30.0, 0.02), ModelParams{}, 0.04);
  std::vector<double> diff;
  EXPECT_NEAR(measured_order(method, diff), 1.0, 0.1);
  for (size_t k = 0; k + 1 < diff.size(); ++k) EXPECT_NEAR(diff[k] / diff[k + 1], 2.0, 0.3);
  // The substeps were taken: the first step at the largest dt has fast vertices.
  Froth f = test::random_froth(50, 9, 6);
  test::integrate_steps(f, ModelParams{}, method, 0.04, 1);
  EXPECT_GT(method.stats().fast_vertices, 0);
  EXPECT_GT(method.stats().substeps, 1);
}

TEST(Physics, MultirateCurvaturesStayStableWhereEulerCannot) {
  // Curvatures alone (gamma = 0, D = 0: vertices and gas fixed) relax to the Laplace values
  // of the pressures they make. A bubble's films bulging together change its area and so its
  // pressure: that mode relaxes at Gamma (sigma + 2 (P / A) sum_f dS_f/dkappa), about 4 to 5
  // here (mean area 1000, pressures 1 +- 2%), so forward Euler at a step of 2 (h times that
  // rate about 9, far past its limit of 2) blows up. The linearly implicit step of multirate
  // (every bubble stiff at this step) must converge to the same fixed point as Euler at a
  // small step: after 40 steps of 2 (t = 80, about 40 relaxation times of the slowest
  // mode, Gamma sigma = 0.5, so exp(-40) from the start) the largest curvature differs from
  // Euler's at dt = 0.01 by less than 1e-9 of the largest curvature, and the rates are
  // below 1e-9 of it too (a residual at round-off once the mode has gone).
  Froth start = test::random_froth(60, 5, 6);
  for (int32_t b = 0; b < start.num_bubbles(); ++b) start.gas[b] *= 1.0 + 0.02 * std::sin(3.0 * b);
  ModelParams m;
  m.gamma = 0.0;
  m.D = 0.0;
  Froth ref = start;
  test::euler_steps(ref, m, 0.01, 8000);
  double kmax = 0.0;
  for (double k : ref.kappa) kmax = std::max(kmax, std::fabs(k));
  ASSERT_GT(kmax, 1e-4);
  Froth f = start;
  MultirateEuler method(AdaptiveParams{}, m, 2.0);
  test::integrate_steps(f, m, method, 2.0, 40);
  EXPECT_GT(method.stats().stiff_bubbles, 0);
  double diff = 0.0;
  for (int32_t e = 0; e < f.num_films(); ++e) diff = std::max(diff, std::fabs(f.kappa[e] - ref.kappa[e]));
  EXPECT_LT(diff, 1e-9 * kmax);
  RateEvaluator eval(m);
  Rates r;
  eval.evaluate(f, r);
  double rate = 0.0;
  for (double k : r.dkappa) rate = std::max(rate, std::fabs(k));
  EXPECT_LT(rate, 1e-9 * kmax);
  // Forward Euler at the same step fails within the same time.
  Froth g = start;
  EXPECT_THROW(test::euler_steps(g, m, 2.0, 40), std::runtime_error);
}

TEST(Physics, TheImplicitCurvatureSystemHoldsEveryBubbleOnceOneIsStiff) {
  // A film between a stiff bubble and one outside the system relaxed toward a Laplace value
  // whose outside side drifted without answering the film (laplace.hpp): so the system is
  // every bubble once one is stiff, and none while none is (forward Euler's curvatures).
  // The threshold is put between the stiffest bubble's g a_b sum_b s and the next one's.
  const ModelParams m;
  Froth f = test::random_froth(60, 5, 6);
  RateEvaluator eval(m);
  Rates r;
  eval.evaluate(f, r);
  LaplaceSolve laplace;
  laplace.slopes(f);
  const double g = 0.5;
  std::vector<double> stiffness;
  for (int32_t b = 0; b < f.num_bubbles(); ++b)
    stiffness.push_back(g * eval.pressure()[b] / eval.area()[b] * laplace.bubble_slope()[b]);
  std::vector<double> sorted = stiffness;
  std::sort(sorted.rbegin(), sorted.rend());
  ASSERT_GT(sorted[0], sorted[1]);
  const double threshold = 0.5 * (sorted[0] + sorted[1]);
  laplace.select(f, eval, g, threshold);
  int32_t stiff = 0, members = 0;
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    stiff += laplace.stiff(eval.area()[b], eval.pressure()[b], b, g, threshold) ? 1 : 0;
    members += laplace.member(b) ? 1 : 0;
  }
  EXPECT_EQ(stiff, 1);
  EXPECT_EQ(members, f.num_bubbles());
  laplace.select(f, eval, g, 2.0 * sorted[0]);
  for (int32_t b = 0; b < f.num_bubbles(); ++b) EXPECT_FALSE(laplace.member(b)) << b;
  // And the solve takes that system: every bubble, or none.
  std::vector<double> y;
  EXPECT_EQ(laplace.solve(f, eval, r.dkappa, 1.0 + g * m.sigma, g, threshold, 1.0, y), f.num_bubbles());
  EXPECT_EQ(laplace.solve(f, eval, r.dkappa, 1.0 + g * m.sigma, g, 2.0 * sorted[0], 1.0, y), 0);
}

TEST(Physics, MultirateConservesAreaAndGasAsEulerDoes) {
  // Each film moves as much gas out of one bubble as into the other (the damping factor is
  // the film's, not a bubble's), and areas come from the geometry: the bounds of
  // AreaAndGasAreConservedAtEveryStep at slow steps of 0.5 with substeps on the fast vertices.
  Froth f = test::random_froth(300, 6, 6);
  double gas0 = 0.0;
  for (double n : f.gas) gas0 += n;
  double worst_area = 0.0, worst_gas = 0.0;
  const ModelParams m;
  MultirateEuler method(AdaptiveParams{}, m, 0.5);
  int64_t substeps = 0;
  test::integrate_steps(f, m, method, 0.5, 200, [&](int64_t, const RateEvaluator& e, const Rates&) {
    worst_area = std::max(worst_area, std::fabs(e.total_area() - f.box.area()) / f.box.area());
    worst_gas = std::max(worst_gas, std::fabs(e.total_gas() - gas0) / gas0);
    substeps += method.stats().substeps;
  });
  EXPECT_GT(substeps, 0);
  EXPECT_LT(worst_area, 1e-12);
  EXPECT_LT(worst_gas, 1e-13);
  EXPECT_TRUE(validate(f).valid());
}

// Unrelaxed random froths (four seeds) offered slow steps of 1 until a film falls below rc
// or a bubble below 10 rc^2. A substep moves a fast film's ends by at most 2 * 3 gamma sigma *
// substep * l (l >= rc), so the film ends above rc (1 - 3 substep) at least, and a watched
// bubble loses at most a substep's share of its way to 10 rc^2, of at least half that area:
// the film must arrive above rc / 2 and the bubble above half the T2 area. The trigger is met,
// not stepped over. wait = false (integrator.trigger_wait = 0): the steps that see it coming
// stop at the substep where it crosses (shorter than offered). wait = true: the step is the one
// offered, and the cluster that crossed waits where it did.
static void check_triggers_are_met(bool wait) {
  AdaptiveParams a;
  a.trigger_wait = wait;
  const ModelParams m;
  int films = 0, bubbles = 0;
  for (uint64_t seed : {12, 13, 14, 15}) {
    Froth f = test::random_froth(200, seed);
    MultirateEuler method(a, m, 1.0);
    RateEvaluator eval(m);
    Rates r;
    bool triggered = false, stopped = false;
    for (int k = 0; k < 2000 && !triggered; ++k) {
      eval.evaluate(f, r);
      ASSERT_FALSE(eval.flags().failed()) << k;
      if (eval.flags().triggered()) {
        triggered = true;
        for (int32_t e : eval.short_films()) {
          const double d = norm(f.chord(2 * e));
          std::printf("seed %d step %d: film %d arrives at %.4g rc\n", int(seed), k, e, d / m.rc);
          EXPECT_GE(d, 0.5 * m.rc) << "film " << e;
          ++films;
        }
        for (int32_t b : eval.small_bubbles()) {
          std::printf("seed %d step %d: bubble %d arrives at %.4g of 10 rc^2\n", int(seed), k, b,
                      eval.area()[b] / (10.0 * m.rc * m.rc));
          EXPECT_GE(eval.area()[b], 0.5 * 10.0 * m.rc * m.rc) << "bubble " << b;
          ++bubbles;
        }
        break;
      }
      const StepResult s = method.advance(f, r, eval, 1.0);
      ASSERT_TRUE(s.accepted);
      EXPECT_EQ(s.dt_next, 1.0);
      if (wait) {
        stopped = stopped || method.stats().waiting > 0;
        EXPECT_EQ(s.dt, 1.0);
        EXPECT_FALSE(method.stats().stopped_early);
      } else {
        stopped = stopped || method.stats().stopped_early;
        EXPECT_EQ(method.stats().stopped_early, s.dt < 1.0);
      }
      f.time += s.dt;
    }
    EXPECT_TRUE(triggered) << seed;
    EXPECT_TRUE(stopped) << seed;
  }
  EXPECT_GT(films, 0);
  EXPECT_GT(bubbles, 0);
}

TEST(Physics, MultirateStopsAStepWhereATriggerIsReached) { check_triggers_are_met(false); }

TEST(Physics, MultirateWithTriggerWaitTakesTheWholeStepAndHoldsATriggerWhereItIsReached) {
  check_triggers_are_met(true);
}

TEST(Physics, MultirateSlowStepGrowsAsTheSquareRootOfTheMeanArea) {
  // integrator.dt_area: the slow step is dt sqrt(<A> / dt_area) (dt at a mean area of
  // dt_area), at most dt_max; advance proposes it as the next step, and a run takes it from
  // its first step when it is below dt. Exact (a square root of a power of two's ratio).
  const ModelParams m;
  Froth f = test::random_froth(200, 5);
  const double mean_area = f.box.area() / f.num_bubbles();
  AdaptiveParams a;
  EXPECT_EQ(MultirateEuler(a, m, 0.2).slow_step(f), 0.2);  // dt_area = 0: always dt
  a.dt_area = 4.0 * mean_area;
  EXPECT_EQ(MultirateEuler(a, m, 0.2).slow_step(f), 0.1);  // below dt_area: shorter
  EXPECT_EQ(MultirateEuler(a, m, 0.2).first_step(f, 0.2), 0.1);
  a.dt_area = mean_area * (1.0 + 1e-15);  // within rounding of the mean area: dt itself
  EXPECT_EQ(MultirateEuler(a, m, 0.2).slow_step(f), 0.2);
  a.dt_area = 0.25 * mean_area;
  EXPECT_DOUBLE_EQ(MultirateEuler(a, m, 0.2).slow_step(f), 0.4);
  EXPECT_EQ(MultirateEuler(a, m, 0.2).first_step(f, 0.2), 0.2);  // above: it grows from dt
  a.dt_max = 0.3;
  EXPECT_EQ(MultirateEuler(a, m, 0.2).slow_step(f), 0.3);
  a.dt_max = 10.0;
  MultirateEuler method(a, m, 0.01);
  RateEvaluator eval(m);
  Rates r;
  eval.evaluate(f, r);
  const StepResult s = method.advance(f, r, eval, 0.01);
  ASSERT_TRUE(s.accepted);
  EXPECT_DOUBLE_EQ(s.dt_next, 0.02);
}

TEST(Physics, MultirateClustersTakeTheirOwnSubsteps) {
  // An unrelaxed random froth offered a slow step of 1 has many fast films, in many separate
  // clusters: each takes the substeps its own shortest film needs, so the substeps of the
  // step summed over its clusters stay well below what every cluster at the smallest substep
  // would take (clusters x the most any cluster took), and one cluster at most takes the most.
  const ModelParams m;
  Froth f = test::random_froth(400, 21);
  MultirateEuler method(AdaptiveParams{}, m, 1.0);
  RateEvaluator eval(m);
  Rates r;
  eval.evaluate(f, r);
  const StepResult s = method.advance(f, r, eval, 1.0);
  ASSERT_TRUE(s.accepted);
  const MultirateEuler::Stats& st = method.stats();
  std::printf("%lld clusters, %lld substeps in all, at most %lld in one\n", static_cast<long long>(st.clusters),
              static_cast<long long>(st.substeps), static_cast<long long>(st.most_substeps));
  EXPECT_GT(st.clusters, 10);
  EXPECT_GT(st.most_substeps, 2);
  EXPECT_LT(st.substeps, st.clusters * st.most_substeps / 2);
}
