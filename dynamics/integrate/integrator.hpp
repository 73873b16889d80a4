// Time integrators of the continuous dynamics (MODEL.md §3). The driver evaluates the rates
// at the start of every step itself (to find triggers and failures before moving), then asks
// the integrator to advance; an integrator with more stages evaluates the others itself, on
// the froth's own arrays (the evolving state: positions, curvatures and gas), and leaves the
// froth at the end of the step.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dynamics/rates.hpp"

namespace froth {
struct VertexMotion;
}

namespace froth {

// What one advance did.
struct StepResult {
  // False when a stage of the step met a state the model cannot evaluate (a film beyond a
  // semicircle, a non-finite value): the step must not be used.
  bool accepted = true;
  // Estimate of the step's local error, the largest over positions (length units); 0 for a
  // method without one.
  double error = 0.0;
  // The step the method proposes next (a fixed-step method: the same).
  double dt_next = 0.0;
  // The step it took (an adaptive method may take less than it was offered).
  double dt = 0.0;
};

// The settings of the adaptive method (scene keys integrator.rtol and so on).
struct AdaptiveParams {
  double rtol = 1e-3;         // relative, on curvatures and gas
  double atol = 1e-3;         // absolute on positions (length units)
  double atol_kappa = 1e-5;   // absolute on curvatures (1 / length)
  double atol_gas = 1e-3;     // absolute on gas
  double max_shrink = 0.25;   // no film shortens, no bubble loses gas, by more than this fraction in a step
  double dt_max = 10.0;       // largest step
  double dt_min = 1e-10;      // a step that must be smaller than this fails
};
// Throws InputError naming the key of the first unusable setting.
void check_adaptive_params(const AdaptiveParams& a);

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Advances positions, curvatures and gas of f by dt. `start` holds the rates at f on entry,
  // evaluated by `eval`. Model time is set by the caller.
  virtual StepResult advance(Froth& f, const Rates& start, RateEvaluator& eval, double dt) = 0;
  // Takes the last advance back (a contact found in the state it made: the driver redoes the
  // step after a process on the state before). `start` and dt are what that advance was given.
  virtual void step_back(Froth& f, const Rates& start, double dt) = 0;
  virtual std::string name() const = 0;
  // Order of accuracy in dt (for reports and convergence tests).
  virtual int order() const = 0;
  // True if the method chooses its own steps (advance's dt is then an upper bound).
  virtual bool adaptive() const { return false; }
  // When set, every advance adds to motion->path[v] an upper bound of the path vertex v
  // travelled and counts in motion->over the vertices that passed motion->limit[v] (the
  // contact screen's budgets, contact.hpp). Ignored while its size does not match the froth.
  void set_motion(VertexMotion* motion) { motion_ = motion; }

 protected:
  VertexMotion* motion_ = nullptr;
};

// Forward Euler (the reference integrator of MODEL.md §3): all state from one evaluation.
class ForwardEuler final : public Integrator {
 public:
  StepResult advance(Froth& f, const Rates& start, RateEvaluator& eval, double dt) override;
  // State minus dt times the rates (not bit for bit the state before: the paper's reference
  // runs were made this way, and changing it would change their trajectories at contacts).
  void step_back(Froth& f, const Rates& start, double dt) override;
  std::string name() const override { return "euler"; }
  int order() const override { return 1; }
};

// Heun's method (the explicit trapezoidal rule), second order at a fixed step: an Euler
// predictor, the rates there, and the step with the mean of the two rates. The difference
// from the Euler step, dt |k2 - k1| / 2, is its error estimate. Two evaluations a step.
class Heun final : public Integrator {
 public:
  StepResult advance(Froth& f, const Rates& start, RateEvaluator& eval, double dt) override;
  // Exact: the state before the step is kept.
  void step_back(Froth& f, const Rates& start, double dt) override;
  std::string name() const override { return "heun"; }
  int order() const override { return 2; }

 private:
  std::vector<double> x0_, y0_, kappa0_, gas0_;
  Rates k2_, mean_;
  ForwardEuler predictor_, corrector_;
};

// Heun's method with its Euler step as the embedded lower-order solution and error control
// (the Heun-Euler pair, orders 2 and 1): the error estimate dt |k2 - k1| / 2 of each
// component is measured against its tolerance (positions: atol; curvatures: atol_kappa +
// rtol |kappa|; gas: atol_gas + rtol N), a step whose largest ratio exceeds 1 is taken again
// smaller, and the next step is 0.9 ratio^(-1/2) times this one (between 0.2 and 5 times).
// Before any of that the step is bounded so that no film shortens by more than max_shrink of
// its length and no bubble loses more than max_shrink of its gas at the rates at its start
// (the step bound): a film cannot jump past the T1 length, nor a bubble's gas past zero, in
// one step, so every trigger of MODEL.md §4 is met within a step of when it is crossed.
// A stage that meets a state the model cannot evaluate is taken again at a quarter of the step.
class AdaptiveHeun final : public Integrator {
 public:
  explicit AdaptiveHeun(const AdaptiveParams& a) : a_(a) {}
  StepResult advance(Froth& f, const Rates& start, RateEvaluator& eval, double dt) override;
  void step_back(Froth& f, const Rates& start, double dt) override;
  std::string name() const override { return "adaptive"; }
  int order() const override { return 2; }
  bool adaptive() const override { return true; }
  // The step bound at f with rates r (infinite if nothing shrinks).
  double shrink_bound(const Froth& f, const Rates& r) const;

 private:
  AdaptiveParams a_;
  std::vector<double> x0_, y0_, kappa0_, gas0_;
  Rates k2_, mean_;
  ForwardEuler predictor_, corrector_;
};

// The integrator called `name`; throws InputError for an unknown name.
std::unique_ptr<Integrator> make_integrator(const std::string& name, const AdaptiveParams& a = {});
// The names make_integrator knows, for messages and help ("euler, heun, adaptive").
const char* integrator_names();

}  // namespace froth
