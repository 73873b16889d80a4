#include "dynamics/integrate/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dynamics/parallel.hpp"
#include "dynamics/motion.hpp"
#include "geometry/errors.hpp"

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

Integrator::MotionStep::MotionStep(double dt, const Box& box)
    : step(dt * (1.0 + numerics::kBoundRounding)), rounding(VertexMotion::rounding(box)) {}

VertexMotion* Integrator::sized_motion(int32_t V) const {
  return motion_ && motion_->path.size() == static_cast<size_t>(V) &&
                 motion_->block_over.size() == VertexMotion::blocks(V)
             ? motion_
             : nullptr;
}

StepResult ForwardEuler::advance(Froth& f, const Rates& r, RateEvaluator& eval, double dt) {
  const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
  if (r.kappa_rule == KappaRule::Laplace) {  // the Newton step, at the state of the step's start
    const double sigma = eval.params().sigma;
    laplace_.slopes(f);
    laplace_.solve(f, eval, r.dkappa, sigma, 1.0, 0.0, sigma, newton_);
  }
  const Box box = f.box;
  auto move = [&](int32_t v) {
    double x = f.x[v] + dt * r.vx[v], y = f.y[v] + dt * r.vy[v];
    if (!box.contains({x, y})) {
      const Vec2 w = box.wrap({x, y});
      x = w.x;
      y = w.y;
    }
    f.x[v] = x;
    f.y[v] = y;
  };
  VertexMotion* m = sized_motion(V);
  int64_t over = 0;
  const MotionStep ms(dt, box);
  maybe_parallel(F > kParallelBubbles, [&] {
    if (m) {
      double* path = m->path.data();
      const float* limit = m->limit.data();
      uint8_t* block_over = m->block_over.data();
      const int32_t K = VertexMotion::kBlock, blocks = static_cast<int32_t>(VertexMotion::blocks(V));
#pragma omp for schedule(static) nowait reduction(+ : over)
      for (int32_t blk = 0; blk < blocks; ++blk) {
        const int32_t end = std::min(V, (blk + 1) * K);
        int64_t local = 0;
        for (int32_t v = blk * K; v < end; ++v) {
          move(v);
          const double p = path[v] + ms.travel(r.vx[v], r.vy[v]) + ms.rounding;
          path[v] = p;
          local += p > static_cast<double>(limit[v]);
        }
        if (local) {
          block_over[blk] = 1;
          over += local;
        }
      }
    } else {
#pragma omp for schedule(static) nowait
      for (int32_t v = 0; v < V; ++v) move(v);
    }
    if (r.kappa_rule == KappaRule::Rate) {
#pragma omp for schedule(static) nowait
      for (int32_t e = 0; e < E; ++e) f.kappa[e] += dt * r.dkappa[e];
    } else if (r.kappa_rule == KappaRule::Laplace) {
#pragma omp for schedule(static) nowait
      for (int32_t e = 0; e < E; ++e) f.kappa[e] += newton_[e];
    }
    if (r.gas_flows) {
#pragma omp for schedule(static) nowait
      for (int32_t b = 0; b < F; ++b) f.gas[b] += dt * r.dgas[b];
    }
  });
  if (m) m->over += over;
  // Every vertex moved by dt |v| <= dt max |v| (with a margin for the rounding of both).
  return {true, 0.0, dt, dt, dt * eval.max_speed() * (1.0 + numerics::kReachMargin) + ms.rounding};
}

bool ForwardEuler::take_back_motion(const Froth& f, const Rates& r, double dt) {
  const int32_t V = f.num_vertices();
  VertexMotion* m = sized_motion(V);
  if (!m) return false;
  // advance() left p1 = (p0 + a) rounded, a = travel(v); p1 - a + slack >= p0 + (the distance
  // between where step_back left the vertex and where it was before the step): the slack
  // covers the three roundings of p0 + a, of the subtraction and of a (each at most an ulp,
  // 2.2e-16 of |p1|, and of a) and the step back's own rounding of the coordinates (two
  // roundings of at most the box size: within ms.rounding).
  const MotionStep ms(dt, f.box);
  for (int32_t v = 0; v < V; ++v) {
    const double a = ms.travel(r.vx[v], r.vy[v]) + ms.rounding;
    const double p1 = m->path[v];
    m->path[v] = (p1 - a) + (1e-15 * (std::fabs(p1) + a) + 2.0 * ms.rounding);
  }
  return true;
}

void ForwardEuler::step_back(Froth& f, const Rates& r, double dt) {
  const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
  for (int32_t v = 0; v < V; ++v) {
    const Vec2 w = f.box.wrap({f.x[v] - dt * r.vx[v], f.y[v] - dt * r.vy[v]});
    f.x[v] = w.x;
    f.y[v] = w.y;
  }
  if (r.kappa_rule == KappaRule::Rate)
    for (int32_t e = 0; e < E; ++e) f.kappa[e] -= dt * r.dkappa[e];
  else if (r.kappa_rule == KappaRule::Laplace)
    for (int32_t e = 0; e < E; ++e) f.kappa[e] -= newton_[e];
  if (r.gas_flows)
    for (int32_t b = 0; b < F; ++b) f.gas[b] -= dt * r.dgas[b];
}

StepResult Heun::advance(Froth& f, const Rates& k1, RateEvaluator& eval, double dt) {
  x0_ = f.x;  // copies into kept buffers: no allocation once sized
  y0_ = f.y;
  kappa0_ = f.kappa;
  gas0_ = f.gas;
  predictor_.advance(f, k1, eval, dt);  // no motion budget: only the final state counts
  eval.evaluate(f, k2_);
  const bool ok = !eval.flags().failed();
  f.x = x0_;
  f.y = y0_;
  f.kappa = kappa0_;
  f.gas = gas0_;
  double err = 0.0;
  for (int32_t v = 0; v < f.num_vertices(); ++v)
    err = std::max(err, std::max(std::fabs(k2_.vx[v] - k1.vx[v]), std::fabs(k2_.vy[v] - k1.vy[v])));
  mean_rates(f, k1, k2_, mean_);
  corrector_.set_motion(motion_);
  corrector_.advance(f, mean_, eval, dt);
  return {ok, 0.5 * dt * err, dt, dt};
}

void Heun::step_back(Froth& f, const Rates&, double) {
  f.x = x0_;
  f.y = y0_;
  f.kappa = kappa0_;
  f.gas = gas0_;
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

double AdaptiveHeun::shrink_bound(const Froth& f, const Rates& r) const {
  double bound = std::numeric_limits<double>::infinity();
  const int32_t E = f.num_films(), F = f.num_bubbles();
  for (int32_t e = 0; e < E; ++e) {
    const int32_t a = f.he_origin[2 * e], b = f.he_origin[2 * e + 1];
    const Vec2 c = f.chord(2 * e);
    const double d2 = dot(c, c);
    // d d/dt = c . (v_b - v_a) / d; the film shortens when that is negative.
    const double rate_d = c.x * (r.vx[b] - r.vx[a]) + c.y * (r.vy[b] - r.vy[a]);  // = d * dd/dt
    if (rate_d < 0.0) bound = std::min(bound, a_.max_shrink * d2 / -rate_d);
  }
  if (r.gas_flows)
    for (int32_t k = 0; k < F; ++k)
      if (r.dgas[k] < 0.0) bound = std::min(bound, a_.max_shrink * f.gas[k] / -r.dgas[k]);
  return bound;
}

StepResult AdaptiveHeun::advance(Froth& f, const Rates& k1, RateEvaluator& eval, double dt) {
  x0_ = f.x;
  y0_ = f.y;
  kappa0_ = f.kappa;
  gas0_ = f.gas;
  auto restore = [&] {
    f.x = x0_;
    f.y = y0_;
    f.kappa = kappa0_;
    f.gas = gas0_;
  };
  const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
  double h = std::min({dt, a_.dt_max, shrink_bound(f, k1)});
  for (int tries = 0; tries < 60 && h >= a_.dt_min; ++tries) {
    predictor_.advance(f, k1, eval, h);
    eval.evaluate(f, k2_);
    const bool ok = !eval.flags().failed();
    restore();
    if (!ok) {
      h *= 0.25;
      continue;
    }
    // The largest error ratio over every component.
    double ratio = 0.0;
    const double half = 0.5 * h;
    for (int32_t v = 0; v < V; ++v)
      ratio = std::max(ratio, half * std::max(std::fabs(k2_.vx[v] - k1.vx[v]), std::fabs(k2_.vy[v] - k1.vy[v])) / a_.atol);
    if (k1.kappa_rule == KappaRule::Rate)
      for (int32_t e = 0; e < E; ++e)
        ratio = std::max(ratio, half * std::fabs(k2_.dkappa[e] - k1.dkappa[e]) /
                                    (a_.atol_kappa + a_.rtol * std::fabs(kappa0_[e])));
    if (k1.gas_flows)
      for (int32_t b = 0; b < F; ++b)
        ratio = std::max(ratio, half * std::fabs(k2_.dgas[b] - k1.dgas[b]) / (a_.atol_gas + a_.rtol * std::fabs(gas0_[b])));
    if (!(ratio <= 1.0)) {  // (a NaN ratio is a rejection too)
      h *= std::isfinite(ratio) ? std::max(0.2, 0.9 / std::sqrt(ratio)) : 0.25;
      continue;
    }
    mean_rates(f, k1, k2_, mean_);
    corrector_.set_motion(motion_);
    corrector_.advance(f, mean_, eval, h);
    const double grow = ratio > 0.0 ? std::min(5.0, std::max(0.2, 0.9 / std::sqrt(ratio))) : 5.0;
    return {true, ratio, std::min(a_.dt_max, h * grow), h};
  }
  return {false, 0.0, h, h};
}

void AdaptiveHeun::step_back(Froth& f, const Rates&, double) {
  f.x = x0_;
  f.y = y0_;
  f.kappa = kappa0_;
  f.gas = gas0_;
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
