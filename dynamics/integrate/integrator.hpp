// Time integrators of the continuous dynamics. The driver evaluates the rates at the start of
// every step itself (to find triggers and failures before moving), then asks the integrator
// to advance; an integrator with more stages evaluates the others itself.
#pragma once

#include <memory>
#include <string>

#include "dynamics/rates.hpp"

namespace froth {
struct VertexMotion;
}

namespace froth {

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Advances positions, curvatures and gas of f by dt. `start` holds the rates at f on entry,
  // evaluated by `eval`. Model time is set by the caller.
  virtual void advance(Froth& f, const Rates& start, RateEvaluator& eval, double dt) = 0;
  virtual std::string name() const = 0;
  // Order of accuracy in dt (for reports and convergence tests).
  virtual int order() const = 0;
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
  void advance(Froth& f, const Rates& start, RateEvaluator& eval, double dt) override;
  std::string name() const override { return "euler"; }
  int order() const override { return 1; }
};

// The integrator called `name`; throws InputError for an unknown name.
std::unique_ptr<Integrator> make_integrator(const std::string& name);

}  // namespace froth
