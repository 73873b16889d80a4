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
  if (p.curvature == CurvatureLevel::Equilibrated && p.Gamma == 0.0)
    throw InputError("model.curvature = equilibrated contradicts model.Gamma = 0 (frozen curvatures): "
                     "set Gamma > 0 or choose model.curvature = dynamic");
}

const char* curvature_level_name(CurvatureLevel c) {
  switch (c) {
    case CurvatureLevel::Dynamic: return "dynamic";
    case CurvatureLevel::Straight: return "straight";
    case CurvatureLevel::Equilibrated: return "equilibrated";
  }
  return "dynamic";
}

CurvatureLevel parse_curvature_level(const std::string& text) {
  for (CurvatureLevel c : {CurvatureLevel::Dynamic, CurvatureLevel::Straight, CurvatureLevel::Equilibrated})
    if (text == curvature_level_name(c)) return c;
  throw InputError("model.curvature: unknown level '" + text + "' (dynamic, straight or equilibrated)");
}

}  // namespace froth
