#include "dynamics/integrator.hpp"

#include "dynamics/parallel.hpp"
#include "geometry/errors.hpp"

namespace froth {

void ForwardEuler::advance(Froth& f, const Rates& r, RateEvaluator&, double dt) {
  const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
  const Box box = f.box;
  maybe_parallel(F > 256, [&] {  // threads cost more than they save on small froths
#pragma omp for schedule(static) nowait
    for (int32_t v = 0; v < V; ++v) {
      double x = f.x[v] + dt * r.vx[v], y = f.y[v] + dt * r.vy[v];
      if (x < 0.0 || x >= box.Lx || y < 0.0 || y >= box.Ly) {
        const Vec2 w = box.wrap({x, y});
        x = w.x;
        y = w.y;
      }
      f.x[v] = x;
      f.y[v] = y;
    }
#pragma omp for schedule(static) nowait
    for (int32_t e = 0; e < E; ++e) f.kappa[e] += dt * r.dkappa[e];
#pragma omp for schedule(static) nowait
    for (int32_t b = 0; b < F; ++b) f.gas[b] += dt * r.dgas[b];
  });
}

std::unique_ptr<Integrator> make_integrator(const std::string& name) {
  if (name == "euler") return std::make_unique<ForwardEuler>();
  throw InputError("unknown integrator '" + name + "' (available: euler)");
}

}  // namespace froth
