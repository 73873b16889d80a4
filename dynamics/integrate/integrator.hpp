// Time integrators of the continuous dynamics (MODEL.md §3): the interface every method
// implements, the table of the methods (their names are spelled there and nowhere else), the
// saved copy of the integrated state, and the factory. The driver evaluates the rates at the
// start of every step itself (to find triggers and failures before moving), then asks the
// integrator to advance; an integrator with more stages evaluates the others itself, on the
// froth's own arrays (the integrated state: positions, curvatures and gas), and leaves the
// froth at the end of the step. The methods: euler.hpp, heun.hpp, adaptive.hpp, multirate.hpp.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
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
  // Estimate of the step's local error: Heun the largest over positions (length units),
  // adaptive the largest ratio of an error to its tolerance; 0 for a method without one.
  double error = 0.0;
  // The step the method proposes next (a fixed-step method: the same).
  double dt_next = 0.0;
  // The step it took (an adaptive method may take less than it was offered).
  double dt = 0.0;
  // An upper bound of how far any vertex moved in the step (infinite: not known; then the
  // driver bounds it by 3 gamma sigma dt, three unit tensions, but under
  // model.t1 = microscopic, whose held films can take a vertex faster).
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
  // multirate: the stiff curvatures' implicit step sees how the vertices and the gas move
  // their Laplace values over the step (multirate.cpp, laplace_drift); false: the step before.
  bool drift = true;
  // multirate: the bubbles whose films take the implicit curvature step, those whose breathing
  // mode's h Gamma a_b sum s exceeds this (0: every bubble).
  double stiff_threshold = 0.75;
  // multirate: the mean bubble area at which the slow step is integrator.dt; in a froth of
  // mean area <A> it is dt sqrt(<A> / dt_area) (every length of the froth, so every
  // relaxation time of its films, goes as sqrt(<A>)), at most dt_max. 0: always dt.
  double dt_area = 0.0;
  // multirate: false: a step ends at the first substep where a trigger of MODEL.md §4 is
  // crossed (the process comes at once, the step is cut short); true: the fast vertices and
  // watched films of the cluster that crossed it wait there, their slow neighbours and the
  // rest of the froth go on to the end of the step, and the process comes at the step's end
  // (at most one slow step late), so that the steps are not cut by a froth's many triggers.
  bool trigger_wait = false;
};
// Throws InputError naming the key of the first unusable setting.
void check_adaptive_params(const AdaptiveParams& a);

// The methods, in the order of the table below.
enum class Method : uint8_t { Euler, Heun, Adaptive, Multirate };

// One row of the table of methods: what the factory, the messages and the help know of it.
struct MethodInfo {
  Method method;
  const char* name;     // its value of the scene key integrator.method
  const char* summary;  // one line saying what it is (for help text)
  int order;            // order of accuracy in dt
  bool adaptive;        // chooses its own steps (advance's dt is then an upper bound)
  bool equilibrated;    // works at model.curvature = equilibrated (its stages need no solve each)
};
// Every method, in Method order.
std::span<const MethodInfo> methods();
const MethodInfo& method_info(Method m);
// The method called `name`, or null.
const MethodInfo* find_method(std::string_view name);
// The names, for messages and help: "euler, heun, adaptive, multirate".
const char* integrator_names();

// The integrated state of a froth saved at a step's start: its vertex positions x, y (length,
// in the box), film curvatures kappa (1 / length, signed as in arc.hpp) and bubble gas N,
// copied into kept buffers (no allocation once sized). restore() writes them back bit for
// bit: the froth's topology must be the one saved (no process in between).
class SavedState {
 public:
  void save(const Froth& f);
  void restore(Froth& f) const;
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  const std::vector<double>& kappa() const { return kappa_; }
  const std::vector<double>& gas() const { return gas_; }

 private:
  std::vector<double> x_, y_, kappa_, gas_;
};

class Integrator {
 public:
  explicit Integrator(Method m) : info_(&method_info(m)) {}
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
  // the caller then counts the way back as travel instead.
  virtual bool take_back_motion(const Froth& /*f*/, const Rates& /*start*/, double /*dt*/) { return false; }
  // The first step of a run from f at the scene's step dt (a resume takes its checkpoint's).
  virtual double first_step(const Froth& /*f*/, double dt) const { return dt; }
  // The method's row of the table.
  const MethodInfo& info() const { return *info_; }
  std::string name() const { return info_->name; }
  // Order of accuracy in dt (for reports and convergence tests).
  int order() const { return info_->order; }
  // True if the method chooses its own steps (advance's dt is then an upper bound).
  bool adaptive() const { return info_->adaptive; }
  // When set, every advance adds to motion->path[v] an upper bound of the path vertex v
  // travelled and counts in motion->over the vertices that passed motion->limit[v] (the
  // contact screen's budgets, motion.hpp). Ignored while its size does not match the froth.
  void set_motion(VertexMotion* motion) { motion_ = motion; }

 protected:
  VertexMotion* motion_ = nullptr;
  // motion_ if it fits a froth of V vertices, else null.
  VertexMotion* sized_motion(int32_t V) const;
  // Vertex v of f moved to (x, y), wrapped into the box if it left it (box: f's).
  static void place(const Box& box, Froth& f, int32_t v, double x, double y) {
    if (!box.contains({x, y})) {
      const Vec2 w = box.wrap({x, y});
      x = w.x;
      y = w.y;
    }
    f.x[v] = x;
    f.y[v] = y;
  }
  // The path of one Euler step of size dt, as VertexMotion::travel bounds a displacement but
  // from the velocity: (|vx| + |vy|) dt (1 + 1e-14) >= |v| dt. A step adds travel() +
  // rounding (VertexMotion::rounding) to a vertex's path.
  struct MotionStep {
    double step, rounding;
    MotionStep(double dt, const Box& box);
    double travel(double vx, double vy) const { return step * (std::fabs(vx) + std::fabs(vy)); }
  };

 private:
  const MethodInfo* info_;
};

// The integrator called `name`; throws InputError for an unknown name, or for a method that
// does not work at the model's curvature level. a: the settings of adaptive and multirate
// (checked for those), m and dt: multirate's (its fast films and substeps are set by
// gamma sigma, and dt is the slow step it tries every step).
std::unique_ptr<Integrator> make_integrator(const std::string& name, const AdaptiveParams& a = {},
                                            const ModelParams& m = {}, double dt = 0.01);

}  // namespace froth
