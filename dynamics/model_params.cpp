#include "dynamics/model_params.hpp"

#include <cmath>

#include "geometry/errors.hpp"

namespace froth {

void check_model_params(const ModelParams& p) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(std::string("model parameter ") + name + " must be positive and finite");
  };
  auto non_negative = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw InputError(std::string("model parameter ") + name + " must be >= 0 and finite");
  };
  positive(p.sigma, "sigma");
  positive(p.rc, "rc");
  non_negative(p.gamma, "gamma");  // 0 holds the vertices fixed
  non_negative(p.Gamma, "Gamma");  // 0 freezes the curvatures
  non_negative(p.D, "D");
  positive(p.fresh_time, "fresh_time");  // 0: a new film of length rc flips back at once
  if (!std::isfinite(p.shear.rate) || !std::isfinite(p.shear.amplitude) || !std::isfinite(p.shear.period))
    throw InputError("shear.rate, shear.amplitude and shear.period must be finite");
  if (!(p.shear.pe >= 0.0) || !std::isfinite(p.shear.pe))
    throw InputError("shear.pe must be >= 0 and finite");
  if (p.shear.pe > 0.0 && (p.shear.rate != 0.0 || p.D == 0.0))
    throw InputError("shear.pe sets the rate from the coarsening: it needs model.D > 0 and shear.rate = 0");
  if (!(p.shear.max_strain_step > 0.0) || !std::isfinite(p.shear.max_strain_step))
    throw InputError("shear.max_strain_step must be positive and finite");
  if (p.shear.amplitude != 0.0 && !(p.shear.period > 0.0))
    throw InputError("shear.amplitude needs shear.period > 0 (the oscillation's period)");
  if (!std::isfinite(p.shear.max_rate()))
    throw InputError("shear.amplitude / shear.period is too large: the strain rate overflows");
  if (p.curvature == CurvatureLevel::Equilibrated && p.Gamma == 0.0)
    throw InputError("model.curvature = equilibrated contradicts model.Gamma = 0 (frozen curvatures): "
                     "set Gamma > 0 or choose model.curvature = dynamic");
}

double ShearFlow::strain_between(double t0, double t1) const {
  double d = rate * (t1 - t0);
  if (amplitude != 0.0) {
    const double w = 2.0 * M_PI / period;
    d += amplitude * (std::sin(w * t1) - std::sin(w * t0));
  }
  return d;
}

const char* curvature_level_name(CurvatureLevel c) {
  switch (c) {
    case CurvatureLevel::Dynamic: return "dynamic";
    case CurvatureLevel::Straight: return "straight";
    case CurvatureLevel::Equilibrated: return "equilibrated";
  }
  return "dynamic";
}

const char* t1_rule_name(T1Rule r) { return r == T1Rule::Microscopic ? "microscopic" : "all"; }

T1Rule parse_t1_rule(const std::string& text) {
  for (T1Rule r : {T1Rule::All, T1Rule::Microscopic})
    if (text == t1_rule_name(r)) return r;
  throw InputError("model.t1: unknown rule '" + text + "' (all or microscopic)");
}

CurvatureLevel parse_curvature_level(const std::string& text) {
  for (CurvatureLevel c : {CurvatureLevel::Dynamic, CurvatureLevel::Straight, CurvatureLevel::Equilibrated})
    if (text == curvature_level_name(c)) return c;
  throw InputError("model.curvature: unknown level '" + text + "' (dynamic, straight or equilibrated)");
}

}  // namespace froth
