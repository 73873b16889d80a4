// The adaptive Heun-Euler pair (adaptive.hpp).
#include "dynamics/integrate/adaptive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dynamics/processes/hold.hpp"

namespace froth {

double AdaptiveHeun::shrink_bound(const Froth& f, const Rates& r, const RateEvaluator& eval) const {
  double bound = std::numeric_limits<double>::infinity();
  const ModelParams& m = eval.params();
  const bool blocking = m.t1 == T1Rule::Microscopic;
  const double hold = kHoldLength * m.rc;
  const int32_t E = f.num_films(), F = f.num_bubbles();
  for (int32_t e = 0; e < E; ++e) {
    const int32_t a = f.he_origin[2 * e], b = f.he_origin[2 * e + 1];
    const Vec2 c = f.chord(2 * e);
    const double d2 = dot(c, c);
    // d d/dt = c . (v_b - v_a) / d; the film shortens when that is negative.
    const double rate_d = c.x * (r.vx[b] - r.vx[a]) + c.y * (r.vy[b] - r.vy[a]);  // = d * dd/dt
    if (rate_d < 0.0) bound = std::min(bound, a_.max_shrink * d2 / -rate_d);
    // model.t1 = microscopic: a film whose T1 would be blocked, shortening towards rc, lands
    // at most nine tenths of the way there, so that it comes to rc within the hold's margin
    // (processes/hold.hpp) and is held instead of stepping past rc and being blocked again.
    if (blocking && rate_d < 0.0 && d2 > hold * hold) {
      const double d = std::sqrt(d2), to_rc = 0.9 * (d - m.rc) * d / -rate_d;
      if (to_rc < bound && t1_would_be_blocked(m, f, e, [&](int32_t k) { return eval.area()[k]; }, eval.ell2())) bound = to_rc;
    }
  }
  if (r.gas_flows)
    for (int32_t k = 0; k < F; ++k)
      if (r.dgas[k] < 0.0) bound = std::min(bound, a_.max_shrink * f.gas[k] / -r.dgas[k]);
  return bound;
}

double AdaptiveHeun::error_ratio(const Froth& f, const Rates& k1, double h) const {
  const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
  const Rates& k2 = stages_.k2();
  const std::vector<double>& kappa0 = stages_.start().kappa();
  const std::vector<double>& gas0 = stages_.start().gas();
  double ratio = 0.0;
  const double half = 0.5 * h;
  for (int32_t v = 0; v < V; ++v)
    ratio = std::max(ratio, half * std::max(std::fabs(k2.vx[v] - k1.vx[v]), std::fabs(k2.vy[v] - k1.vy[v])) / a_.atol);
  if (k1.kappa_rule == KappaRule::Rate)
    for (int32_t e = 0; e < E; ++e)
      ratio = std::max(ratio, half * std::fabs(k2.dkappa[e] - k1.dkappa[e]) /
                                  (a_.atol_kappa + a_.rtol * std::fabs(kappa0[e])));
  if (k1.gas_flows)
    for (int32_t b = 0; b < F; ++b)
      ratio = std::max(ratio, half * std::fabs(k2.dgas[b] - k1.dgas[b]) / (a_.atol_gas + a_.rtol * std::fabs(gas0[b])));
  return ratio;
}

StepResult AdaptiveHeun::advance(Froth& f, const Rates& k1, RateEvaluator& eval, double dt) {
  stages_.save(f);
  double h = std::min({dt, a_.dt_max, shrink_bound(f, k1, eval)});
  for (int tries = 0; tries < 60 && h >= a_.dt_min; ++tries) {
    if (!stages_.predict(f, k1, eval, h)) {
      h *= 0.25;
      continue;
    }
    const double ratio = error_ratio(f, k1, h);
    if (!(ratio <= 1.0)) {  // (a NaN ratio is a rejection too)
      h *= std::isfinite(ratio) ? std::max(0.2, 0.9 / std::sqrt(ratio)) : 0.25;
      continue;
    }
    stages_.correct(f, k1, eval, h, motion_);
    const double grow = ratio > 0.0 ? std::min(5.0, std::max(0.2, 0.9 / std::sqrt(ratio))) : 5.0;
    return {true, ratio, std::min(a_.dt_max, h * grow), h};
  }
  return {false, 0.0, h, h};
}

void AdaptiveHeun::step_back(Froth& f, const Rates&, double) { stages_.restore(f); }

}  // namespace froth
