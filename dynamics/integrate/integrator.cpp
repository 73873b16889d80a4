#include "dynamics/integrate/integrator.hpp"

#include <algorithm>
#include <cmath>

#include "dynamics/parallel.hpp"
#include "dynamics/processes/contact.hpp"
#include "geometry/errors.hpp"

namespace froth {

void ForwardEuler::advance(Froth& f, const Rates& r, RateEvaluator&, double dt) {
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
#pragma omp for schedule(static) nowait
    for (int32_t e = 0; e < E; ++e) f.kappa[e] += dt * r.dkappa[e];
#pragma omp for schedule(static) nowait
    for (int32_t b = 0; b < F; ++b) f.gas[b] += dt * r.dgas[b];
  });
  if (m) m->over += over;
}

std::unique_ptr<Integrator> make_integrator(const std::string& name) {
  if (name == "euler") return std::make_unique<ForwardEuler>();
  throw InputError("unknown integrator '" + name + "' (available: euler)");
}

}  // namespace froth
