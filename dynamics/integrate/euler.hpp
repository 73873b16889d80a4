// Forward Euler (the reference integrator of MODEL.md §3): all state from one evaluation,
//   x += dt v,  kappa += dt dkappa/dt,  N += dt dN/dt
// with the rates of the step's start. At the equilibrated level the curvatures take the
// Newton step to their Laplace values at the start of the step instead (laplace.hpp).
#pragma once

#include <vector>

#include "dynamics/integrate/integrator.hpp"
#include "dynamics/integrate/laplace.hpp"

namespace froth {

class ForwardEuler final : public Integrator {
 public:
  ForwardEuler() : Integrator(Method::Euler) {}
  StepResult advance(Froth& f, const Rates& start, RateEvaluator& eval, double dt) override;
  // State minus dt times the rates (not bit for bit the state before: the paper's reference
  // runs were made this way, and changing it would change their trajectories at contacts).
  void step_back(Froth& f, const Rates& start, double dt) override;
  bool take_back_motion(const Froth& f, const Rates& start, double dt) override;

 private:
  LaplaceSolve laplace_;
  std::vector<double> newton_;  // the equilibrated level's last curvature change
};

}  // namespace froth
