// Forward Euler (euler.hpp).
#include "dynamics/integrate/euler.hpp"

#include <algorithm>
#include <cmath>

#include "dynamics/motion.hpp"
#include "dynamics/parallel.hpp"

namespace froth {

StepResult ForwardEuler::advance(Froth& f, const Rates& r, RateEvaluator& eval, double dt) {
  const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
  if (r.kappa_rule == KappaRule::Laplace) {  // the Newton step, at the state of the step's start
    const double sigma = eval.params().sigma;
    laplace_.slopes(f);
    laplace_.solve(f, eval, r.dkappa, sigma, 1.0, 0.0, sigma, newton_);
  }
  const Box box = f.box;
  auto move = [&](int32_t v) { place(box, f, v, f.x[v] + dt * r.vx[v], f.y[v] + dt * r.vy[v]); };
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

}  // namespace froth
