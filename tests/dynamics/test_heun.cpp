// Heun's method (dynamics/integrate/heun.hpp): its order of convergence, and conservation as
// in forward Euler.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dynamics/convergence.hpp"
#include "dynamics/integrate/heun.hpp"
#include "dynamics/stepper.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

using namespace froth;
using froth::test::measured_order;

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
