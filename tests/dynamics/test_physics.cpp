// The continuous dynamics against the physics they must reproduce (MODEL.md §3), each with
// its tolerance and why.
// Forward Euler is the method here; each integrator's own properties (order, error
// control, stiff steps) are tested in test_euler.cpp, test_heun.cpp, test_adaptive.cpp and
// test_multirate.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <limits>
#include <numbers>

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
