// The order of convergence of an integrator, measured on one trajectory (the convergence
// tests of test_euler.cpp, test_heun.cpp and test_multirate.cpp).
#pragma once

#include <cmath>
#include <cstdio>
#include <vector>

#include "dynamics/integrate/integrator.hpp"
#include "dynamics/stepper.hpp"
#include "support.hpp"

namespace froth::test {

// The order of convergence of `method` on one short trajectory (t = 2 from a straight,
// relaxed random froth: films start to curve, vertices to turn toward 120 degrees, gas to
// flow) at dt = 0.04 ... 0.0025: differences between successive halvings of dt fall as dt^p.
// Returns the least-squares p and the differences.
inline double measured_order(Integrator& method, std::vector<double>& diff) {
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

}  // namespace froth::test
