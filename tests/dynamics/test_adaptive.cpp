// The adaptive Heun-Euler pair (dynamics/integrate/adaptive.hpp): its error against its
// tolerance, conservation as in forward Euler, and the step bound that keeps it from
// stepping over a trigger.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dynamics/integrate/adaptive.hpp"
#include "dynamics/integrate/heun.hpp"
#include "dynamics/stepper.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

using namespace froth;

namespace {

// The adaptive method from f's time to t_end, every step as the driver takes it (the last
// one cut to land on t_end). Returns the number of steps.
int64_t adaptive_to(Froth& f, const ModelParams& m, AdaptiveHeun& method, double t_end, double dt0,
                    const std::function<void(const Froth&, const Rates&, const StepResult&)>& each = {}) {
  RateEvaluator eval(m);
  Rates r;
  double dt = dt0;
  int64_t steps = 0;
  while (f.time < t_end) {
    eval.evaluate(f, r);
    if (eval.flags().failed() || eval.flags().triggered())
      throw std::runtime_error("trigger or failure at t = " + std::to_string(f.time));
    const bool last = t_end - f.time <= dt;
    const double h = last ? t_end - f.time : dt;
    const StepResult s = method.advance(f, r, eval, h);
    if (!s.accepted) throw std::runtime_error("step failed at t = " + std::to_string(f.time));
    if (each) each(f, r, s);
    f.time = last && s.dt == h ? t_end : f.time + s.dt;
    dt = s.dt_next;
    ++steps;
  }
  return steps;
}

double state_distance(const Froth& a, const Froth& b) {
  double d = 0.0;
  for (int32_t v = 0; v < a.num_vertices(); ++v) d = std::max(d, norm(a.box.min_image(a.pos(v) - b.pos(v))));
  return d;
}

}  // namespace

TEST(Physics, AdaptiveErrorFallsInProportionToTheTolerance) {
  // The Heun-Euler pair controls the Euler step's local error (of order h^2) and advances with
  // Heun's (order h^3), so h ~ tol^(1/2) and the global error ~ N h^3 ~ tol. On the event-free
  // trajectory of the convergence tests (50 bubbles relaxing for t = 2), against Heun at
  // dt = 1/6400 (its own error, measured as its difference from dt = 1/3200, must be below a
  // tenth of the smallest error here): each tenfold tighter tolerance must cut the largest
  // vertex position error by 10 within a factor 2.5 (the controller's step sequence changes
  // with its accept/reject decisions), the fitted exponent must be 1 +- 0.2, and the steps
  // needed grow as tol^(-1/2), 3.2x per decade: between 2 and 5.
  const Froth start = test::random_froth(50, 9, 6);
  Froth ref = start, coarse = start;
  Heun heun;
  test::integrate_steps(ref, ModelParams{}, heun, 1.0 / 6400.0, 12800);
  test::integrate_steps(coarse, ModelParams{}, heun, 1.0 / 3200.0, 6400);
  const double ref_error = state_distance(ref, coarse);
  std::vector<double> err, tols = {1e-3, 1e-4, 1e-5};
  std::vector<int64_t> steps;
  for (double tol : tols) {
    AdaptiveParams a;
    a.atol = tol;
    a.rtol = tol;
    a.atol_kappa = 1e-2 * tol;
    a.atol_gas = tol;
    AdaptiveHeun method(a);
    Froth f = start;
    steps.push_back(adaptive_to(f, ModelParams{}, method, 2.0, 0.01));
    err.push_back(state_distance(f, ref));
    std::printf("adaptive tol %g: %lld steps, position error %.3g\n", tol, static_cast<long long>(steps.back()),
                err.back());
  }
  std::printf("reference error %.3g\n", ref_error);
  EXPECT_LT(ref_error, 0.1 * err.back());
  for (size_t k = 0; k + 1 < err.size(); ++k) {
    EXPECT_GT(err[k] / err[k + 1], 10.0 / 2.5) << k;
    EXPECT_LT(err[k] / err[k + 1], 10.0 * 2.5) << k;
    const double growth = static_cast<double>(steps[k + 1]) / static_cast<double>(steps[k]);
    EXPECT_GT(growth, 2.0) << k;
    EXPECT_LT(growth, 5.0) << k;
  }
  const double slope = std::log(err.front() / err.back()) / std::log(tols.front() / tols.back());
  EXPECT_NEAR(slope, 1.0, 0.2);
}

TEST(Physics, AdaptiveConservesAreaAndGasAsEulerDoes) {
  // Each accepted step is a Heun step (the mean of two rates): the bounds of
  // HeunConservesAreaAndGasAsEulerDoes hold at every step, whatever the step sizes.
  Froth f = test::random_froth(300, 6, 6);
  double gas0 = 0.0;
  for (double n : f.gas) gas0 += n;
  double worst_area = 0.0, worst_gas = 0.0;
  AdaptiveHeun method(AdaptiveParams{});
  RateEvaluator check(ModelParams{});
  Rates cr;
  const int64_t steps = adaptive_to(f, ModelParams{}, method, 20.0, 0.01, [&](const Froth& g, const Rates&, const StepResult&) {
    check.evaluate(g, cr);
    worst_area = std::max(worst_area, std::fabs(check.total_area() - g.box.area()) / g.box.area());
    worst_gas = std::max(worst_gas, std::fabs(check.total_gas() - gas0) / gas0);
  });
  EXPECT_GT(steps, 10);
  EXPECT_LT(worst_area, 1e-12);
  EXPECT_LT(worst_gas, 1e-13);
  EXPECT_TRUE(validate(f).valid());
}

TEST(Physics, AdaptiveStepsNeverShortenAFilmByMoreThanTheBound) {
  // The step bound: at the rates of a step's start no film shortens by more than max_shrink of
  // its length (nor a bubble loses more than max_shrink of its gas). An unrelaxed random froth
  // at loose tolerances (1e-1: the bound, not the error, limits most steps while films
  // shrink) and max_shrink = 0.1, offered steps of 10, until a film falls below rc: every step
  // taken is within the bound at its start; the largest fraction of a length lost in a step
  // comes near the bound (over 0.05) and stays within it plus the Heun step's second-order
  // part (it moves with the mean of the start and end rates; allowed 0.05); and the film that
  // triggers arrives just below rc, at no less than (1 - 0.15) rc (a bubble: near 10 rc^2):
  // the trigger is met, not stepped over.
  Froth f = test::random_froth(200, 12);
  const ModelParams m;
  AdaptiveParams a;
  a.max_shrink = 0.1;
  a.atol = a.rtol = a.atol_gas = 0.1;
  a.atol_kappa = 1e-3;
  AdaptiveHeun method(a);
  RateEvaluator eval(m);
  Rates r;
  double worst = 0.0;
  bool triggered = false;
  int bound_steps = 0, k = 0;
  for (; k < 5000 && !triggered; ++k) {
    eval.evaluate(f, r);
    ASSERT_FALSE(eval.flags().failed()) << k;
    if (eval.flags().triggered()) {
      triggered = true;
      for (int32_t e : eval.short_films()) EXPECT_GE(norm(f.chord(2 * e)), (1.0 - 0.15) * m.rc) << "film " << e;
      // A bubble below the T2 area: its gas (about area times pressure) loses at most a tenth
      // a step, so it arrives near the threshold too (allowed: half of it; measured 0.9).
      for (int32_t b : eval.small_bubbles()) EXPECT_GE(eval.area()[b], 0.5 * 10.0 * m.rc * m.rc) << "bubble " << b;
      break;
    }
    std::vector<double> before(f.num_films());
    for (int32_t e = 0; e < f.num_films(); ++e) before[e] = norm(f.chord(2 * e));
    const double bound = method.shrink_bound(f, r, eval);
    const StepResult s = method.advance(f, r, eval, 10.0);
    ASSERT_TRUE(s.accepted);
    EXPECT_LE(s.dt, bound);
    bound_steps += s.dt == bound;
    for (int32_t e = 0; e < f.num_films(); ++e) worst = std::max(worst, 1.0 - norm(f.chord(2 * e)) / before[e]);
    f.time += s.dt;
  }
  std::printf("%d steps, %d at the bound; largest fraction of a film's length lost in one step: %.4f\n", k,
              bound_steps, worst);
  EXPECT_TRUE(triggered);
  EXPECT_GT(bound_steps, 0);
  EXPECT_GT(worst, 0.05);
  EXPECT_LT(worst, a.max_shrink + 0.05);
}
