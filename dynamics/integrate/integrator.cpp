#include "dynamics/integrate/integrator.hpp"

#include <algorithm>
#include <cmath>

#include "dynamics/parallel.hpp"
#include "dynamics/processes/contact.hpp"
#include "geometry/errors.hpp"

namespace froth {

StepResult ForwardEuler::advance(Froth& f, const Rates& r, RateEvaluator&, double dt) {
  const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
  const Box box = f.box;
  auto move = [&](int32_t v) {
    double x = f.x[v] + dt * r.vx[v], y = f.y[v] + dt * r.vy[v];
    if (x < 0.0 || x >= box.Lx || y < 0.0 || y >= box.Ly) {
      const Vec2 w = box.wrap({x, y});
      x = w.x;
      y = w.y;
    }
    f.x[v] = x;
    f.y[v] = y;
  };
  VertexMotion* m = motion_ && motion_->path.size() == static_cast<size_t>(V) &&
                            motion_->block_over.size() == VertexMotion::blocks(V)
                        ? motion_
                        : nullptr;
  int64_t over = 0;
  // The path of one step, bounded by (|vx| + |vy|) dt >= |v| dt (no square root: it cost more
  // than the screen's rechecks that the looser bound adds), rounded up: a few roundings of
  // relative size 1e-16,
  // and up to two of the coordinates themselves (the update and the wrap, each half an ulp of
  // at most the box size, in both coordinates).
  const double step = dt * (1.0 + 1e-14), rounding = 1e-15 * std::max(box.Lx, box.Ly);
  maybe_parallel(F > 256, [&] {  // threads cost more than they save on small froths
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
          const double p = path[v] + step * (std::fabs(r.vx[v]) + std::fabs(r.vy[v])) + rounding;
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
    }
    if (r.gas_flows) {
#pragma omp for schedule(static) nowait
      for (int32_t b = 0; b < F; ++b) f.gas[b] += dt * r.dgas[b];
    }
  });
  if (m) m->over += over;
  return {true, 0.0, dt};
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
  mean_.resize(f);
  const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
  double err = 0.0;
  for (int32_t v = 0; v < V; ++v) {
    mean_.vx[v] = 0.5 * (k1.vx[v] + k2_.vx[v]);
    mean_.vy[v] = 0.5 * (k1.vy[v] + k2_.vy[v]);
    err = std::max(err, std::max(std::fabs(k2_.vx[v] - k1.vx[v]), std::fabs(k2_.vy[v] - k1.vy[v])));
  }
  mean_.kappa_rule = k1.kappa_rule;
  mean_.gas_flows = k1.gas_flows;
  if (k1.kappa_rule == KappaRule::Rate)
    for (int32_t e = 0; e < E; ++e) mean_.dkappa[e] = 0.5 * (k1.dkappa[e] + k2_.dkappa[e]);
  if (k1.gas_flows)
    for (int32_t b = 0; b < F; ++b) mean_.dgas[b] = 0.5 * (k1.dgas[b] + k2_.dgas[b]);
  corrector_.set_motion(motion_);
  corrector_.advance(f, mean_, eval, dt);
  return {ok, 0.5 * dt * err, dt};
}

void Heun::step_back(Froth& f, const Rates&, double) {
  f.x = x0_;
  f.y = y0_;
  f.kappa = kappa0_;
  f.gas = gas0_;
}

std::unique_ptr<Integrator> make_integrator(const std::string& name) {
  if (name == "euler") return std::make_unique<ForwardEuler>();
  if (name == "heun") return std::make_unique<Heun>();
  throw InputError("integrator.method: unknown integrator '" + name + "' (available: " +
                   integrator_names() + ")");
}

const char* integrator_names() { return "euler, heun";
}

}  // namespace froth
