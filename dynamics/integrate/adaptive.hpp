// Heun's method with its Euler step as the embedded lower-order solution and error control
// (the Heun-Euler pair, orders 2 and 1): the error estimate dt |k2 - k1| / 2 of each
// component is measured against its tolerance (positions: atol; curvatures: atol_kappa +
// rtol |kappa|; gas: atol_gas + rtol N), a step whose largest ratio exceeds 1 is taken again
// smaller, and the next step is 0.9 ratio^(-1/2) times this one (between 0.2 and 5 times).
// Before any of that the step is bounded so that no film shortens by more than max_shrink of
// its length and no bubble loses more than max_shrink of its gas at the rates at its start
// (the step bound): a film cannot jump past the T1 length, nor a bubble's gas past zero, in
// one step, so every trigger of MODEL.md §4 is met within a step of when it is crossed.
// A stage that meets a state the model cannot evaluate is taken again at a quarter of the
// step. StepResult::error is the accepted step's largest ratio.
#pragma once

#include "dynamics/integrate/heun.hpp"
#include "dynamics/integrate/integrator.hpp"

namespace froth {

class AdaptiveHeun final : public Integrator {
 public:
  explicit AdaptiveHeun(const AdaptiveParams& a) : Integrator(Method::Adaptive), a_(a) {}
  StepResult advance(Froth& f, const Rates& start, RateEvaluator& eval, double dt) override;
  // Exact: the state before the step is kept.
  void step_back(Froth& f, const Rates& start, double dt) override;
  // The step bound at f with rates r (model time; infinite if nothing shrinks).
  double shrink_bound(const Froth& f, const Rates& r, const RateEvaluator& eval) const;

 private:
  // The largest ratio of a component's error estimate h |k2 - k1| / 2 to its tolerance.
  double error_ratio(const Froth& f, const Rates& k1, double h) const;
  AdaptiveParams a_;
  HeunStages stages_;
};

}  // namespace froth
