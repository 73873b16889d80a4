// Quasi-static shear (dynamics/run/quasistatic.hpp) against the exact results for a hexagonal
// froth (MODEL.md §8): the energy and stress laws up to the first T1s, where those come, the
// stress back to zero after them, and the sawtooth's period over three periods.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dynamics/run/quasistatic.hpp"
#include "geometry/generate.hpp"
#include "geometry/validate.hpp"

namespace froth {
namespace {

struct Rows : ShearObserver {
  std::vector<ShearRow> rows;
  void row(const ShearRow& r, const Froth& f) override {
    rows.push_back(r);
    EXPECT_TRUE(validate(f).valid()) << "strain " << r.strain;
  }
};

TEST(QuasiStaticShear, AHexagonalFrothFollowsTheExactSawtooth) {
  GenerateParams g;
  g.bubbles = 12;  // 3 x 4 hexagons
  g.mean_area = 1.0;
  g.lattice = Lattice::Hex;
  Froth f = generate_froth(g);
  ModelParams m;  // sigma = gamma = 1, rc = 0.01
  RunParams run;
  run.dt = 0.002;
  run.threads = 1;
  run.validate_steps = 0;
  QuasiStaticParams q;
  const double period = 2.0 / std::sqrt(3.0);
  q.to = 3.0 * period + 0.05;
  q.increment = 0.004;
  q.force_tolerance = 1e-9;
  Rows obs;
  quasi_static_shear(f, m, run, q, obs);
  const double L = std::sqrt(2.0 * g.mean_area / (3.0 * std::sqrt(3.0)));  // the hexagons' edge
  const double G0 = m.sigma / (2.0 * std::sqrt(3.0) * L);
  const double first_t1 = period - m.rc / (0.76 * L);
  // Every row against the law of its period: strain s = strain - k period after the k-th
  // round of T1s (the froth is the same hexagonal froth again, sheared by s). The energy to
  // 1e-12 (its error is second order in the residual force, so round-off is what remains);
  // the stress to 1e-8 G0 (first order in the residual force, 1e-9; measured 1e-9).
  int64_t t1_before = 0;
  std::vector<double> t1_strains;
  int64_t relax_steps = 0;
  for (const ShearRow& r : obs.rows) {
    if (r.t1 > t1_before) t1_strains.push_back(r.strain);
    t1_before = r.t1;
    relax_steps += r.relax_steps;
    const double s = r.strain - static_cast<double>(t1_strains.size()) * period;
    const double law = std::sqrt(1.0 + s * s / 4.0);
    EXPECT_NEAR(r.energy_ratio, law, 1e-12) << "strain " << r.strain;
    EXPECT_NEAR(r.stress_xy, G0 * s / law, 1e-8 * G0) << "strain " << r.strain;
    EXPECT_NEAR(r.n1, s * r.stress_xy, 1e-8 * G0) << "strain " << r.strain;
  }
  // The increments relaxed: the shear is not affine (an affine hexagon has no 120 degree
  // vertices), so every increment took steps.
  EXPECT_GT(relax_steps, static_cast<int64_t>(obs.rows.size()));
  // Three rounds of T1s, each in the first increment past 2/sqrt(3) - rc / (0.76 L) of its
  // period (the films along y shrink at about 0.76 L per unit strain there): the sawtooth's
  // period is 2/sqrt(3) to within one increment.
  ASSERT_EQ(t1_strains.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    const double due = first_t1 + static_cast<double>(k) * period;
    EXPECT_GE(t1_strains[k], due) << k;
    EXPECT_LE(t1_strains[k], due + q.increment + 1e-12) << k;
  }
}

}  // namespace
}  // namespace froth
