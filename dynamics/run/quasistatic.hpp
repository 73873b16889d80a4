// Quasi-static shear (MODEL.md §8): the strain applied in affine increments, each relaxed to
// mechanical equilibrium at fixed gas (D = 0) with the run's dynamics and its topological
// processes (MODEL.md §4), the froth validated after each relaxation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dynamics/model_params.hpp"
#include "dynamics/run/run.hpp"
#include "geometry/froth.hpp"

namespace froth {

struct QuasiStaticParams {
  double to = 1.0;          // the strain to reach (from the froth's own strain)
  double increment = 0.01;  // affine strain per increment (> 0; the last one lands on `to`)
  // Relaxed when the largest net film force on a vertex, |sum of unit tangents| sigma, is
  // below force_tolerance sigma: every vertex then moves slower than gamma sigma times it.
  double force_tolerance = 1e-8;
  int64_t max_relax_steps = 2'000'000;  // per increment; more is a failure
};

// The froth at equilibrium after an increment (the first row: before any, relaxed).
struct ShearRow {
  double strain = 0;
  double energy = 0;        // sigma times the total film length
  double energy_ratio = 0;  // E / E_0, E_0 the energy of the first row
  double stress_xy = 0, n1 = 0;
  int64_t t1 = 0;           // T1s (all kinds that change the topology) so far
  int64_t relax_steps = 0;  // steps this relaxation took
};

class ShearObserver {
 public:
  virtual ~ShearObserver() = default;
  virtual void row(const ShearRow& r, const Froth& f) = 0;
  virtual void event(const TopoEvent& e, double strain) {
    (void)e;
    (void)strain;
  }
};

// Shears f from its strain to q.to. `run` gives the integrator, its step, threads and
// validation; its end conditions and outputs are the driver's. model.D is taken as 0.
// Throws GeometryError (geometry/errors.hpp) when a relaxation fails or does not converge.
void quasi_static_shear(Froth& f, const ModelParams& model, const RunParams& run,
                        const QuasiStaticParams& q, ShearObserver& obs);

// Throws InputError naming the first unusable parameter.
void check_quasi_static_params(const QuasiStaticParams& q);

}  // namespace froth
