// Heun's method (the explicit trapezoidal rule), second order at a fixed step: an Euler
// predictor, the rates k2 there, and the step with the mean (k1 + k2) / 2 of those and the
// start's rates k1. The difference from the Euler step, dt |k2 - k1| / 2, is its error
// estimate (StepResult::error, the largest over the position components). Two evaluations a
// step. The adaptive pair (adaptive.hpp) takes the same two stages (HeunStages).
#pragma once

#include "dynamics/integrate/euler.hpp"
#include "dynamics/integrate/integrator.hpp"

namespace froth {

// The stages of a Heun step, from the state saved at its start: the predictor (an Euler step
// of h with k1, the rates k2 there, and the state back at the start) and the corrector (the
// Euler step of h with the mean rates). Kept buffers: no allocation once sized.
class HeunStages {
 public:
  void save(const Froth& f) { start_.save(f); }
  // f must be at the saved state; leaves it there. False if the predicted state could not be
  // evaluated (a film beyond a semicircle, a non-finite value): k2 is not usable then.
  bool predict(Froth& f, const Rates& k1, RateEvaluator& eval, double h);
  // The step of h with (k1 + k2) / 2 from the saved state f is at, adding to the motion paths
  // if `motion` is set (Integrator::set_motion).
  void correct(Froth& f, const Rates& k1, RateEvaluator& eval, double h, VertexMotion* motion);
  void restore(Froth& f) const { start_.restore(f); }
  const SavedState& start() const { return start_; }
  const Rates& k2() const { return k2_; }

 private:
  SavedState start_;
  Rates k2_, mean_;
  ForwardEuler predictor_, corrector_;
};

class Heun final : public Integrator {
 public:
  Heun() : Integrator(Method::Heun) {}
  StepResult advance(Froth& f, const Rates& start, RateEvaluator& eval, double dt) override;
  // Exact: the state before the step is kept.
  void step_back(Froth& f, const Rates& start, double dt) override;

 private:
  HeunStages stages_;
};

}  // namespace froth
