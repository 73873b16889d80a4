// Time integrators of the continuous dynamics (MODEL.md §3). The driver evaluates the rates
// at the start of every step itself (to find triggers and failures before moving), then asks
// the integrator to advance; an integrator with more stages evaluates the others itself, on
// the froth's own arrays (the evolving state: positions, curvatures and gas), and leaves the
// froth at the end of the step.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "dynamics/integrate/laplace.hpp"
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
  // An upper bound of how far any vertex moved in the step (infinite: not known; then the
  // driver bounds it by 3 gamma sigma dt, three unit tensions).
  double reach = std::numeric_limits<double>::infinity();
};

// The settings of the methods that choose their own steps: adaptive (scene keys
// integrator.rtol and so on) and multirate (integrator.fast_factor, integrator.substep).
struct AdaptiveParams {
  double rtol = 1e-3;         // relative, on curvatures and gas
  double atol = 1e-3;         // absolute on positions (length units)
  double atol_kappa = 1e-5;   // absolute on curvatures (1 / length)
  double atol_gas = 1e-3;     // absolute on gas
  double max_shrink = 0.25;   // no film shortens, no bubble loses gas, by more than this fraction in a step
  double dt_max = 10.0;       // largest step
  double dt_min = 1e-10;      // a step that must be smaller than this fails
  double fast_factor = 3.0;   // multirate: films shorter than this times gamma sigma dt are fast
  double substep = 0.5;       // multirate: substeps of at most this times l_min / (gamma sigma)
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
  // After step_back: takes the travel the last advance added to the motion paths (set_motion)
  // back out again, rounded up so that each path stays an upper bound of how far its vertex
  // now is from where the screen last saw it. False (nothing changed) if this method cannot;
  // the caller then counts the way back as travel instead (ContactScreen::add_motion).
  virtual bool take_back_motion(const Froth& /*f*/, const Rates& /*start*/, double /*dt*/) { return false; }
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
  // motion_ if it fits a froth of V vertices, else null.
  VertexMotion* sized_motion(int32_t V) const;
  // The path of one Euler step of size dt, as VertexMotion::travel bounds a displacement but
  // from the velocity: (|vx| + |vy|) dt (1 + 1e-14) >= |v| dt. A step adds travel() +
  // rounding (VertexMotion::rounding) to a vertex's path.
  struct MotionStep {
    double step, rounding;
    MotionStep(double dt, const Box& box);
    double travel(double vx, double vy) const { return step * (std::fabs(vx) + std::fabs(vy)); }
  };
};

// Forward Euler (the reference integrator of MODEL.md §3): all state from one evaluation.
// At the equilibrated level the curvatures take the Newton step to their Laplace values at
// the start of the step instead (laplace.hpp).
class ForwardEuler final : public Integrator {
 public:
  StepResult advance(Froth& f, const Rates& start, RateEvaluator& eval, double dt) override;
  // State minus dt times the rates (not bit for bit the state before: the paper's reference
  // runs were made this way, and changing it would change their trajectories at contacts).
  void step_back(Froth& f, const Rates& start, double dt) override;
  bool take_back_motion(const Froth& f, const Rates& start, double dt) override;
  std::string name() const override { return "euler"; }
  int order() const override { return 1; }

 private:
  LaplaceSolve laplace_;
  std::vector<double> newton_;  // the equilibrated level's last curvature change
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

// Multirate forward Euler: the stiffness of the vertex model is local (a film of length l
// relaxes at a rate of order 2 gamma sigma / l, MODEL.md §7), so only what needs it takes
// small or implicit steps. Each step of size dt (the slow step):
//  - the films shorter than fast_factor gamma sigma dt now, or by the end of the step at
//    their present rate, are fast, and so are their ends (the fast vertices); they take Euler
//    substeps of at most substep l_min / (gamma sigma), l_min the shortest of their films
//    then (not below the fresh-film floor rc / 4), with velocities from their three films,
//    whose other ends and curvatures move on linearly from the start of the step;
//  - the slow vertices take one Euler step from the rates at the start;
//  - the curvatures: the films of bubbles whose breathing mode Euler could not follow take a
//    linearly implicit step together, the others Euler's (laplace.hpp); at the equilibrated
//    level all take the Newton step to their Laplace values;
//  - the gas: Euler's step, with the flux across films between bubbles where the gas is stiff
//    at this step (dt D (S_l / A_l + S_r / A_r) > 1, S the perimeters) divided by that number
//    (the diagonal linearly implicit step); each film still moves as much gas out of one
//    bubble as into the other, so total gas is conserved as in Euler;
//  - the bubbles small enough to reach the T2 area within the step are watched: their area,
//    perimeter and pressure are measured every substep, and their films' gas fluxes and
//    curvatures follow in the substeps.
// The step stops at the end of the substep where a fast film falls below rc (or below the
// fresh floor) or a watched bubble below 10 rc^2, with the slow part advanced to that time:
// no trigger of MODEL.md §4 is stepped over. A substep that meets a film beyond a semicircle
// or a non-finite value, or a step that would end with a film beyond a semicircle, is taken
// again at a quarter. First order; with no fast film and no stiff or watched bubble it is
// forward Euler.
class MultirateEuler final : public Integrator {
 public:
  // dt: the slow step (scene key integrator.dt), which every step tries again.
  MultirateEuler(const AdaptiveParams& a, const ModelParams& m, double dt);
  StepResult advance(Froth& f, const Rates& start, RateEvaluator& eval, double dt) override;
  void step_back(Froth& f, const Rates& start, double dt) override;
  std::string name() const override { return "multirate"; }
  int order() const override { return 1; }
  bool adaptive() const override { return true; }
  // What the last accepted advance did (tests, reports).
  struct Stats {
    int64_t fast_vertices = 0, substeps = 0, watched = 0, stiff_bubbles = 0, solver_iterations = 0;
    bool stopped_early = false;
  };
  const Stats& stats() const { return stats_; }

 private:
  // One try of the step at size h: false if a substep failed (the froth is then restored).
  bool attempt(Froth& f, const Rates& r, const RateEvaluator& eval, double h, double& taken);
  void restore(Froth& f) const;
  // The curvature increments per unit step dk_ for a step h (the stiff ones solved together).
  void curvature_steps(const Froth& f, const Rates& r, const RateEvaluator& eval, double h);
  LaplaceSolve laplace_;
  AdaptiveParams a_;
  ModelParams m_;
  double dt_;
  Stats stats_;
  std::vector<double> x0_, y0_, kappa0_, gas0_, perimeter_, dk_, chord0_;
  std::vector<int32_t> fast_, near_, fast_films_, near_films_, watched_;
  std::vector<uint8_t> film_mark_, vertex_mark_;
  std::vector<double> fvx_, fvy_, fast_d_, watch_area_, fast_path_;
  // The watched bubbles' films (wfilm_of_: per film its index, or -1) and their state in the
  // substeps; watch_of_: per bubble its index among the watched, or -1.
  std::vector<int32_t> wfilm_of_, wfilms_, watch_of_;
  std::vector<double> wq_, wflux0_, ws_, watch_gas_, watch_perim_, watch_P_;
  double fast_reach_ = 0.0;
};

// The integrator called `name`; throws InputError for an unknown name.
// (multirate needs the model's parameters: its fast films and substeps are set by gamma sigma.)
std::unique_ptr<Integrator> make_integrator(const std::string& name, const AdaptiveParams& a = {},
                                            const ModelParams& m = {}, double dt = 0.01);
// The names make_integrator knows, for messages and help ("euler, heun, adaptive, multirate").
const char* integrator_names();

}  // namespace froth
