#include "dynamics/integrate/integrator.hpp"

#include "dynamics/integrate/adaptive.hpp"
#include "dynamics/integrate/euler.hpp"
#include "dynamics/integrate/heun.hpp"
#include "dynamics/integrate/multirate.hpp"
#include "dynamics/motion.hpp"
#include "geometry/errors.hpp"

namespace froth {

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
}

std::unique_ptr<Integrator> make_integrator(const std::string& name, const AdaptiveParams& a,
                                            const ModelParams& m, double dt) {
  if (m.curvature == CurvatureLevel::Equilibrated && (name == "heun" || name == "adaptive"))
    throw InputError("model.curvature = equilibrated works with integrator.method = euler or multirate, not " +
                     name + " (its stages would each need the curvatures solved)");
  if (name == "euler") return std::make_unique<ForwardEuler>();
  if (name == "heun") return std::make_unique<Heun>();
  if (name == "adaptive") {
    check_adaptive_params(a);
    return std::make_unique<AdaptiveHeun>(a);
  }
  if (name == "multirate") {
    check_adaptive_params(a);
    return std::make_unique<MultirateEuler>(a, m, dt);
  }
  throw InputError("integrator.method: unknown integrator '" + name + "' (available: " +
                   integrator_names() + ")");
}

const char* integrator_names() { return "euler, heun, adaptive, multirate"; }

}  // namespace froth
