// The integrators' interface: the table of methods, the saved state and the factory
// (integrator.hpp).
#include "dynamics/integrate/integrator.hpp"

#include <iterator>
#include <string>

#include "dynamics/integrate/adaptive.hpp"
#include "dynamics/integrate/euler.hpp"
#include "dynamics/integrate/heun.hpp"
#include "dynamics/integrate/multirate.hpp"
#include "dynamics/motion.hpp"
#include "geometry/errors.hpp"

namespace froth {
namespace {

// The methods (Method order): name, summary, order, adaptive, equilibrated. heun and adaptive
// do not work at the equilibrated level: each of their stages would need the curvatures solved.
constexpr MethodInfo kMethods[] = {
    {Method::Euler, "euler", "forward Euler: all state from one evaluation a step (the paper's)", 1, false, true},
    {Method::Heun, "heun", "Heun's method: an Euler predictor, then the step with the mean rates", 2, false, false},
    {Method::Adaptive, "adaptive", "Heun with its Euler step as error estimate: steps meet the tolerances", 2, true, false},
    {Method::Multirate, "multirate", "Euler at dt, substeps for short films, implicit stiff curvatures and gas", 1, true, true},
};
static_assert(static_cast<int>(Method::Multirate) + 1 == std::size(kMethods));

// "a, b, c" of the names of the methods that pass `keep`, with `last` before the last one.
template <class Keep>
std::string join_names(Keep keep, const char* last) {
  std::string names, pending;
  for (const MethodInfo& m : kMethods) {
    if (!keep(m)) continue;
    if (!pending.empty()) names += names.empty() ? pending : ", " + pending;
    pending = m.name;
  }
  return names.empty() ? pending : names + last + pending;
}

}  // namespace

std::span<const MethodInfo> methods() { return kMethods; }

const MethodInfo& method_info(Method m) { return kMethods[static_cast<int>(m)]; }

const MethodInfo* find_method(std::string_view name) {
  for (const MethodInfo& m : kMethods)
    if (name == m.name) return &m;
  return nullptr;
}

const char* integrator_names() {
  static const std::string names = join_names([](const MethodInfo&) { return true; }, ", ");
  return names.c_str();
}

void SavedState::save(const Froth& f) {
  x_ = f.x;  // copies into kept buffers: no allocation once sized
  y_ = f.y;
  kappa_ = f.kappa;
  gas_ = f.gas;
}

void SavedState::restore(Froth& f) const {
  f.x = x_;
  f.y = y_;
  f.kappa = kappa_;
  f.gas = gas_;
}

Integrator::MotionStep::MotionStep(double dt, const Box& box)
    : step(dt * (1.0 + numerics::kBoundRounding)), rounding(VertexMotion::rounding(box)) {}

VertexMotion* Integrator::sized_motion(int32_t V) const {
  return motion_ && motion_->path.size() == static_cast<size_t>(V) &&
                 motion_->block_over.size() == VertexMotion::blocks(V)
             ? motion_
             : nullptr;
}

void check_adaptive_params(const AdaptiveParams& a) {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw InputError(what);
  };
  need(a.rtol >= 0.0 && std::isfinite(a.rtol), "integrator.rtol must be a number >= 0");
  need(a.atol > 0.0 && std::isfinite(a.atol), "integrator.atol must be a positive number");
  need(a.atol_kappa > 0.0 && std::isfinite(a.atol_kappa), "integrator.atol_kappa must be a positive number");
  need(a.atol_gas > 0.0 && std::isfinite(a.atol_gas), "integrator.atol_gas must be a positive number");
  need(a.max_shrink > 0.0 && a.max_shrink < 1.0, "integrator.max_shrink must be between 0 and 1");
  need(a.dt_max > 0.0 && std::isfinite(a.dt_max), "integrator.dt_max must be a positive number");
  need(a.fast_factor > 0.0 && std::isfinite(a.fast_factor), "integrator.fast_factor must be a positive number");
  need(a.substep > 0.0 && a.substep <= 1.0, "integrator.substep must be in (0, 1]");
  need(a.stiff_threshold >= 0.0 && std::isfinite(a.stiff_threshold),
       "integrator.stiff_threshold must be a number >= 0");
  need(a.dt_area >= 0.0 && std::isfinite(a.dt_area), "integrator.dt_area must be a number >= 0");
}

std::unique_ptr<Integrator> make_integrator(const std::string& name, const AdaptiveParams& a,
                                            const ModelParams& m, double dt) {
  const MethodInfo* info = find_method(name);
  if (!info)
    throw InputError("integrator.method: unknown integrator '" + name + "' (available: " + integrator_names() +
                     ")");
  if (m.curvature == CurvatureLevel::Equilibrated && !info->equilibrated)
    throw InputError("model.curvature = equilibrated works with integrator.method = " +
                     join_names([](const MethodInfo& k) { return k.equilibrated; }, " or ") + ", not " + name +
                     " (its stages would each need the curvatures solved)");
  if (info->adaptive) check_adaptive_params(a);
  switch (info->method) {
    case Method::Euler: return std::make_unique<ForwardEuler>();
    case Method::Heun: return std::make_unique<Heun>();
    case Method::Adaptive: return std::make_unique<AdaptiveHeun>(a);
    case Method::Multirate: return std::make_unique<MultirateEuler>(a, m, dt);
  }
  return nullptr;  // (every Method is a case above)
}

}  // namespace froth
