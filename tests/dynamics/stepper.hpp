// Stepping a froth with forward Euler in tests, without the run driver.
#pragma once

#include <functional>

#include "dynamics/integrate/integrator.hpp"
#include "dynamics/rates.hpp"

namespace froth::test {

// Takes n Euler steps of size dt; calls each(step, evaluator) after every evaluation (before
// the step is applied) if given. Fails the test if a trigger or a failure shows up.
inline void euler_steps(Froth& f, const ModelParams& p, double dt, int64_t n,
                        const std::function<void(int64_t, const RateEvaluator&, const Rates&)>& each = {}) {
  RateEvaluator eval(p);
  Rates r;
  ForwardEuler euler;
  const int64_t first = static_cast<int64_t>(std::llround(f.time / dt));
  for (int64_t k = 0; k < n; ++k) {
    eval.evaluate(f, r);
    if (eval.flags().failed() || eval.flags().triggered())
      throw std::runtime_error("trigger or failure at step " + std::to_string(k));
    if (each) each(k, eval, r);
    euler.advance(f, r, eval, dt);
    f.time = static_cast<double>(first + k + 1) * dt;
  }
}

}  // namespace froth::test
