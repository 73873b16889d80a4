// Forward Euler (dynamics/integrate/euler.hpp): its order of convergence. (The physics it
// must reproduce, with Euler as the reference method: test_physics.cpp.)
#include <gtest/gtest.h>

#include <vector>

#include "dynamics/convergence.hpp"
#include "dynamics/integrate/euler.hpp"

using namespace froth;
using froth::test::measured_order;

TEST(Physics, ForwardEulerConvergesAtFirstOrder) {
  // Forward Euler has p = 1, with a correction of order lambda dt from the fastest rate
  // lambda ~ 2 gamma sigma / l_min of the froth (about 0.5 here, so below 2% at the largest
  // step): the fitted order must be 1 +- 0.05, each halving 2 +- 0.1.
  ForwardEuler euler;
  std::vector<double> diff;
  EXPECT_NEAR(measured_order(euler, diff), 1.0, 0.05);
  for (size_t k = 0; k + 1 < diff.size(); ++k) EXPECT_NEAR(diff[k] / diff[k + 1], 2.0, 0.1);
}
