// Stepping a froth with an integrator (forward Euler unless told) in tests, without the run
// driver.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

#include "dynamics/integrate/euler.hpp"
#include "dynamics/rates.hpp"

namespace froth::test {

// Takes n steps of size dt with integrator `method`; calls each(step, evaluator) after every
// evaluation (before the step is applied) if given. Fails the test if a trigger or a failure
// shows up, a stage of a step is refused, or a step ends before dt (a method that stops at an
// event).
inline void integrate_steps(Froth& f, const ModelParams& p, Integrator& method, double dt, int64_t n,
                            const std::function<void(int64_t, const RateEvaluator&, const Rates&)>& each = {}) {
  RateEvaluator eval(p);
  Rates r;
  const int64_t first = static_cast<int64_t>(std::llround(f.time / dt));
  for (int64_t k = 0; k < n; ++k) {
    eval.evaluate(f, r);
    if (eval.flags().failed() || eval.flags().triggered())
      throw std::runtime_error("trigger or failure at step " + std::to_string(k) + ": short films " +
                               std::to_string(eval.flags().short_films) + ", small bubbles " +
                               std::to_string(eval.flags().small_bubbles) + ", beyond a semicircle " +
                               std::to_string(eval.flags().beyond_semicircle) + ", bad areas " +
                               std::to_string(eval.flags().bad_area) + ", not finite " +
                               std::to_string(eval.flags().not_finite));
    if (each) each(k, eval, r);
    const StepResult taken = method.advance(f, r, eval, dt);
    if (!taken.accepted) throw std::runtime_error("a stage of step " + std::to_string(k) + " failed");
    if (taken.dt != dt) throw std::runtime_error("step " + std::to_string(k) + " was cut short");
    f.time = static_cast<double>(first + k + 1) * dt;
  }
}

// The same with forward Euler.
inline void euler_steps(Froth& f, const ModelParams& p, double dt, int64_t n,
                        const std::function<void(int64_t, const RateEvaluator&, const Rates&)>& each = {}) {
  ForwardEuler euler;
  integrate_steps(f, p, euler, dt, n, each);
}

}  // namespace froth::test
