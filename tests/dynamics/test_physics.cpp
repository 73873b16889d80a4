// The continuous dynamics against the physics they must reproduce (MODEL.md §3), each with
// its tolerance and why.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <limits>
#include <numbers>

#include "dynamics/integrate/adaptive.hpp"
#include "dynamics/integrate/heun.hpp"
#include "dynamics/integrate/multirate.hpp"
#include "dynamics/stepper.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

using namespace froth;
using froth::test::euler_steps;

namespace {

Froth hex(int64_t n) { return test::hex_froth_of(n); }

}  // namespace

TEST(Physics, HexagonalFrothStaysAtRestFor1e4Steps) {
  Froth f = hex(48);
  const Froth start = f;
  double worst_speed = 0.0;
  euler_steps(f, ModelParams{}, 0.01, 10'000, [&](int64_t, const RateEvaluator& e, const Rates&) {
    worst_speed = std::max(worst_speed, e.max_speed());
  });
  // Speeds stay at the round-off of the rest state (see Rates.HexagonalFrothIsAtRest), and
  // vertices move less than 1e4 steps of that.
  const double eps = std::numeric_limits<double>::epsilon();
  const double vtol = 6.0 * eps * std::max(f.box.Lx, f.box.Ly) / (0.62 * std::sqrt(1e3));
  EXPECT_LT(worst_speed, vtol);
  for (int32_t v = 0; v < f.num_vertices(); ++v)
    EXPECT_LT(norm(f.box.min_image(f.pos(v) - start.pos(v))), 1e4 * 0.01 * vtol);
  EXPECT_TRUE(validate(f).valid());
}

TEST(Physics, PerturbedHexagonalFrothRelaxesBack) {
  Froth f = hex(48);  // gas of the regular froth: the hexagons are the equilibrium
  std::mt19937_64 rng(4);
  const double l = 0.62 * std::sqrt(1e3);
  for (int32_t v = 0; v < f.num_vertices(); ++v) {
    const double a = static_cast<double>(rng() >> 11) * 0x1p-53 * 2 * std::numbers::pi;
    const Vec2 p = f.box.wrap(f.pos(v) + Vec2{0.1 * l * std::cos(a), 0.1 * l * std::sin(a)});
    f.x[v] = p.x;
    f.y[v] = p.y;
  }
  ModelParams m;
  m.D = 0.0;  // pure relaxation: the gas of each bubble is fixed
  std::vector<double> speed, energy;
  euler_steps(f, m, 0.01, 30'000, [&](int64_t k, const RateEvaluator& e, const Rates&) {
    if (k % 1000 == 0) {
      speed.push_back(e.max_speed());
      energy.push_back(e.total_length());
    }
  });
  // Film tension pulls the vertices back to 120 degrees. The slowest mode is the longest
  // elastic wave of the network, relaxing diffusively at about gamma sigma l (2 pi / L)^2 ~
  // 0.016 per unit time (0.011 measured); over t = 300 its amplitude falls by about e^-3.
  // So: speeds fall at every sample and by more than 1e-2 overall, and the excess film energy
  // over the regular froth (quadratic in the amplitude) by more than 1e-2.
  const double E_hex = f.num_bubbles() * std::sqrt(2.0 * std::sqrt(3.0) * 1e3);
  for (size_t i = 1; i < speed.size(); ++i) EXPECT_LT(speed[i], speed[i - 1]) << i;
  EXPECT_LT(speed.back(), 1e-2 * speed.front());
  EXPECT_LT(energy.back() - E_hex, 1e-2 * (energy.front() - E_hex));
  EXPECT_GT(energy.back(), E_hex);  // the regular froth is the minimum
  for (size_t i = 1; i < energy.size(); ++i) EXPECT_LE(energy[i], energy[i - 1]) << i;
  EXPECT_TRUE(validate(f).valid());
}

TEST(Physics, CurvaturesRelaxToLaplaceAtRateGammaSigma) {
  // Vertices held (gamma = 0), no gas flow (D = 0), straight films, pressures P0 (1 + 0.1 u_b)
  // with P0 = 1e-5. delta_e = kappa_e - (P_left - P_right) / sigma decays as
  // exp(-Gamma sigma t) up to two corrections: the pressures move as the segments change the
  // areas, coupling each film to the dozen films of its two bubbles by about
  // P d^3 / (12 A sigma) each (below 1e-5 here, so below 1e-4 relative on films whose delta is
  // not much smaller than their neighbours'), and forward Euler decays by (1 - Gamma sigma dt)
  // per step, a rate higher by Gamma sigma dt / 2 = 0.25%. A tolerance of 1% of Gamma sigma
  // covers both; films with |delta| below 5% of the largest are left out, as the coupling is
  // relative to the neighbours' delta.
  Froth f = test::random_froth(100, 2, 3);
  std::mt19937_64 rng(8);
  for (int32_t b = 0; b < f.num_bubbles(); ++b)
    f.gas[b] = 1e-5 * (1.0 + 0.1 * (static_cast<double>(rng() >> 11) * 0x1p-53 - 0.5)) *
               bubble_area(f, b);
  ModelParams m;
  m.gamma = 0.0;
  m.D = 0.0;
  const double dt = 0.01, T = 4.0;
  std::vector<double> delta0, deltaT;
  auto deltas = [&](const RateEvaluator& e, std::vector<double>& out) {
    out.resize(f.num_films());
    for (int32_t k = 0; k < f.num_films(); ++k)
      out[k] = f.kappa[k] - (e.pressure()[f.he_bubble[2 * k]] - e.pressure()[f.he_bubble[2 * k + 1]]) / m.sigma;
  };
  const Froth start = f;
  euler_steps(f, m, dt, static_cast<int64_t>(T / dt) + 1, [&](int64_t k, const RateEvaluator& e, const Rates&) {
    if (k == 0) deltas(e, delta0);
    if (k == static_cast<int64_t>(T / dt)) deltas(e, deltaT);
  });
  double largest = 0.0;
  for (double d : delta0) largest = std::max(largest, std::fabs(d));
  int checked = 0;
  double worst_rate = 0.0;
  for (int32_t e = 0; e < f.num_films(); ++e) {
    if (std::fabs(delta0[e]) < 0.05 * largest) continue;  // nearly equal pressures
    ++checked;
    const double rate = -std::log(deltaT[e] / delta0[e]) / T;
    EXPECT_NEAR(rate, m.Gamma * m.sigma, 0.01 * m.Gamma * m.sigma) << "film " << e;
    worst_rate = std::max(worst_rate, std::fabs(rate / (m.Gamma * m.sigma) - 1.0));
  }
  EXPECT_GT(checked, f.num_films() / 2);
  RecordProperty("worst_relative_rate_error", std::to_string(worst_rate));
  std::printf("worst relative rate error %.3g over %d films\n", worst_rate, checked);
  for (int32_t v = 0; v < f.num_vertices(); ++v) EXPECT_EQ(f.x[v], start.x[v]);  // held
}

TEST(Physics, AreaAndGasAreConservedAtEveryStep) {
  // A relaxed random froth with the reference parameters. Areas are recomputed from the
  // geometry, so their sum is the box area to the round-off of N sums over the boundary
  // (relative 1e-12 for 300 bubbles); every film moves gas between its two bubbles by exact
  // negatives, so the total changes only by the round-off of adding N updates (1e-13).
  Froth f = test::random_froth(300, 6, 6);
  const double gas0 = [&] {
    double g = 0.0;
    for (double n : f.gas) g += n;
    return g;
  }();
  double worst_area = 0.0, worst_gas = 0.0;
  euler_steps(f, ModelParams{}, 0.01, 2000, [&](int64_t, const RateEvaluator& e, const Rates&) {
    worst_area = std::max(worst_area, std::fabs(e.total_area() - f.box.area()) / f.box.area());
    worst_gas = std::max(worst_gas, std::fabs(e.total_gas() - gas0) / gas0);
  });
  EXPECT_LT(worst_area, 1e-12);
  EXPECT_LT(worst_gas, 1e-13);
  EXPECT_TRUE(validate(f).valid());
}

namespace {

// Measures dA/dt of every bubble by a central difference over [t1, t2] of a run with the
// reference model from a relaxed froth, and compares it with von Neumann's law.
struct VonNeumann {
  std::vector<int32_t> sides;
  std::vector<double> measured, predicted;
  double max_pressure_deviation = 0.0;
};

VonNeumann measure_von_neumann(Froth f, double relax_t, double t1, double t2) {
  ModelParams relax;
  relax.D = 0.0;
  const double dt = 0.01;
  euler_steps(f, relax, dt, static_cast<int64_t>(relax_t / dt));
  fill_gas(f, 1.0);  // P = 1 everywhere at the start of coarsening, as in MODEL.md §6
  f.time = 0.0;
  const ModelParams m;  // reference: sigma 1, gamma 1, Gamma 0.5, D 0.2
  VonNeumann out;
  std::vector<double> a1;
  euler_steps(f, m, dt, static_cast<int64_t>(t2 / dt) + 1, [&](int64_t k, const RateEvaluator& e, const Rates&) {
    if (k == static_cast<int64_t>(t1 / dt)) a1 = e.area();
    if (k >= static_cast<int64_t>(t1 / dt))
      for (double P : e.pressure()) out.max_pressure_deviation = std::max(out.max_pressure_deviation, std::fabs(P - 1.0));
    if (k == static_cast<int64_t>(t2 / dt)) {
      for (int32_t b = 0; b < f.num_bubbles(); ++b) {
        out.sides.push_back(e.sides()[b]);
        out.measured.push_back((e.area()[b] - a1[b]) / (t2 - t1));
        out.predicted.push_back(std::numbers::pi * m.sigma * m.D * (e.sides()[b] - 6) / 3.0);
      }
    }
  });
  return out;
}

}  // namespace

TEST(Physics, VonNeumannLawHoldsAfterTransients) {
  // Froths where no trigger fires: a hexagonal froth with one T1 (a 5-7-5-7 defect) and a
  // Lloyd-relaxed random froth of 100 bubbles. Each is first relaxed without gas flow (t = 200),
  // given P = 1, then coarsened with the reference parameters; dA/dt is measured over
  // t in [100, 200], after the curvature (rate Gamma sigma = 0.5) and vertex transients.
  // Von Neumann's law assumes P = 1, 120-degree vertices and Laplace curvatures:
  //  - P != 1: dA/dt = (dN/dt - A dP/dt) / P, a relative correction of order |P - 1|, which
  //    stays below 3% here (asserted), so 3% of the predicted rate;
  //  - finite gamma and Gamma: corner angles deviate from 120 degrees by O(D / gamma) and
  //    curvatures lag the pressures; both enter dN/dt = -D sigma (2 pi - sum of turning
  //    angles) additively, allowed as 2.5% of pi sigma D / 3 per bubble.
  // Measured here: worst deviations 1.3% (defect) and 5% (random) of pi sigma D / 3.
  GenerateParams p;
  p.bubbles = 100;
  p.lattice = Lattice::Hex;
  const Froth defect = test::t1_by_rebuild(generate_froth(p), 120);
  const double unit = std::numbers::pi * 1.0 * 0.2 / 3.0;
  int defects = 0;
  for (const Froth& start : {defect, test::random_froth(100, 3, 10)}) {
    const VonNeumann vn = measure_von_neumann(start, 200.0, 100.0, 200.0);
    EXPECT_LT(vn.max_pressure_deviation, 0.03);
    for (size_t b = 0; b < vn.sides.size(); ++b) {
      EXPECT_NEAR(vn.measured[b], vn.predicted[b], 0.03 * std::fabs(vn.predicted[b]) + 0.025 * unit)
          << "bubble " << b << " with " << vn.sides[b] << " sides";
      defects += vn.sides[b] != 6;
    }
  }
  EXPECT_GE(defects, 4 + 20);  // the law was tested on bubbles with n != 6, not only hexagons
}

namespace {

// The order of convergence of `method` on one short trajectory (t = 2 from a straight,
// relaxed random froth: films start to curve, vertices to turn toward 120 degrees, gas to
// flow) at dt = 0.04 ... 0.0025: differences between successive halvings of dt fall as dt^p.
// Returns the least-squares p and the differences.
double measured_order(Integrator& method, std::vector<double>& diff) {
  const Froth start = test::random_froth(50, 9, 6);
  auto state = [&](double dt) {
    Froth f = start;
    test::integrate_steps(f, ModelParams{}, method, dt, std::llround(2.0 / dt));
    return f;
  };
  auto distance = [](const Froth& a, const Froth& b) {
    double d = 0.0;
    for (int32_t v = 0; v < a.num_vertices(); ++v)
      d = std::max(d, norm(a.box.min_image(a.pos(v) - b.pos(v))));
    for (int32_t e = 0; e < a.num_films(); ++e) d = std::max(d, 1e3 * std::fabs(a.kappa[e] - b.kappa[e]));
    for (int32_t k = 0; k < a.num_bubbles(); ++k) d = std::max(d, 1e-2 * std::fabs(a.gas[k] - b.gas[k]));
    return d;
  };
  const std::vector<double> dts = {0.04, 0.02, 0.01, 0.005, 0.0025};
  std::vector<Froth> runs;
  for (double dt : dts) runs.push_back(state(dt));
  diff.clear();
  for (size_t k = 0; k + 1 < runs.size(); ++k) diff.push_back(distance(runs[k], runs[k + 1]));
  // Least-squares slope of log(diff) against log(dt).
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(diff.size());
  for (size_t k = 0; k < diff.size(); ++k) {
    const double x = std::log(dts[k]), y = std::log(diff[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double order = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  std::printf("%s order %.4f (differences %.3g %.3g %.3g %.3g)\n", method.name().c_str(), order, diff[0],
              diff[1], diff[2], diff[3]);
  return order;
}

}  // namespace

TEST(Physics, ForwardEulerConvergesAtFirstOrder) {
  // Forward Euler has p = 1, with a correction of order lambda dt from the fastest rate
  // lambda ~ 2 gamma sigma / l_min of the froth (about 0.5 here, so below 2% at the largest
  // step): the fitted order must be 1 +- 0.05, each halving 2 +- 0.1.
  ForwardEuler euler;
  std::vector<double> diff;
  EXPECT_NEAR(measured_order(euler, diff), 1.0, 0.05);
  for (size_t k = 0; k + 1 < diff.size(); ++k) EXPECT_NEAR(diff[k] / diff[k + 1], 2.0, 0.1);
}

TEST(Physics, HeunConvergesAtSecondOrder) {
  // Heun's method has p = 2; the leading correction to each halving's ratio 4 is again of
  // relative order lambda dt (2% at the largest step), doubled for a ratio of squares: the
  // fitted order must be 2 +- 0.1, each halving 4 +- 0.4.
  Heun heun;
  std::vector<double> diff;
  EXPECT_NEAR(measured_order(heun, diff), 2.0, 0.1);
  for (size_t k = 0; k + 1 < diff.size(); ++k) EXPECT_NEAR(diff[k] / diff[k + 1], 4.0, 0.4);
}

TEST(Physics, HeunConservesAreaAndGasAsEulerDoes) {
  // The same bounds as AreaAndGasAreConservedAtEveryStep: the mean of two rates moves gas by
  // exact negatives per film as each rate does, and areas come from the geometry.
  Froth f = test::random_froth(300, 6, 6);
  double gas0 = 0.0;
  for (double n : f.gas) gas0 += n;
  double worst_area = 0.0, worst_gas = 0.0;
  Heun heun;
  test::integrate_steps(f, ModelParams{}, heun, 0.01, 2000, [&](int64_t, const RateEvaluator& e, const Rates&) {
    worst_area = std::max(worst_area, std::fabs(e.total_area() - f.box.area()) / f.box.area());
    worst_gas = std::max(worst_gas, std::fabs(e.total_gas() - gas0) / gas0);
  });
  EXPECT_LT(worst_area, 1e-12);
  EXPECT_LT(worst_gas, 1e-13);
  EXPECT_TRUE(validate(f).valid());
}

TEST(ModelLevels, StraightIsTheFullModelWithFrozenStraightFilms) {
  // The full model with Gamma = 0 from straight films keeps them straight (dkappa = 0), so it
  // must give the straight level's trajectory to the last bit.
  Froth a = test::random_froth(80, 8, 6);
  std::fill(a.kappa.begin(), a.kappa.end(), 0.0);
  Froth b = a;
  ModelParams frozen, straight;
  frozen.Gamma = 0.0;
  straight.curvature = CurvatureLevel::Straight;
  test::euler_steps(a, frozen, 0.01, 500);
  test::euler_steps(b, straight, 0.01, 500);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.gas, b.gas);
  for (double k : b.kappa) EXPECT_EQ(k, 0.0);
}

TEST(ModelLevels, EquilibratedIsTheLimitOfTheFullModelAsGammaGrows) {
  // The curvatures of the full model lag their Laplace values by a time of order
  // 1 / (Gamma sigma): its trajectory differs from the equilibrated level's by an amount
  // proportional to 1 / Gamma. The equilibrated level itself is one Newton step a step
  // behind the moving state, an error proportional to dt. From a relaxed random froth with
  // straight films, forward Euler to t = 4:
  //  - the equilibrated level's Laplace residual |P_l - P_r - sigma kappa| after its first
  //    step halves with dt (2 +- 0.3 from dt = 0.001 to 0.0005) and stays below 1% of the
  //    largest pressure jump;
  //  - at dt = 0.0005 the dynamic level at Gamma = 2.5 ... 20 (h Gamma (sigma + 2 a sum s)
  //    <= 0.05: stable and accurate) differs from it by a largest vertex position difference
  //    that halves with each doubling of Gamma, 2 +- 0.3, while the equilibrated level's own
  //    change from dt to dt / 2 is below a fifth of the smallest difference.
  const Froth start = test::random_froth(50, 9, 6);
  ModelParams eq;
  eq.curvature = CurvatureLevel::Equilibrated;
  auto equilibrated = [&](double dt, double& residual, double& jump) {
    Froth e = start;
    residual = jump = 0.0;
    test::euler_steps(e, eq, dt, std::llround(4.0 / dt), [&](int64_t k, const RateEvaluator& ev, const Rates& r) {
      EXPECT_EQ(r.kappa_rule, KappaRule::Laplace);
      for (int32_t f = 0; f < e.num_films(); ++f) {
        jump = std::max(jump, std::fabs(ev.pressure()[e.he_bubble[2 * f]] - ev.pressure()[e.he_bubble[2 * f + 1]]));
        if (k > 0) residual = std::max(residual, std::fabs(r.dkappa[f]));
      }
    });
    return e;
  };
  double r1, j1, r2, j2, r3, j3;
  const Froth coarse = equilibrated(0.001, r1, j1);
  const Froth e = equilibrated(0.0005, r2, j2);
  const Froth fine = equilibrated(0.00025, r3, j3);
  std::printf("equilibrated: Laplace residual %.3g, %.3g, %.3g at dt = 0.001, 0.0005, 0.00025 (largest jump %.3g)\n",
              r1, r2, r3, j2);
  EXPECT_NEAR(r1 / r2, 2.0, 0.3);
  EXPECT_NEAR(r2 / r3, 2.0, 0.3);
  EXPECT_LT(r1, 0.01 * j1);
  auto distance = [](const Froth& a, const Froth& b) {
    double worst = 0.0;
    for (int32_t v = 0; v < a.num_vertices(); ++v) worst = std::max(worst, norm(a.box.min_image(a.pos(v) - b.pos(v))));
    return worst;
  };
  std::vector<double> diff;
  for (double G : {2.5, 5.0, 10.0, 20.0}) {
    ModelParams dyn;
    dyn.Gamma = G;
    Froth d = start;
    test::euler_steps(d, dyn, 0.0005, 8000);
    diff.push_back(distance(d, e));
    std::printf("Gamma %g: largest position difference from equilibrated %.4g\n", G, diff.back());
  }
  for (size_t k = 0; k + 1 < diff.size(); ++k) EXPECT_NEAR(diff[k] / diff[k + 1], 2.0, 0.3) << k;
  const double own = distance(fine, e);
  std::printf("equilibrated at dt and dt / 2: %.3g\n", own);
  EXPECT_LT(own, diff.back() / 5.0);
}

TEST(ModelLevels, WithoutDiffusionGasStaysPutAndItsRatesAreZero) {
  Froth f = test::random_froth(80, 8, 6);
  const std::vector<double> gas0 = f.gas;
  ModelParams m;
  m.D = 0.0;
  bool all_zero = true;
  test::euler_steps(f, m, 0.01, 300, [&](int64_t, const RateEvaluator&, const Rates& r) {
    EXPECT_FALSE(r.gas_flows);
    for (double g : r.dgas) all_zero = all_zero && g == 0.0;
  });
  EXPECT_TRUE(all_zero);
  EXPECT_EQ(f.gas, gas0);
}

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
    const double bound = method.shrink_bound(f, r);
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

TEST(Physics, MultirateStopsAStepWhereATriggerIsReached) {
  // Unrelaxed random froths (four seeds) offered slow steps of 1 until a film falls below rc
  // or a bubble below 10 rc^2: the steps that see it coming stop at the substep where it
  // crosses (shorter than offered), and it arrives just past the threshold. A substep moves a
  // fast film's ends by at most 2 * 3 gamma sigma * substep * l (l >= rc), so the film ends
  // above rc (1 - 3 substep) at least, and a watched bubble loses at most a substep's share
  // of its way to 10 rc^2, of at least half that area: the film must arrive above rc / 2 and
  // the bubble above half the T2 area. The trigger is met, not stepped over.
  const ModelParams m;
  int films = 0, bubbles = 0;
  for (uint64_t seed : {12, 13, 14, 15}) {
    Froth f = test::random_froth(200, seed);
    MultirateEuler method(AdaptiveParams{}, m, 1.0);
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
      stopped = stopped || method.stats().stopped_early;
      EXPECT_EQ(method.stats().stopped_early, s.dt < 1.0);
      f.time += s.dt;
    }
    EXPECT_TRUE(triggered) << seed;
    EXPECT_TRUE(stopped) << seed;
  }
  EXPECT_GT(films, 0);
  EXPECT_GT(bubbles, 0);
}
