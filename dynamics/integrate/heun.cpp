// Heun's method and the stages it shares with the adaptive pair (heun.hpp).
#include "dynamics/integrate/heun.hpp"

#include <algorithm>
#include <cmath>

#include "dynamics/processes/hold.hpp"

namespace froth {
namespace {

// Heun's rates: the mean of the rates at the start (a) and at the Euler predictor (b).
void mean_rates(const Froth& f, const Rates& a, const Rates& b, Rates& mean) {
  mean.resize(f);
  const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
  for (int32_t v = 0; v < V; ++v) {
    mean.vx[v] = 0.5 * (a.vx[v] + b.vx[v]);
    mean.vy[v] = 0.5 * (a.vy[v] + b.vy[v]);
  }
  mean.kappa_rule = a.kappa_rule;
  mean.gas_flows = a.gas_flows;
  if (a.kappa_rule == KappaRule::Rate)
    for (int32_t e = 0; e < E; ++e) mean.dkappa[e] = 0.5 * (a.dkappa[e] + b.dkappa[e]);
  if (a.gas_flows)
    for (int32_t k = 0; k < F; ++k) mean.dgas[k] = 0.5 * (a.dgas[k] + b.dgas[k]);
}

}  // namespace

bool HeunStages::predict(Froth& f, const Rates& k1, RateEvaluator& eval, double h) {
  predictor_.advance(f, k1, eval, h);  // no motion budget: only the final state counts
  eval.evaluate(f, k2_);
  const bool ok = !eval.flags().failed();
  start_.restore(f);
  return ok;
}

void HeunStages::correct(Froth& f, const Rates& k1, RateEvaluator& eval, double h, VertexMotion* motion) {
  mean_rates(f, k1, k2_, mean_);
  // The films held at the start stay held in the mean rates, on their chords at the start: the
  // corrector, an Euler step from there, then cannot shorten them (the mean of two held rates
  // on two different chords could, by a little).
  hold_all(k1.held.size(), eval.params().gamma * eval.params().sigma, [&](size_t i) {
    const int32_t e = k1.held[i], u = f.he_origin[2 * e], v = f.he_origin[2 * e + 1];
    const Vec2 c = f.box.min_image(f.pos(v) - f.pos(u));
    return hold_film(c.x, c.y, mean_.vx[u], mean_.vy[u], mean_.vx[v], mean_.vy[v]);
  });
  corrector_.set_motion(motion);
  corrector_.advance(f, mean_, eval, h);
}

StepResult Heun::advance(Froth& f, const Rates& k1, RateEvaluator& eval, double dt) {
  stages_.save(f);
  const bool ok = stages_.predict(f, k1, eval, dt);
  const Rates& k2 = stages_.k2();
  double err = 0.0;
  for (int32_t v = 0; v < f.num_vertices(); ++v)
    err = std::max(err, std::max(std::fabs(k2.vx[v] - k1.vx[v]), std::fabs(k2.vy[v] - k1.vy[v])));
  stages_.correct(f, k1, eval, dt, motion_);
  return {ok, 0.5 * dt * err, dt, dt};
}

void Heun::step_back(Froth& f, const Rates&, double) { stages_.restore(f); }

}  // namespace froth
